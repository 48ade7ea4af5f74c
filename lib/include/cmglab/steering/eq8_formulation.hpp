// Paper eq. (8) for one step as a Formulation (formulation.hpp), so that every formulation solver
// (Ipopt, NLopt, Ceres for its least-squares forms) solves it through its one adapter:
//
//   minimise  φ(γ̇) + ½ w ‖F γ̇ − u‖²   over γ̇ ∈ ℝᴺ,  −b ≤ γ̇_i ≤ b,
//   subject to  F γ̇ = u   when w = 0 (the torque an equality; w > 0: a weighted penalty instead).
//
// φ is SteeringProblem's objective (problem `full` or `model`, the constant V(γ)/c left out; see
// problem.hpp). b = SolverOptions::rate_bound, ∞ for none: the gimbal-rate limit as box
// constraints that the solution meets by construction, not a clip afterwards. With b = ∞ and w = 0
// this is eq. (8) as SteeringProblem states it, the `full` and `model` problems of lee-<index>-
// <backend>. Derivatives (exact; docs/solvers.md#the-eq-8-formulation):
//   ∇ = ∇φ + w Fᵀ(F γ̇ − u),   ∇² = ∇²φ + w FᵀF,   g(γ̇) = F γ̇ (linear: ∂g/∂γ̇ = F, no Lagrangian
//   term).
// The Jacobian is dense in row-major order (row j, then column i), the Hessian's lower triangle
// dense row by row. Problem `model` has a constant Hessian (B + wFᵀF).
//
// Least-squares form (problem `model` with w > 0, for Ceres): with B = W + cB̂ = LLᵀ (Cholesky),
//   nᵀγ̇ + ½γ̇ᵀBγ̇ + ½w‖Fγ̇ − u‖² = ½‖Lᵀγ̇ + L⁻¹n‖² + ½‖√w (Fγ̇ − u)‖² − ½nᵀB⁻¹n,
// residuals r = (Lᵀγ̇ + L⁻¹n, √w (Fγ̇ − u)) ∈ ℝᴺ⁺³, Jacobian (Lᵀ; √w F). Not available where B is
// indefinite (Residuals returns false; the step falls back).
//
//   cmglab::Eq8Formulation<4> f(cmglab::ProblemKind::kFull, 2.0, 0.0);   // |γ̇_i| ≤ 2 rad/s
//   f.Set(&problem, start);              // problem: a SteeringProblem<4> after Set(model, γ, u)
//   solver->Solve(f, &x);                // any FormulationSolver
#pragma once

#include <Eigen/Cholesky>
#include <limits>
#include <memory>
#include <string>

#include "cmglab/steering/formulation.hpp"
#include "cmglab/steering/problem.hpp"
#include "cmglab/steering/solver.hpp"

namespace cmglab {

template <int N>
class Eq8Formulation final : public Formulation {
 public:
  // Throws std::invalid_argument for rate_bound ≤ 0 or NaN, or torque_weight < 0 or not finite.
  Eq8Formulation(ProblemKind kind, double rate_bound, double torque_weight);

  // The problem of this step (not owned; it must outlive the solve) and the solver's start.
  void Set(const SteeringProblem<N>* problem, const VecN<N>& start);

  ProblemKind kind() const { return kind_; }
  double rate_bound() const { return rate_bound_; }
  double torque_weight() const { return w_; }
  bool bounded() const { return rate_bound_ < std::numeric_limits<double>::infinity(); }
  bool least_squares() const { return kind_ == ProblemKind::kModel && w_ > 0; }

  std::string name() const override;
  int num_variables() const override { return n_; }
  int num_constraints() const override { return w_ > 0 ? 0 : 3; }
  void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;
  void ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;
  void StartingPoint(Eigen::VectorXd* x) const override { *x = start_; }
  bool Objective(const Eigen::VectorXd& x, double* f, Eigen::VectorXd* gradient) const override;
  bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override;
  const std::vector<SparseEntry>& JacobianStructure() const override { return jacobian_; }
  bool JacobianValues(const Eigen::VectorXd& x, double* values) const override;
  bool LinearConstraints() const override { return true; }
  const std::vector<SparseEntry>& HessianStructure() const override { return hessian_; }
  bool HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                     double* values) const override;
  bool ConstantHessian() const override { return kind_ == ProblemKind::kModel; }
  int num_residuals() const override { return least_squares() ? n_ + 3 : 0; }
  bool Residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r,
                 Eigen::MatrixXd* jacobian) const override;

 private:
  void Resize(int n);

  ProblemKind kind_;
  double rate_bound_, w_;
  const SteeringProblem<N>* p_ = nullptr;
  int n_ = N == kDynamic ? 0 : N;
  Eigen::VectorXd start_;
  std::vector<SparseEntry> jacobian_, hessian_;
  Eigen::LLT<MatN<N>> llt_;  // of B (least-squares form)
  bool llt_ok_ = false;
  VecN<N> Linv_n_;  // L⁻¹n
  // Scratch of the evaluations.
  mutable VecN<N> gradient_;
  mutable MatN<N> hessian_values_;
};

// The SolverBackend that solves eq. (8) as an Eq8Formulation with a formulation solver (Ipopt and
// NLopt through their one formulation adapter each, Ceres for the least-squares forms; solvers/
// makes them). The solver is made with FormulationOptionsFor(options): max_iterations, tolerance,
// constraint_tolerance and backend_options as given, and Ipopt's acceptable level not counted as
// converged (such a step falls back to eq. 7, as every failed solve does).
//
// A solve of the torque equality that "converges" with ‖F γ̇ − u‖ above max(1e-9, 10³
// constraint_tolerance) is reported infeasible (NLopt's SLSQP stops on its step test with the
// equality unmet when no rates within the bound give u). A rate-bounded step whose torque equality
// has no solution within the bound (the solver says so, or fails) is solved again with the torque
// as a penalty of weight SolverOptions::relax_weight: the least-squares torque the bound allows.
// Such steps are marked SolverSummary::torque_relaxed. Throws std::invalid_argument for invalid
// options, a null solver, or a solver that does not accept the formulation (Ceres: an eq. 8 that is
// not a bounded least-squares problem), naming it.
FormulationSolverOptions FormulationOptionsFor(const SolverOptions& options);
template <int N>
std::unique_ptr<SolverBackend<N>> MakeFormulationBackend(std::unique_ptr<FormulationSolver> solver,
                                                         const SolverOptions& options);

extern template class Eq8Formulation<4>;
extern template class Eq8Formulation<kDynamic>;
extern template std::unique_ptr<SolverBackend<4>> MakeFormulationBackend<4>(
    std::unique_ptr<FormulationSolver>, const SolverOptions&);
extern template std::unique_ptr<SolverBackend<kDynamic>> MakeFormulationBackend<kDynamic>(
    std::unique_ptr<FormulationSolver>, const SolverOptions&);

}  // namespace cmglab
