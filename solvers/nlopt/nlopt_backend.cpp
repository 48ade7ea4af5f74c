// NLopt adapter: eq. (8) as an nlopt::opt with one vector equality constraint, and NLopt's result
// codes back (formulation and why: nlopt_backend.hpp).
#include "nlopt_backend.hpp"

#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

namespace cmglab::solvers {

namespace {

template <int N>
class NloptBackend final : public SolverBackend<N> {
 public:
  explicit NloptBackend(const SolverOptions& o) : options_(o), auglag_(IsAuglag(o)) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("nlopt back-end: " + error);
    if constexpr (N != kDynamic) Build(N);
  }

  const char* name() const override { return "nlopt"; }

  SolverSummary Solve(const SteeringProblem<N>& problem, const VecN<N>& warm_start,
                      VecN<N>* rates) override {
    const int n = problem.num_rates();
    if (!opt_ || n != n_) Build(n);
    problem_ = &problem;
    non_finite_ = false;
    evaluations_ = 0;
    x_.assign(warm_start.data(), warm_start.data() + n);
    double f = 0;
    SolverSummary s;
    try {
      const nlopt::result r = opt_->optimize(x_, f);
      s.termination = (r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED)
                          ? Termination::kMaxIterations
                          : Termination::kConverged;  // SUCCESS, STOPVAL, FTOL, XTOL reached
    } catch (const nlopt::forced_stop&) {
      s.termination = non_finite_ ? Termination::kNonFinite : Termination::kFailed;
    } catch (const nlopt::roundoff_limited&) {
      s.termination = Termination::kFailed;
    } catch (const std::runtime_error&) {  // NLOPT_FAILURE
      s.termination = Termination::kFailed;
    } catch (const std::invalid_argument&) {
      s.termination = Termination::kFailed;
    }
    problem_ = nullptr;
    s.iterations = evaluations_;
    *rates = Eigen::Map<const VecN<N>>(x_.data(), n);
    return s;
  }

 private:
  void Build(int n) {
    n_ = n;
    const bool auglag = auglag_;
    opt_ = std::make_unique<nlopt::opt>(auglag ? nlopt::AUGLAG_EQ : nlopt::LD_SLSQP, n);
    opt_->set_min_objective(&NloptBackend::Objective, this);
    opt_->add_equality_mconstraint(&NloptBackend::Constraint, this,
                                   std::vector<double>(3, options_.constraint_tolerance));
    opt_->set_xtol_rel(options_.tolerance);
    opt_->set_xtol_abs(options_.tolerance);
    opt_->set_maxeval(options_.max_iterations + 1);
    if (auglag) {
      nlopt::opt local(nlopt::LD_LBFGS, n);
      local.set_xtol_rel(options_.tolerance);
      local.set_xtol_abs(options_.tolerance);
      local.set_maxeval(options_.max_iterations + 1);
      opt_->set_local_optimizer(local);
    }
    x_.resize(n);
  }

  static double Objective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<NloptBackend*>(data);
    ++self->evaluations_;
    const Eigen::Map<const VecN<N>> r(x, n);
    double f = HUGE_VAL;
    const bool ok = grad ? self->problem_->Evaluate(r, &f, &self->gradient_, nullptr)
                         : self->problem_->Evaluate(r, &f, nullptr, nullptr);
    if (!ok) {
      self->non_finite_ = true;
      self->opt_->force_stop();
      return HUGE_VAL;
    }
    if (grad) Eigen::Map<VecN<N>>(grad, n) = self->gradient_;
    return f;
  }

  // result = F x − u; grad (3 × n, row-major) = F.
  static void Constraint(unsigned, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
    const auto* self = static_cast<const NloptBackend*>(data);
    const Mat3N<N>& F = self->problem_->F();
    Eigen::Map<Vec3> g(result);
    g.noalias() = F * Eigen::Map<const VecN<N>>(x, n);
    g -= self->problem_->u();
    if (grad) Eigen::Map<Eigen::Matrix<double, 3, N, Eigen::RowMajor>>(grad, 3, n) = F;
  }

  // The "algorithm" option: "slsqp" (default) or "auglag"; any other key or value throws.
  static bool IsAuglag(const SolverOptions& o) {
    RequireKnownBackendOptions(o, "nlopt", {"algorithm"});
    const auto it = o.backend_options.find("algorithm");
    if (it == o.backend_options.end() || it->second == "slsqp") return false;
    if (it->second == "auglag") return true;
    throw std::invalid_argument("nlopt back-end: unknown algorithm '" + it->second +
                                "' (known: slsqp, auglag)");
  }

  SolverOptions options_;
  bool auglag_;
  int n_ = -1;
  std::unique_ptr<nlopt::opt> opt_;  // holds `this` in its callbacks: never copied or moved
  std::vector<double> x_;
  const SteeringProblem<N>* problem_ = nullptr;
  VecN<N> gradient_;
  bool non_finite_ = false;
  int evaluations_ = 0;
};

}  // namespace

CMGLAB_DEFINE_SOLVER_BACKEND(MakeNloptBackend, NloptBackend)

}  // namespace cmglab::solvers
