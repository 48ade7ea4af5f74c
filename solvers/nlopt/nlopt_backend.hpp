// The NLopt 2.7 back-end: one adapter, of any Formulation (cmglab/steering/formulation.hpp), and
// eq. (8) as one of them (Eq8Formulation, cmglab/steering/eq8_formulation.hpp).
//
// The adapter: the formulation's variable bounds as NLopt's bounds, its equality rows (g_l = g_u)
// as one vector equality mconstraint, its other finite bounds of g as one vector inequality
// mconstraint, the Jacobian dense (DenseJacobian; NLopt takes no Hessian). Algorithms, chosen by
// the back-end option "algorithm" (any other key, or another value, is an error naming it):
//   slsqp  (default) LD_SLSQP: sequential quadratic programming with a BFGS Hessian, which meets
//          the linear constraints to rounding in every QP subproblem; on eq. (8), a tiny dense
//          problem with ∇²φ ≈ W, it converges in a few iterations. A dense method: its cost per
//          iteration grows as n³ (the mpc formulation's n = 8K variables, docs/solvers.md).
//   auglag AUGLAG_EQ (AUGLAG with inequalities) around LD_LBFGS: the constraints in an augmented
//          Lagrangian, bounded sub-problems; for comparison (slower, constraints met only to their
//          tolerance).
// Stops: xtol_rel = xtol_abs = FormulationSolverOptions::tolerance, ftol_rel =
// objective_tolerance when > 0 (mpc), the constraint tolerance per component, maxeval =
// max_evaluations (eq. 8: max_iterations + 1), else 5 max_iterations + 1 — NLopt counts objective
// evaluations, not iterations: the start costs one, SLSQP about one per iteration and more in its
// line searches. SolverSummary::iterations is the number of evaluations. A non-finite objective
// or constraint stops the solve (kNonFinite).
//
// The public header names no NLopt type; NLopt is linked privately (target cmglab_solver_nlopt).
#pragma once

#include "cmglab/solvers/backend_factory.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab::solvers {

// Eq. (8) with NLopt: MakeFormulationBackend over the NLopt formulation solver.
CMGLAB_DECLARE_SOLVER_BACKEND(MakeNloptBackend)

// The NLopt solver of any Formulation. Throws std::invalid_argument for invalid options or an
// unknown backend option.
std::unique_ptr<FormulationSolver> MakeNloptFormulationSolver(const FormulationSolverOptions& o);

}  // namespace cmglab::solvers
