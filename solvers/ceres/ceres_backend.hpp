// The Ceres Solver 2.1 back-end: two adapters.
//
// 1. Bounded least squares (MakeCeresFormulationSolver): any Formulation with a least-squares form
//    (Formulation::num_residuals() > 0, no constraints) as a ceres::Problem with one residual
//    block, its finite variable bounds as parameter bounds, solved by Levenberg–Marquardt with
//    dense QR. Others are refused (Accepts) with an error naming the formulation. Of eq. (8):
//    problem `model` with the torque as a penalty (lee.torque_weight > 0, rate-bounded or not),
//    through MakeFormulationBackend. Options: tolerance → gradient and parameter tolerances,
//    max_iterations → max_num_iterations.
// 2. Eq. (8) unbounded with the torque an equality (MakeCeresBackend for those options; bounded or
//    penalised eq. (8) goes to adapter 1): ceres::GradientProblem on the null-space coordinates z ∈
//    ℝᴺ⁻³ of
// γ̇ = F⁺u + Z z (SteeringProblem::EvaluateReduced), solved by GradientProblemSolver with dense
// BFGS and a Wolfe line search. Why: Ceres has no general constrained NLP solver — its Problem API
// is non-linear least squares, and eq. (8) is not a sum of squares (V4, V5 are negative, and
// (1/c)V is no squared residual) — but the constraint F γ̇ = u is linear, so it is eliminated
// exactly, and the reduced problem is unconstrained, which is what GradientProblem solves. Every
// iterate then meets the constraint to rounding. BFGS rather than L-BFGS: the reduced problem has
// N − 3 variables (one for the 4-CMG pyramid), so the dense update is free and on a quadratic it
// recovers the exact curvature after one step. The line-search methods are first-order: the
// Hessian of the problem is not used. Options: SolverOptions::tolerance → gradient_tolerance
// (max|Zᵀ∇φ|), max_iterations → max_num_iterations; function and parameter tolerances are set
// at rounding level so that they stop only a solve that can make no further progress.
//
// The public header names no Ceres type; Ceres is linked privately (target cmglab_solver_ceres).
#pragma once

#include "cmglab/solvers/backend_factory.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab::solvers {

CMGLAB_DECLARE_SOLVER_BACKEND(MakeCeresBackend)

std::unique_ptr<FormulationSolver> MakeCeresFormulationSolver(const FormulationSolverOptions& o);

}  // namespace cmglab::solvers
