// The NLopt 2.7 back-end for eq. (8).
//
// Formulation: the NLP as written, over γ̇ ∈ ℝᴺ with the vector equality constraint
// F γ̇ − u = 0 (one nlopt mconstraint of dimension 3 with its constant Jacobian F). Algorithms,
// chosen by the back-end option "algorithm" (SolverOptions::backend_options; any other key, or
// another value, is an error naming it):
//   slsqp  (default) LD_SLSQP — sequential quadratic programming with a BFGS Hessian, which
//          satisfies the linear constraints to rounding in every QP subproblem; on this tiny dense
//          problem with a well-conditioned objective (∇²φ ≈ W) it converges in a few iterations.
//   auglag AUGLAG_EQ around LD_LBFGS — penalises F γ̇ = u in an augmented Lagrangian and solves
//          unconstrained sub-problems; for comparison (slower, constraint met only to its
//          tolerance).
// Options: xtol_rel = SolverOptions::tolerance (ftol off), the constraint tolerance per component,
// maxeval = max_iterations + 1 — NLopt counts objective evaluations, not iterations: the start
// costs one evaluation and SLSQP takes about one per iteration. SolverSummary::iterations is the
// number of evaluations. A non-finite objective stops the solve (force_stop → kNonFinite).
//
// The public header names no NLopt type; NLopt is linked privately (target cmglab_solver_nlopt).
#pragma once

#include "cmglab/solvers/backend_factory.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab::solvers {

CMGLAB_DECLARE_SOLVER_BACKEND(MakeNloptBackend)

// The NLopt solver of any Formulation (nlopt_formulation.cpp): SLSQP, bounds as given, equality
// rows as one vector equality constraint, the other finite bounds of g as inequalities, the
// Jacobian dense. Throws std::invalid_argument for invalid options or any backend option.
std::unique_ptr<FormulationSolver> MakeNloptFormulationSolver(const FormulationSolverOptions& o);

}  // namespace cmglab::solvers
