// The Ipopt 3.11 back-end: one adapter, of any Formulation (cmglab/steering/formulation.hpp), and
// eq. (8) as one of them (Eq8Formulation, cmglab/steering/eq8_formulation.hpp).
//
// The adapter is a TNLP that forwards to the formulation: its bounds (±∞ mapped to ±2e19, beyond
// Ipopt's ±1e19 infinity), its sparse Jacobian and the lower triangle of the Hessian of the
// Lagrangian as the formulation declares them. Why Ipopt: a general NLP solver with exact second
// derivatives; eq. (8) is small, smooth and equality-constrained, so without bounds there is no
// barrier and each iteration is a Newton step on the KKT system with a filter line search (the
// `model` problem, a QP, is solved in one iteration); with rate bounds it is an interior-point
// method on them. Options: print_level 0 and sb yes, tol, constr_viol_tol and max_iter from
// FormulationSolverOptions, acceptable_iter 0 unless the acceptable level counts as converged
// (not for eq. 8: either the tolerance is met or the step falls back); per solve jac_c_constant
// and, for linear constraints, constr_mult_init_max 0 (the multipliers start at 0: the first Newton
// step yields them), hessian_constant for a formulation that says its Hessian is constant; for
// speed mumps_mem_percent 5 (MUMPS' default 1000 % workspace margin costs more to allocate than the
// small KKT systems cost to factorise). One IpoptApplication per solver object; a solve of the same
// formulation object and structure as the last one uses ReOptimizeTNLP, which keeps Ipopt's
// algorithm objects. Ipopt 3.11 still re-reads its options and sets up MUMPS on every call: ~0.9 ms
// of CPU per eq. (8) solve here, almost all of it overhead (the 7×7 KKT factorisation is µs).
//
// Ipopt 3.11 with the sequential MUMPS keeps process-wide state: every call into Ipopt holds one
// process-wide lock (ipopt_backend.cpp), so Ipopt solvers may be used from any number of threads
// and their solves run one at a time.
//
// The public header names no Ipopt type; Ipopt is linked privately (target cmglab_solver_ipopt).
#pragma once

#include "cmglab/solvers/backend_factory.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab::solvers {

// Eq. (8) with Ipopt: MakeFormulationBackend over the Ipopt formulation solver.
CMGLAB_DECLARE_SOLVER_BACKEND(MakeIpoptBackend)

// The Ipopt solver of any Formulation. Throws std::invalid_argument for invalid options or an
// unknown backend option (known: none).
std::unique_ptr<FormulationSolver> MakeIpoptFormulationSolver(const FormulationSolverOptions& o);

}  // namespace cmglab::solvers
