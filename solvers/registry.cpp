// The back-end registry: which adapters were compiled in (CMGLAB_HAVE_CERES, _IPOPT, _NLOPT) and
// their registration with the core's SteeringBackend registry.
#include "cmglab/solvers/registry.hpp"

#include <stdexcept>

#ifdef CMGLAB_HAVE_CERES
#include "ceres_backend.hpp"
#endif
#ifdef CMGLAB_HAVE_IPOPT
#include "ipopt_backend.hpp"
#endif
#ifdef CMGLAB_HAVE_NLOPT
#include "nlopt_backend.hpp"
#endif

namespace cmglab::solvers {

namespace {

template <int N>
using Factory = std::unique_ptr<SolverBackend<N>> (*)(const SolverOptions&);

struct Entry {
  const char* name;
  Factory<4> make4;
  Factory<kDynamic> make_dynamic;
};

const std::vector<Entry>& Entries() {
  static const std::vector<Entry> e = {
#ifdef CMGLAB_HAVE_CERES
      {"ceres", &MakeCeresBackend<4>, &MakeCeresBackend<kDynamic>},
#endif
#ifdef CMGLAB_HAVE_IPOPT
      {"ipopt", &MakeIpoptBackend<4>, &MakeIpoptBackend<kDynamic>},
#endif
#ifdef CMGLAB_HAVE_NLOPT
      {"nlopt", &MakeNloptBackend<4>, &MakeNloptBackend<kDynamic>},
#endif
  };
  return e;
}

// The law MakeSteeringLaw builds for LawOptions::backend = name.
template <int N>
std::unique_ptr<SteeringLaw<N>> MakeLaw(const std::string& name, const LawOptions& o) {
  const SolverOptions so = SolverOptionsFromLaw(o);
  return MakeSolverLaw<N>(o, so, MakeBackend<N>(name, so));
}

}  // namespace

std::vector<std::string> CompiledBackends() {
  std::vector<std::string> v;
  for (const auto& e : Entries()) v.push_back(e.name);
  return v;
}

template <int N>
std::unique_ptr<SolverBackend<N>> MakeBackend(const std::string& name,
                                              const SolverOptions& options) {
  for (const auto& e : Entries()) {
    if (name != e.name) continue;
    if constexpr (N == 4) {
      return e.make4(options);
    } else {
      return e.make_dynamic(options);
    }
  }
  std::string known;
  for (const auto& e : Entries()) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("solver back-end '" + name + "' is not compiled in (compiled: " +
                              (known.empty() ? "none" : known) + ")");
}

void RegisterAll() {
  for (const auto& e : Entries()) {
    const std::string name = e.name;
    RegisterSteeringBackend({name, [name](const LawOptions& o) { return MakeLaw<4>(name, o); },
                             [name](const LawOptions& o) { return MakeLaw<kDynamic>(name, o); }});
  }
}

template std::unique_ptr<SolverBackend<4>> MakeBackend<4>(const std::string&, const SolverOptions&);
template std::unique_ptr<SolverBackend<kDynamic>> MakeBackend<kDynamic>(const std::string&,
                                                                        const SolverOptions&);

}  // namespace cmglab::solvers
