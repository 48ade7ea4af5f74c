// The solver back-ends compiled into this build, by name: "ceres", "ipopt", "nlopt" (each behind
// its CMake option CMGLAB_WITH_CERES / _IPOPT / _NLOPT).
//
// Call RegisterAll() once at start-up; then LawOptions::backend = "ipopt" (with law "lee") makes
// MakeSteeringLaw build a SolverLaw that solves eq. (8) with Ipopt every step:
//   cmglab::solvers::RegisterAll();
//   cmglab::LawOptions o;  o.law = "lee";  o.backend = "ipopt";  o.problem = "full";
//   auto law = cmglab::MakeSteeringLaw<4>(o);
// Tests and benchmarks that need other SolverOptions (tolerances, warm start, budget) build the
// back-end directly:
//   auto law = cmglab::MakeSolverLaw<4>(o, so, cmglab::solvers::MakeBackend<4>("ipopt", so));
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cmglab/steering/solver.hpp"

namespace cmglab::solvers {

// Registers every compiled back-end with the core (RegisterSteeringBackend). Idempotent.
void RegisterAll();

// The names of the compiled back-ends, in the order ceres, ipopt, nlopt (possibly empty).
std::vector<std::string> CompiledBackends();

// A back-end by name. Throws std::invalid_argument for a name that is not compiled in, listing
// those that are.
template <int N>
std::unique_ptr<SolverBackend<N>> MakeBackend(const std::string& name,
                                              const SolverOptions& options);

extern template std::unique_ptr<SolverBackend<4>> MakeBackend<4>(const std::string&,
                                                                 const SolverOptions&);
extern template std::unique_ptr<SolverBackend<kDynamic>> MakeBackend<kDynamic>(
    const std::string&, const SolverOptions&);

}  // namespace cmglab::solvers
