// Ceres adapters: eq. (8)'s reduced problem as a ceres::FirstOrderFunction, and any bounded
// least-squares Formulation as a ceres::Problem; Ceres' termination back (what and why:
// ceres_backend.hpp). The only Ceres translation unit.
#include "ceres_backend.hpp"

#include <ceres/cost_function.h>
#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cmglab/steering/eq8_formulation.hpp"

namespace cmglab::solvers {

namespace {

// f(z) = φ(γ̇ₚ + Zz) of the problem set before each solve.
template <int N>
class ReducedObjective final : public ceres::FirstOrderFunction {
 public:
  explicit ReducedObjective(int dim) : dim_(dim) {}
  void set_problem(const SteeringProblem<N>* p) { problem_ = p; }
  int NumParameters() const override { return dim_; }
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Map<const VecZ<N>> z(parameters, dim_);
    if (gradient == nullptr) return problem_->EvaluateReduced(z, cost, nullptr, nullptr);
    VecZ<N> g;
    if (!problem_->EvaluateReduced(z, cost, &g, nullptr)) return false;
    Eigen::Map<VecZ<N>>(gradient, dim_) = g;
    return true;
  }

 private:
  int dim_;
  const SteeringProblem<N>* problem_ = nullptr;
};

template <int N>
class CeresBackend final : public SolverBackend<N> {
 public:
  explicit CeresBackend(const SolverOptions& o) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("ceres back-end: " + error);
    RequireKnownBackendOptions(o, "ceres", {});
    options_.line_search_direction_type = ceres::BFGS;
    options_.line_search_type = ceres::WOLFE;
    options_.max_num_iterations = o.max_iterations;
    options_.gradient_tolerance = o.tolerance;
    options_.function_tolerance = std::numeric_limits<double>::epsilon();
    options_.parameter_tolerance = std::numeric_limits<double>::epsilon();
    options_.logging_type = ceres::SILENT;
    options_.minimizer_progress_to_stdout = false;
    if (!options_.IsValid(&error)) throw std::invalid_argument("ceres back-end: " + error);
  }

  const char* name() const override { return "ceres"; }

  SolverSummary Solve(const SteeringProblem<N>& problem, const VecN<N>& warm_start,
                      VecN<N>* rates) override {
    const int dim = problem.null_dim();
    if (!gradient_problem_ || function_->NumParameters() != dim) {
      function_ = new ReducedObjective<N>(dim);
      gradient_problem_ = std::make_unique<ceres::GradientProblem>(function_);  // owns it
    }
    function_->set_problem(&problem);
    VecZ<N> z = problem.ReducedFromRates(warm_start);
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(options_, *gradient_problem_, z.data(), &summary);
    function_->set_problem(nullptr);

    SolverSummary s;
    s.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
    switch (summary.termination_type) {
      case ceres::CONVERGENCE:
      case ceres::USER_SUCCESS:
        s.termination = Termination::kConverged;
        break;
      case ceres::NO_CONVERGENCE:
        s.termination = Termination::kMaxIterations;
        break;
      default:
        s.termination = Termination::kFailed;
        break;
    }
    *rates = problem.RatesFromReduced(z);
    return s;
  }

 private:
  ceres::GradientProblemSolver::Options options_;
  ReducedObjective<N>* function_ = nullptr;  // owned by gradient_problem_
  std::unique_ptr<ceres::GradientProblem> gradient_problem_;
};

// r(x) of a least-squares formulation, one parameter block x ∈ ℝⁿ.
class FormulationResiduals final : public ceres::CostFunction {
 public:
  explicit FormulationResiduals(const Formulation* f) : f_(f) {
    set_num_residuals(f->num_residuals());
    mutable_parameter_block_sizes()->assign(1, f->num_variables());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = f_->num_variables(), m = num_residuals();
    x_ = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (!f_->Residuals(x_, &r_, want_jacobian ? &J_ : nullptr) || r_.size() != m) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, m) = r_;
    if (want_jacobian)  // Ceres' Jacobian blocks are row-major
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], m, n) = J_;
    return true;
  }

 private:
  const Formulation* f_;
  mutable Eigen::VectorXd x_, r_;
  mutable Eigen::MatrixXd J_;
};

class CeresFormulationSolver final : public FormulationSolver {
 public:
  explicit CeresFormulationSolver(const FormulationSolverOptions& o) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("ceres back-end: " + error);
    for (const auto& [key, value] : o.backend_options)
      throw std::invalid_argument("ceres back-end: unknown option '" + key + "' (known: none)");
    options_.linear_solver_type = ceres::DENSE_QR;
    options_.max_num_iterations = o.max_iterations;
    options_.gradient_tolerance = o.tolerance;
    options_.function_tolerance = std::numeric_limits<double>::epsilon();
    options_.parameter_tolerance = std::numeric_limits<double>::epsilon();
    stationary_tolerance_ = std::max(1e-6, o.tolerance);
    options_.logging_type = ceres::SILENT;
    options_.minimizer_progress_to_stdout = false;
    options_.num_threads = 1;
    if (!options_.IsValid(&error)) throw std::invalid_argument("ceres back-end: " + error);
  }
  const char* name() const override { return "ceres"; }
  bool Accepts(const Formulation& f, std::string* why) const override {
    if (f.num_residuals() > 0 && f.num_constraints() == 0) return true;
    if (why)
      *why = "ceres back-end: formulation '" + f.name() +
             "' is not a bounded least-squares problem (Ceres solves only those: no constraints, "
             "bounds on the variables, a sum of squares)";
    return false;
  }

  SolverSummary Solve(const Formulation& f, Eigen::VectorXd* x) override {
    SolverSummary s;
    const int n = f.num_variables();
    if (!Accepts(f, nullptr)) {
      s.termination = Termination::kFailed;
      x->setConstant(n, std::numeric_limits<double>::quiet_NaN());
      return s;
    }
    Eigen::VectorXd lo, up, r;
    f.VariableBounds(&lo, &up);
    f.StartingPoint(x);
    *x = x->cwiseMax(lo).cwiseMin(up);
    if (!f.Residuals(*x, &r, nullptr)) {  // e.g. eq8 at an indefinite B: no least-squares form
      s.termination = Termination::kNonFinite;
      return s;
    }
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    FormulationResiduals residuals(&f);
    problem.AddResidualBlock(&residuals, nullptr, x->data());
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(lo[i])) problem.SetParameterLowerBound(x->data(), i, lo[i]);
      if (std::isfinite(up[i])) problem.SetParameterUpperBound(x->data(), i, up[i]);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options_, &problem, &summary);
    s.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
    s.termination = summary.termination_type == ceres::CONVERGENCE ? Termination::kConverged
                    : summary.termination_type == ceres::NO_CONVERGENCE
                        ? Termination::kMaxIterations
                        : Termination::kFailed;
    if (!x->allFinite() && s.termination == Termination::kConverged)
      s.termination = Termination::kNonFinite;
    // Ceres' projected trust region can stall at an active bound and still report CONVERGENCE
    // (on rate-bounded eq. 8 it stopped up to 0.1 rad/s from the exact minimiser on its function
    // tolerance): converged only if the first-order conditions hold at x.
    if (s.termination == Termination::kConverged && !Stationary(f, *x, lo, up))
      s.termination = Termination::kFailed;
    return s;
  }

 private:
  // The projected gradient of ½‖r‖², Jᵀr with the components that push out of an active bound
  // dropped, is ≤ stationary_tolerance_ (1 + max|r|).
  bool Stationary(const Formulation& f, const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                  const Eigen::VectorXd& up) const {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    if (!f.Residuals(x, &r, &J)) return false;
    const Eigen::VectorXd g = J.transpose() * r;
    double worst = 0;
    for (int i = 0; i < x.size(); ++i) {
      const double slack = 1e-9 * (1 + std::abs(x[i]));
      double gi = g[i];
      if (x[i] <= lo[i] + slack) gi = std::min(gi, 0.0);  // pushing below the lower bound
      if (x[i] >= up[i] - slack) gi = std::max(gi, 0.0);
      worst = std::max(worst, std::abs(gi));
    }
    return worst <= stationary_tolerance_ * (1 + r.cwiseAbs().maxCoeff());
  }

  ceres::Solver::Options options_;
  double stationary_tolerance_ = 1e-6;
};

}  // namespace

std::unique_ptr<FormulationSolver> MakeCeresFormulationSolver(const FormulationSolverOptions& o) {
  return std::make_unique<CeresFormulationSolver>(o);
}

// Unbounded eq. (8) with the torque an equality: the null-space adapter. Otherwise the
// Eq8Formulation, which the formulation adapter accepts when it is a least-squares problem.
template <int N>
std::unique_ptr<SolverBackend<N>> MakeCeresBackend(const SolverOptions& o) {
  if (std::isinf(o.rate_bound) && o.torque_weight == 0) return std::make_unique<CeresBackend<N>>(o);
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("ceres back-end: " + error);
  return MakeFormulationBackend<N>(MakeCeresFormulationSolver(FormulationOptionsFor(o)), o);
}
template std::unique_ptr<SolverBackend<4>> MakeCeresBackend<4>(const SolverOptions&);
template std::unique_ptr<SolverBackend<kDynamic>> MakeCeresBackend<kDynamic>(const SolverOptions&);

}  // namespace cmglab::solvers
