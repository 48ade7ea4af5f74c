// What the two Ipopt adapters share: the process-wide lock around every call into Ipopt (why:
// ipopt_backend.cpp), so that their solves never overlap, and the mapping of Ipopt's return status
// onto the one Termination enum. Both defined in ipopt_backend.cpp.
#pragma once

#include <coin/IpReturnCodes.hpp>
#include <mutex>

#include "cmglab/steering/solver_summary.hpp"

namespace cmglab::solvers {

extern std::mutex g_ipopt_mutex;

// Solve_Succeeded is kConverged, and Solved_To_Acceptable_Level too if `acceptable_converges`
// (the formulation adapter; the eq. (8) adapter treats it as a failure, so that SolverLaw falls
// back to eq. (7)); iteration or time limits kMaxIterations; an invalid number kNonFinite;
// infeasibility or too few degrees of freedom kInfeasible; exceptions kException; the rest kFailed.
Termination FromIpopt(Ipopt::ApplicationReturnStatus status, bool acceptable_converges);

}  // namespace cmglab::solvers
