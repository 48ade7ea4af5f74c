// Solving the steering optimisation (paper eq. 8) numerically at every step, behind one interface.
//
// The core knows no solver: a back-end is a SolverBackend<N> (solvers/ceres, solvers/ipopt,
// solvers/nlopt, each its own CMake target) that translates a SteeringProblem into its solver's
// terms and the answer back. Everything else is here, the same for every back-end:
//   SolverOptions   one options type (problem variant, budget, tolerances, warm start, …);
//   SolverSummary   one result type with one Termination enum (solver_summary.hpp);
//   SolverLaw<N>    the SteeringLaw that builds the problem each step, warm-starts the back-end,
//                   times it, counts, and falls back to the analytic eq. (7) rates when a solve
//                   fails, does not converge, throws or returns non-finite rates — one bad solve
//                   never aborts a run.
//
//   cmglab::LawOptions lo;  lo.law = "lee";  lo.index = cmglab::IndexId::kV3;
//   cmglab::SolverOptions so;  so.problem = cmglab::ProblemKind::kFull;
//   auto law = cmglab::MakeSolverLaw<4>(lo, so, cmglab::solvers::MakeBackend<4>("ipopt", so));
//   law->Compute(model, gamma, u, t, &ws, &r);   // r.diagnostics.solver: termination, iterations,
//   …
//
// Usually the law comes from MakeSteeringLaw with LawOptions::backend = a back-end name of
// SteeringBackendNames() after cmglab::solvers::RegisterAll() (cmglab/solvers/registry.hpp).
//
// The back-end laws always use the exact Hessian of V (HessianMode::kExact, whatever
// LawOptions::hessian says): eq. (8) is posed for V itself, the paper's Hessian approximation is
// not the Hessian of any objective (a Newton-type back-end would stall on it), and the `model`
// variant is then eq. (7) in exact mode. options().hessian reports kExact.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cmglab/steering/law.hpp"
#include "cmglab/steering/problem.hpp"
#include "cmglab/steering/solver_summary.hpp"

namespace cmglab {

// Where each step's solve starts. Every start is first projected onto {F γ̇ = u}, so all back-ends
// start from the same feasible point.
enum class WarmStart {
  kPreviousStep,  // the previous step's rates (the first step: minimum norm)
  kMinimumNorm,   // F⁺u every step (a cold start)
  kAnalytic,      // the eq. (7) rates every step (minimum norm where eq. 7 fails)
};
std::string ToString(WarmStart w);  // "previous_step" | "minimum_norm" | "analytic"
WarmStart WarmStartFromString(std::string_view s);

struct SolverOptions {
  // kFull solves eq. (8) as written; kModel solves its quadratic model (= eq. 7 with ρ = 1).
  ProblemKind problem = ProblemKind::kFull;
  // Iteration budget (NLopt: objective evaluations − 1, as it counts no iterations). Converged
  // solves take well under 20; 100 catches a stalling solve without hiding it. 0 is allowed (the
  // start is then only checked, which forces a fallback unless it is already optimal).
  int max_iterations = 100;
  // Optimality tolerance, each back-end on its own measure: Ceres max|Zᵀ∇φ| (the reduced
  // gradient), Ipopt `tol` (its scaled KKT error), NLopt `xtol_rel` (relative change of γ̇).
  // 1e-10 is three orders above the rounding floor of φ's gradient and makes the rates agree with
  // eq. (7) to ~1e-10 on the `model` problem.
  double tolerance = 1e-10;
  // Allowed ‖F γ̇ − u‖∞ for the back-ends that treat F γ̇ = u as a constraint (Ipopt
  // `constr_viol_tol`, NLopt's per-constraint tolerance); Ceres meets it by construction.
  // 1e-12 keeps the torque error of a solved step at the level of eq. (7)'s.
  double constraint_tolerance = 1e-12;
  // The rates change by O(Δt) per step, so the previous step's solution is the nearest guess.
  WarmStart warm_start = WarmStart::kPreviousStep;
  // Options of one back-end by name, read and validated by its adapter (an adapter throws
  // std::invalid_argument for a key or value it does not know), e.g. {"algorithm", "auglag"} for
  // nlopt (solvers/nlopt/nlopt_backend.hpp). The core knows no back-end's options.
  std::map<std::string, std::string> backend_options;
  // The gimbal-rate bound |γ̇_i| ≤ rate_bound as box constraints of eq. (8) (Eq8Formulation;
  // case token -bounded, which takes LawOptions::rate_limit); ∞ = none. Ceres' null-space adapter
  // solves unbounded equality problems only; bounded ones go through the formulation adapters.
  double rate_bound = std::numeric_limits<double>::infinity();
  // 0: the torque F γ̇ = u is an equality constraint. > 0: it is the penalty ½ w ‖F γ̇ − u‖² of
  // the objective instead (parameter lee.torque_weight, case token -tw<w>).
  double torque_weight = 0;
  // The penalty weight of the re-solve of a rate-bounded step whose equality is infeasible.
  double relax_weight = 1e4;

  // Checks ranges (max_iterations ≥ 0, tolerances > 0 and finite); on failure writes the reason
  // and returns false.
  bool IsValid(std::string* error) const;
};

// For adapters: throws std::invalid_argument("<backend> back-end: unknown option 'k' (known: …)")
// if options.backend_options holds a key not in `known`.
void RequireKnownBackendOptions(const SolverOptions& options, const std::string& backend,
                                const std::vector<std::string>& known);

// A back-end: translates the problem for its solver and the answer back, and adds nothing.
template <int N>
class SolverBackend {
 public:
  virtual ~SolverBackend() = default;
  virtual const char* name() const = 0;  // its registered name
  // Minimises `problem` (never rank-deficient, null_dim() ≥ 1) from `warm_start` (finite and on
  // F γ̇ = u). Writes the solver's final rates to *rates and returns a summary with termination
  // and iterations set (SolverLaw fills the other fields). Should not throw; SolverLaw catches if
  // it does. Not const: a back-end keeps its solver's state between steps.
  virtual SolverSummary Solve(const SteeringProblem<N>& problem, const VecN<N>& warm_start,
                              VecN<N>* rates) = 0;
};

// Counts over the life of a SolverLaw.
struct SolverCounters {
  long steps = 0;       // Rates calls
  long solves = 0;      // back-end Solve calls
  long converged = 0;   // solves that converged with finite rates
  long fallbacks = 0;   // steps that used the eq. (7) rates instead
  long relaxed = 0;     // rate-bounded steps solved with the torque as a penalty (infeasible)
  long exceptions = 0;  // solves that threw
  long iterations = 0;  // sum of SolverSummary::iterations
  double time_us = 0;   // sum of SolverSummary::time_us
};

// The steering law that solves eq. (8) with a back-end at every step.
//
// The run's state — the warm start (previous step's rates), the problem workspace and the
// counters — lives in the SteerWorkspace (SteerWorkspace::law_state), so a law's Compute is
// const in fact: a new workspace is a new run (cold start, counters at zero). The back-end
// object itself keeps its solver's scratch (e.g. NLopt's opt object), so one SolverLaw still
// serves one thread at a time; make one law per thread.
template <int N>
class SolverLaw final : public SteeringLaw<N> {
 public:
  // Throws std::invalid_argument for invalid options, law != "lee", ρ ≠ 1 (eq. 8 is eq. 7 with
  // ρ = 1), the eigenvalue floor (a remedy of eq. 7, not part of eq. 8), a limiter with problem
  // `full`, or a null back-end. Sets LawOptions::hessian to kExact and ::problem from `solver`.
  SolverLaw(LawOptions law, const SolverOptions& solver, std::unique_ptr<SolverBackend<N>> backend);

  const SolverOptions& solver_options() const { return solver_; }
  const SolverBackend<N>& backend() const { return *backend_; }
  // The counts of the run held by `ws` (zeros before its first step with this law).
  SolverCounters counters(const SteerWorkspace<N>& ws) const;
  // Forget the previous step's rates in `ws` (its next step starts from the minimum-norm rates).
  void ResetWarmStart(SteerWorkspace<N>* ws) const;

 protected:
  bool Rates(const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const override;

 private:
  struct State;  // LawState of one run (solver.cpp)
  State& StateOf(SteerWorkspace<N>* ws) const;
  VecN<N> StartRates(const State& st, bool have_analytic, const VecN<N>& analytic) const;
  void Solve(State& st, const VecN<N>& start, VecN<N>* rates, SolverSummary* s) const;

  SolverOptions solver_;
  std::unique_ptr<SolverBackend<N>> backend_;
};

template <int N>
std::unique_ptr<SolverLaw<N>> MakeSolverLaw(const LawOptions& law, const SolverOptions& solver,
                                            std::unique_ptr<SolverBackend<N>> backend) {
  return std::make_unique<SolverLaw<N>>(law, solver, std::move(backend));
}

// The SolverOptions a back-end law made by MakeSteeringLaw uses: the defaults, with `problem`
// from LawOptions::problem.
SolverOptions SolverOptionsFromLaw(const LawOptions& law);

extern template class SolverLaw<4>;
extern template class SolverLaw<kDynamic>;

}  // namespace cmglab
