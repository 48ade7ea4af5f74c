// Eq. (8) as a Formulation, and the SolverBackend that solves it with any formulation solver (see
// eq8_formulation.hpp).
#include "cmglab/steering/eq8_formulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cmglab {

namespace {
std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

template <int N>
Eq8Formulation<N>::Eq8Formulation(ProblemKind kind, double rate_bound, double torque_weight)
    : kind_(kind), rate_bound_(rate_bound), w_(torque_weight) {
  if (!(rate_bound > 0))
    throw std::invalid_argument("eq8 formulation: rate_bound must be > 0 (infinity for none)");
  if (!(torque_weight >= 0) || !std::isfinite(torque_weight))
    throw std::invalid_argument("eq8 formulation: torque_weight must be >= 0 and finite");
  if (n_ > 0) Resize(n_);
}

template <int N>
std::string Eq8Formulation<N>::name() const {
  return "eq8 (" + ToString(kind_) + ", " +
         (bounded() ? "rate-bounded " + Number(rate_bound_) : std::string("unbounded")) +
         ", torque " + (w_ > 0 ? "penalty " + Number(w_) : std::string("equality")) + ")";
}

template <int N>
void Eq8Formulation<N>::Resize(int n) {
  n_ = n;
  jacobian_.clear();
  if (w_ == 0)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < n; ++i) jacobian_.push_back({j, i});
  hessian_.clear();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) hessian_.push_back({i, j});
}

template <int N>
void Eq8Formulation<N>::Set(const SteeringProblem<N>* problem, const VecN<N>& start) {
  p_ = problem;
  if (problem->num_rates() != n_) Resize(problem->num_rates());
  start_ = start;
  if (least_squares()) {
    llt_.compute(problem->model_hessian());
    llt_ok_ = llt_.info() == Eigen::Success;
    if (llt_ok_) Linv_n_ = llt_.matrixL().solve(problem->index_at_gamma().gradient);
    llt_ok_ = llt_ok_ && Linv_n_.allFinite();
  }
}

template <int N>
void Eq8Formulation<N>::VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  lower->setConstant(n_, -rate_bound_);
  upper->setConstant(n_, rate_bound_);
}

template <int N>
void Eq8Formulation<N>::ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  *lower = p_->u();
  *upper = p_->u();
  if (w_ > 0) lower->resize(0), upper->resize(0);
}

template <int N>
bool Eq8Formulation<N>::Objective(const Eigen::VectorXd& x, double* f,
                                  Eigen::VectorXd* gradient) const {
  const VecN<N> r = x;
  if (!p_->Evaluate(r, f, gradient ? &gradient_ : nullptr, nullptr)) return false;
  if (w_ > 0) {
    const Vec3 e = p_->F() * r - p_->u();
    *f += 0.5 * w_ * e.squaredNorm();
    if (gradient) gradient_.noalias() += w_ * (p_->F().transpose() * e);
  }
  if (gradient) *gradient = gradient_;
  return std::isfinite(*f);
}

template <int N>
bool Eq8Formulation<N>::Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const {
  if (w_ > 0) {
    g->resize(0);
    return true;
  }
  const VecN<N> r = x;
  *g = p_->F() * r;
  return true;
}

template <int N>
bool Eq8Formulation<N>::JacobianValues(const Eigen::VectorXd&, double* values) const {
  if (w_ > 0) return true;
  for (int j = 0, k = 0; j < 3; ++j)
    for (int i = 0; i < n_; ++i, ++k) values[k] = p_->F()(j, i);
  return true;
}

template <int N>
bool Eq8Formulation<N>::HessianValues(const Eigen::VectorXd& x, double sigma,
                                      const Eigen::VectorXd&, double* values) const {
  double f;
  if (!p_->Evaluate(VecN<N>(x), &f, nullptr, &hessian_values_)) return false;
  if (w_ > 0) hessian_values_.noalias() += w_ * (p_->F().transpose() * p_->F());
  for (int i = 0, k = 0; i < n_; ++i)
    for (int j = 0; j <= i; ++j, ++k) values[k] = sigma * hessian_values_(i, j);
  return true;
}

template <int N>
bool Eq8Formulation<N>::Residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r,
                                  Eigen::MatrixXd* jacobian) const {
  if (!least_squares() || !llt_ok_) return false;
  const VecN<N> rates = x;
  const double sw = std::sqrt(w_);
  r->resize(n_ + 3);
  r->head(n_) = llt_.matrixU() * rates + Linv_n_;  // Lᵀγ̇ + L⁻¹n
  r->tail(3) = sw * (p_->F() * rates - p_->u());
  if (jacobian) {
    jacobian->resize(n_ + 3, n_);
    jacobian->topRows(n_) = llt_.matrixU();
    jacobian->bottomRows(3) = sw * p_->F();
  }
  return r->allFinite();
}

FormulationSolverOptions FormulationOptionsFor(const SolverOptions& o) {
  FormulationSolverOptions f;
  f.max_iterations = o.max_iterations;
  f.tolerance = o.tolerance;
  f.constraint_tolerance = o.constraint_tolerance;
  f.backend_options = o.backend_options;
  f.accept_acceptable = false;  // a step either meets the tolerance or falls back to eq. (7)
  f.max_evaluations = o.max_iterations + 1;  // NLopt: the budget of SolverOptions::max_iterations
  f.bound_relax = 0;
  return f;
}

namespace {

template <int N>
class FormulationBackend final : public SolverBackend<N> {
 public:
  FormulationBackend(std::unique_ptr<FormulationSolver> solver, const SolverOptions& o)
      : solver_(std::move(solver)),
        eq8_(o.problem, o.rate_bound, o.torque_weight),
        relaxed_(o.problem, o.rate_bound, o.relax_weight),
        residual_tolerance_(std::max(1e-9, 1e3 * o.constraint_tolerance)) {
    std::string why;
    if (!solver_->Accepts(eq8_, &why)) throw std::invalid_argument(why);
  }
  const char* name() const override { return solver_->name(); }

  SolverSummary Solve(const SteeringProblem<N>& problem, const VecN<N>& warm_start,
                      VecN<N>* rates) override {
    eq8_.Set(&problem, warm_start);
    SolverSummary s = solver_->Solve(eq8_, &x_);
    const bool equality = eq8_.torque_weight() == 0;
    // A solver may stop on its step test with the equality unmet (NLopt's SLSQP does when no rates
    // within the bound give u): that is not a solution of eq. (8).
    if (equality && s.termination == Termination::kConverged && x_.size() == problem.num_rates() &&
        !(problem.ConstraintResidual(VecN<N>(x_)) <= residual_tolerance_))
      s.termination = Termination::kInfeasible;
    if (eq8_.bounded() && equality && s.termination != Termination::kConverged) {
      std::string why;
      if (solver_->Accepts(relaxed_, &why)) {  // no torque within the bound: the nearest
        relaxed_.Set(&problem, warm_start);
        const int first = s.iterations;
        s = solver_->Solve(relaxed_, &x_);
        s.iterations += first;
        s.torque_relaxed = true;
      }
    }
    *rates = x_.size() == problem.num_rates()
                 ? VecN<N>(x_)
                 : VecN<N>::Constant(problem.num_rates(), std::nan(""));
    return s;
  }

 private:
  std::unique_ptr<FormulationSolver> solver_;
  Eq8Formulation<N> eq8_, relaxed_;
  double residual_tolerance_;  // ‖F γ̇ − u‖₂ of a solution of the equality problem
  Eigen::VectorXd x_;
};

}  // namespace

template <int N>
std::unique_ptr<SolverBackend<N>> MakeFormulationBackend(std::unique_ptr<FormulationSolver> solver,
                                                         const SolverOptions& options) {
  if (!solver) throw std::invalid_argument("formulation back-end: no solver given");
  std::string error;
  if (!options.IsValid(&error))
    throw std::invalid_argument(std::string(solver->name()) + " back-end: " + error);
  return std::make_unique<FormulationBackend<N>>(std::move(solver), options);
}

template class Eq8Formulation<4>;
template class Eq8Formulation<kDynamic>;
template std::unique_ptr<SolverBackend<4>> MakeFormulationBackend<4>(
    std::unique_ptr<FormulationSolver>, const SolverOptions&);
template std::unique_ptr<SolverBackend<kDynamic>> MakeFormulationBackend<kDynamic>(
    std::unique_ptr<FormulationSolver>, const SolverOptions&);

}  // namespace cmglab
