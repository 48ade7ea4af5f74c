// Ceres adapter: translates the reduced problem into a ceres::FirstOrderFunction and Ceres'
// termination back (formulation and why: ceres_backend.hpp). The only Ceres translation unit.
#include "ceres_backend.hpp"

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <limits>
#include <stdexcept>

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

}  // namespace

CMGLAB_DEFINE_SOLVER_BACKEND(MakeCeresBackend, CeresBackend)

}  // namespace cmglab::solvers
