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
  // Ipopt 3.11 and its sequential MUMPS keep global state: one solve at a time per process. The
  // adapter takes a process-wide lock around every Ipopt call (ipopt_backend.cpp), so concurrent
  // use is safe; false still tells the experiments to schedule such cases apart
  // (case_pool.hpp), since their solves would only wait on each other.
  bool thread_safe = true;
};

// Every adapter of solvers/, one row each; the factories are null when its CMake option is off.
// This is the only list of back-ends: the core, case names, CLI and experiments read it through
// RegisterAll / RegisterSteeringBackend.
const std::vector<Entry>& Entries() {
#ifdef CMGLAB_HAVE_CERES
#define CMGLAB_IF_CERES(...) __VA_ARGS__
#else
#define CMGLAB_IF_CERES(...) nullptr, nullptr
#endif
#ifdef CMGLAB_HAVE_IPOPT
#define CMGLAB_IF_IPOPT(...) __VA_ARGS__
#else
#define CMGLAB_IF_IPOPT(...) nullptr, nullptr
#endif
#ifdef CMGLAB_HAVE_NLOPT
#define CMGLAB_IF_NLOPT(...) __VA_ARGS__
#else
#define CMGLAB_IF_NLOPT(...) nullptr, nullptr
#endif
  static const std::vector<Entry> e = {
      {"ceres", CMGLAB_IF_CERES(&MakeCeresBackend<4>, &MakeCeresBackend<kDynamic>)},
      {"ipopt", CMGLAB_IF_IPOPT(&MakeIpoptBackend<4>, &MakeIpoptBackend<kDynamic>), false},
      {"nlopt", CMGLAB_IF_NLOPT(&MakeNloptBackend<4>, &MakeNloptBackend<kDynamic>)},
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
  for (const auto& e : Entries())
    if (e.make4) v.push_back(e.name);
  return v;
}

std::vector<std::string> KnownBackends() {
  std::vector<std::string> v;
  for (const auto& e : Entries()) v.push_back(e.name);
  return v;
}

template <int N>
std::unique_ptr<SolverBackend<N>> MakeBackend(const std::string& name,
                                              const SolverOptions& options) {
  for (const auto& e : Entries()) {
    if (name != e.name || !e.make4) continue;
    if constexpr (N == 4) {
      return e.make4(options);
    } else {
      return e.make_dynamic(options);
    }
  }
  std::string known;
  for (const auto& c : CompiledBackends()) known += (known.empty() ? "" : ", ") + c;
  throw std::invalid_argument("solver back-end '" + name + "' is not compiled in (compiled: " +
                              (known.empty() ? "none" : known) + ")");
}

void RegisterAll() {
#ifdef CMGLAB_HAVE_CERES
  RegisterFormulationSolver("ceres", &MakeCeresFormulationSolver);
#endif
#ifdef CMGLAB_HAVE_IPOPT
  RegisterFormulationSolver("ipopt", &MakeIpoptFormulationSolver);
#endif
#ifdef CMGLAB_HAVE_NLOPT
  RegisterFormulationSolver("nlopt", &MakeNloptFormulationSolver);
#endif
  for (const auto& e : Entries()) {
    const std::string name = e.name;
    if (!e.make4) {
      RegisterSteeringBackend({name, nullptr, nullptr, e.thread_safe});  // known, not compiled in
      continue;
    }
    RegisterSteeringBackend({name, [name](const LawOptions& o) { return MakeLaw<4>(name, o); },
                             [name](const LawOptions& o) { return MakeLaw<kDynamic>(name, o); },
                             e.thread_safe});
  }
}

template std::unique_ptr<SolverBackend<4>> MakeBackend<4>(const std::string&, const SolverOptions&);
template std::unique_ptr<SolverBackend<kDynamic>> MakeBackend<kDynamic>(const std::string&,
                                                                        const SolverOptions&);

}  // namespace cmglab::solvers
