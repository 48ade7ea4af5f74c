// What one numerical solve of the steering optimisation (paper eq. 8) reports, whichever back-end
// (Ceres, Ipopt, NLopt) ran it: one termination enum and one summary type for all of them.
//
// The summary is plain data (no strings, no allocation) so that it can sit in the per-step
// SteerDiagnostics of every steering-law step. The back-end fills `termination` and `iterations`;
// SolverLaw (cmglab/steering/solver.hpp) fills the rest, the same way for every back-end.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace cmglab {

enum class Termination {
  kConverged,      // the back-end's convergence test was met
  kMaxIterations,  // the iteration (NLopt: evaluation) budget ran out first
  kFailed,         // the back-end stopped without converging (line search, restoration, …)
  kNonFinite,      // the objective or its derivatives were not finite where the solver looked
  kInfeasible,     // F γ̇ = u has no exact solution (F rank-deficient) or the back-end says so
  kException,      // the back-end threw; SolverLaw caught it
  kNotRun,         // no solve this step
};

// "converged", "max_iterations", "failed", "non_finite", "infeasible", "exception", "not_run".
std::string ToString(Termination t);
// The inverse of ToString; throws std::invalid_argument naming the unknown string.
Termination TerminationFromString(std::string_view s);

struct SolverSummary {
  Termination termination = Termination::kNotRun;
  // The back-end's own count: Ceres and Ipopt iterations; NLopt objective evaluations (NLopt does
  // not expose iterations).
  int iterations = 0;
  // Objective of eq. (8) less the constant V(γ)/c, at the rates the law returned this step (after
  // a fallback: at the eq. (7) rates): (1/c)[V(γ + cγ̇) − V(γ)] + ½γ̇ᵀWγ̇ (problem `full`) or
  // nᵀγ̇ + ½γ̇ᵀ(W + cB̂)γ̇ (problem `model`). NaN if not finite there.
  double objective = std::numeric_limits<double>::quiet_NaN();
  // ‖F γ̇ − u‖₂ at the same rates.
  double constraint_residual = std::numeric_limits<double>::quiet_NaN();
  // ‖γ̇ − γ̇₇‖₂: how far the returned rates are from eq. (7) with ρ = 1 at the same state (0 after
  // a fallback; NaN where eq. 7 fails). For `model` a solver error, for `full` the part of eq. (8)
  // that eq. (7)'s quadratic model misses.
  double analytic_deviation = std::numeric_limits<double>::quiet_NaN();
  // Wall time of the back-end's Solve call in microseconds (0 if it was not called).
  double time_us = 0;
  // The eq. (7) rates replaced the solver's: it did not converge, threw or returned non-finite
  // rates. The run goes on with the analytic law for this step.
  bool fallback = false;
  // A rate-bounded step whose torque equality had no solution within the bound (or on which the
  // solver failed): the rates are those of the penalty problem (eq8_formulation.hpp).
  bool torque_relaxed = false;
};

// The solves of one run: a plant appends the wall time and iteration count of every step whose law
// solved an optimisation problem (SteerDiagnostics::solver_used), for the medians and maxima of
// the scenario summary. Empty for the analytic laws (nothing is allocated for them).
struct SolveRecord {
  std::vector<double> time_us;
  std::vector<int> iterations;
  long relaxed = 0;  // solves with SolverSummary::torque_relaxed
  void Add(bool solved, const SolverSummary& s) {
    if (!solved) return;
    time_us.push_back(s.time_us);
    iterations.push_back(s.iterations);
    relaxed += s.torque_relaxed;
  }
};

}  // namespace cmglab
