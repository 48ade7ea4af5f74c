// A smooth nonlinear program (NLP) in the solver-neutral form the optimisation back-ends take, and
// the interface of a solver for it. Eigen only: the core knows no solver; solvers/ registers a
// factory per back-end (RegisterFormulationSolver, called by cmglab::solvers::RegisterAll).
//
//   minimise f(x)  over x ∈ ℝⁿ
//   subject to  x_l ≤ x ≤ x_u,  g_l ≤ g(x) ≤ g_u   (g_l = g_u: an equality)
//
// The formulation supplies f and ∇f, g, the Jacobian ∂g/∂x in triplet form and the Hessian of the
// Lagrangian σ∇²f + Σ_i λ_i ∇²g_i (lower triangle, row ≥ col), each with a sparsity structure that
// is fixed for a formulation of a given size (the values come in the structure's order), and a
// starting point. Infinite bounds are ±∞ (std::numeric_limits<double>::infinity()); each adapter
// maps them to its solver's convention. docs/solvers.md#formulations.
//
//   auto solver = cmglab::MakeFormulationSolver("ipopt", {});   // after solvers::RegisterAll()
//   Eigen::VectorXd x;
//   cmglab::SolverSummary s = solver->Solve(formulation, &x);   // s.termination, s.iterations
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cmglab/steering/solver_summary.hpp"

namespace cmglab {

// One structurally non-zero entry of a sparse matrix (0-based).
struct SparseEntry {
  int row = 0, col = 0;
};

class Formulation {
 public:
  virtual ~Formulation() = default;
  // What it is, for messages: e.g. "eq8 (full, rate-bounded, torque equality)".
  virtual std::string name() const = 0;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  // Bounds of x and of g(x), each of its size; ±∞ for none.
  virtual void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const = 0;
  virtual void ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const = 0;
  virtual void StartingPoint(Eigen::VectorXd* x) const = 0;
  // f(x) and, unless gradient is null, ∇f(x). False if not finite there (the solver backs off).
  virtual bool Objective(const Eigen::VectorXd& x, double* f, Eigen::VectorXd* gradient) const = 0;
  virtual bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const = 0;
  // The Jacobian's structure and its values in that order (values has structure().size() entries).
  virtual const std::vector<SparseEntry>& JacobianStructure() const = 0;
  virtual bool JacobianValues(const Eigen::VectorXd& x, double* values) const = 0;
  // True if g is linear (its Jacobian never changes, its Hessians are zero).
  virtual bool LinearConstraints() const { return false; }
  // Lower triangle (row ≥ col) of σ∇²f(x) + Σ λ_i ∇²g_i(x): structure and values in that order.
  virtual const std::vector<SparseEntry>& HessianStructure() const = 0;
  virtual bool HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                             double* values) const = 0;
  // True if the Hessian of the Lagrangian is the same at every x (a quadratic objective with linear
  // constraints): a solver may then factorise it once per solve (Ipopt hessian_constant).
  virtual bool ConstantHessian() const { return false; }

  // The least-squares form, for the back-ends that solve bounded least squares only (Ceres):
  // f(x) = ½‖r(x)‖² + a constant, no constraints (num_constraints() = 0), bounds on x only.
  // num_residuals() is 0 for a formulation that is not of that form (structurally; a formulation
  // that is may still fail to give residuals at a point, e.g. eq8's at an indefinite B).
  virtual int num_residuals() const { return 0; }
  // r(x) and, unless null, its dense Jacobian (num_residuals × n). False if not available there.
  virtual bool Residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r,
                         Eigen::MatrixXd* jacobian) const {
    (void)x, (void)r, (void)jacobian;
    return false;
  }
};

struct FormulationSolverOptions {
  int max_iterations = 200;
  double tolerance = 1e-8;              // the back-end's optimality tolerance (Ipopt `tol`)
  double constraint_tolerance = 1e-10;  // allowed constraint violation (Ipopt constr_viol_tol)
  // NLopt's ftol_rel (relative change of f between iterations); 0 = off. Ipopt and Ceres ignore it.
  double objective_tolerance = 0;
  // Ipopt's "solved to acceptable level" (its looser tolerances met for 15 iterations) counts as
  // converged. False: acceptable_iter 0, so a solve either meets `tolerance` or fails (eq. 8,
  // whose failed steps fall back to eq. 7).
  bool accept_acceptable = true;
  // NLopt's maxeval (it counts objective evaluations); 0 = 5 max_iterations + 1.
  int max_evaluations = 0;
  // How far Ipopt may relax the variable bounds while it iterates (bound_relax_factor, Ipopt's
  // default 1e-8); 0 when the solution must meet the bounds and the constraints to rounding (eq. 8:
  // with 1e-8 a rate at its bound came back projected, off the torque by 1e-8).
  double bound_relax = 1e-8;
  std::map<std::string, std::string> backend_options;  // read and validated by the adapter
  // Checks ranges (max_iterations ≥ 0, tolerances > 0 and finite); writes the reason on failure.
  bool IsValid(std::string* error) const;
};

// A solver of formulations. Stateful (it may keep its solver's objects between solves): one per
// thread, e.g. one per simulation run.
class FormulationSolver {
 public:
  virtual ~FormulationSolver() = default;
  virtual const char* name() const = 0;
  // Whether this solver can solve formulations shaped as f is (Ceres: least-squares ones only);
  // if not, writes why, naming the formulation (f.name()). Solve on such a formulation fails.
  virtual bool Accepts(const Formulation& f, std::string* why) const {
    (void)f, (void)why;
    return true;
  }
  // Minimises f from f.StartingPoint(); writes the solver's final x (possibly not converged: see
  // termination) and returns termination and iterations. Should not throw.
  virtual SolverSummary Solve(const Formulation& f, Eigen::VectorXd* x) = 0;
};

using FormulationSolverFactory =
    std::function<std::unique_ptr<FormulationSolver>(const FormulationSolverOptions&)>;
// Adds (or replaces) the factory of back-end `name`. Register at start-up, before threads.
void RegisterFormulationSolver(const std::string& name, FormulationSolverFactory factory);
// The registered names, in registration order.
std::vector<std::string> FormulationSolverNames();
// Throws std::invalid_argument naming the registered back-ends if `name` is not one of them.
std::unique_ptr<FormulationSolver> MakeFormulationSolver(const std::string& name,
                                                         const FormulationSolverOptions& options);

// For tests and adapters: the dense matrices of a formulation's sparse parts at x (the Hessian
// symmetric, both triangles filled).
Eigen::MatrixXd DenseJacobian(const Formulation& f, const Eigen::VectorXd& x);
Eigen::MatrixXd DenseHessian(const Formulation& f, const Eigen::VectorXd& x, double sigma,
                             const Eigen::VectorXd& lambda);

}  // namespace cmglab
