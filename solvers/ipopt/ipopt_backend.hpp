// The Ipopt 3.11 back-end for eq. (8).
//
// Formulation: the NLP as written, over γ̇ ∈ ℝᴺ (no bounds) with the 3 linear equality
// constraints F γ̇ = u (g_l = g_u = u, constant dense Jacobian F), as an Ipopt TNLP with the exact
// Hessian of the Lagrangian: the constraints are linear, so it is σ_f ∇²φ (lower triangle, dense).
// Why: Ipopt is a general NLP solver with second derivatives, and eq. (8) is small, smooth and
// equality-constrained — with no inequalities there is no barrier, and Ipopt's iteration is a
// Newton step on the KKT system with a filter line search, so the `model` problem (a QP) is solved
// in one iteration. Options: print_level 0 and sb yes (no banner), tol = SolverOptions::tolerance,
// constr_viol_tol = constraint_tolerance, max_iter = max_iterations, jac_c_constant yes,
// hessian_constant yes for `model`, acceptable_iter 0 (no "solved to acceptable level": either the
// tolerance is met or the step falls back); for speed, constr_mult_init_max 0 (the multipliers
// start at 0: the first Newton step yields them, as the constraints are linear) and
// mumps_mem_percent 5. One IpoptApplication is initialised per back-end object, and after the first
// solve ReOptimizeTNLP reuses its algorithm objects (the structure never changes). Ipopt 3.11
// still re-reads its options and sets up MUMPS on every call: ~0.9 ms of CPU per solve here, almost
// all of it overhead (the factorisation of the 7×7 KKT system is microseconds).
//
// The public header names no Ipopt type; Ipopt is linked privately (target cmglab_solver_ipopt).
#pragma once

#include "cmglab/solvers/backend_factory.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab::solvers {

CMGLAB_DECLARE_SOLVER_BACKEND(MakeIpoptBackend)

// The Ipopt solver of any Formulation (ipopt_formulation.cpp): its sparse Jacobian and Hessian of
// the Lagrangian as the formulation declares them, bounds ±∞ mapped to ±2e19, the same process-wide
// lock as the eq. (8) adapter. Throws std::invalid_argument for invalid options or an unknown
// backend option (known: none).
std::unique_ptr<FormulationSolver> MakeIpoptFormulationSolver(const FormulationSolverOptions& o);

}  // namespace cmglab::solvers
