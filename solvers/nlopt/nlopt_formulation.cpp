// NLopt adapter for any Formulation (cmglab/steering/formulation.hpp): SLSQP (LD_SLSQP) with the
// formulation's bounds, its equality rows (g_l = g_u) as one vector equality constraint and its
// other finite bounds of g as one vector inequality constraint, the Jacobian dense (SLSQP is a
// dense method; NLopt takes no Hessian). Iterations are reported as objective evaluations, as the
// eq. (8) adapter reports them.
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "nlopt_backend.hpp"

namespace cmglab::solvers {

namespace {

using Vec = Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class NloptFormulationSolver final : public FormulationSolver {
 public:
  explicit NloptFormulationSolver(const FormulationSolverOptions& o) : options_(o) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("nlopt formulation solver: " + error);
    for (const auto& [key, value] : o.backend_options)
      throw std::invalid_argument("nlopt formulation solver: unknown option '" + key +
                                  "' (known: none)");
  }
  const char* name() const override { return "nlopt"; }

  SolverSummary Solve(const Formulation& f, Eigen::VectorXd* x) override {
    f_ = &f;
    evaluations_ = 0;
    non_finite_ = false;
    SolverSummary s;
    std::vector<double> xv;
    try {
      nlopt::opt opt = Build(f, &xv);
      double value = 0;
      const nlopt::result r = opt.optimize(xv, value);
      s.termination = (r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED)
                          ? Termination::kMaxIterations
                          : Termination::kConverged;  // SUCCESS, STOPVAL, FTOL, XTOL reached
    } catch (const nlopt::forced_stop&) {
      s.termination = non_finite_ ? Termination::kNonFinite : Termination::kFailed;
    } catch (const std::exception&) {  // roundoff_limited, NLOPT_FAILURE, invalid arguments
      s.termination = Termination::kFailed;
    }
    s.iterations = evaluations_;
    *x = Eigen::Map<const Vec>(xv.data(), static_cast<Eigen::Index>(xv.size()));
    if (x->size() != f.num_variables()) x->setConstant(f.num_variables(), std::nan(""));
    f_ = nullptr;
    return s;
  }

 private:
  // The optimiser for f, and the start (clamped into the bounds) in *x.
  nlopt::opt Build(const Formulation& f, std::vector<double>* x) {
    const int n = f.num_variables();
    Vec lo, up, start;
    f.VariableBounds(&lo, &up);
    f.StartingPoint(&start);
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + n));
    opt.set_upper_bounds(std::vector<double>(up.data(), up.data() + n));
    x->resize(n);
    for (int i = 0; i < n; ++i) (*x)[i] = std::min(up[i], std::max(lo[i], start[i]));
    f.ConstraintBounds(&lo, &up);
    equality_.clear();
    upper_.clear();
    lower_.clear();
    for (int i = 0; i < f.num_constraints(); ++i) {
      if (lo[i] == up[i]) {
        equality_.push_back({i, lo[i]});
        continue;
      }
      if (std::isfinite(up[i])) upper_.push_back({i, up[i]});
      if (std::isfinite(lo[i])) lower_.push_back({i, lo[i]});
    }
    opt.set_min_objective(&NloptFormulationSolver::Objective, this);
    const double tol = options_.constraint_tolerance;
    if (!equality_.empty())
      opt.add_equality_mconstraint(&NloptFormulationSolver::Equalities, this,
                                   std::vector<double>(equality_.size(), tol));
    if (!upper_.empty() || !lower_.empty())
      opt.add_inequality_mconstraint(&NloptFormulationSolver::Inequalities, this,
                                     std::vector<double>(upper_.size() + lower_.size(), tol));
    opt.set_xtol_rel(options_.tolerance);
    opt.set_ftol_rel(options_.tolerance);
    opt.set_maxeval(5 * options_.max_iterations);
    return opt;
  }

  static double Objective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<NloptFormulationSolver*>(data);
    ++self->evaluations_;
    double v = HUGE_VAL;
    const Vec xv = Eigen::Map<const Vec>(x, n);
    if (!self->f_->Objective(xv, &v, grad ? &self->gradient_ : nullptr)) {
      self->non_finite_ = true;
      throw nlopt::forced_stop();
    }
    if (grad) Eigen::Map<Vec>(grad, n) = self->gradient_;
    return v;
  }

  // g and its dense Jacobian at x (into g_ and jacobian_).
  void Evaluate(unsigned n, const double* x, bool jacobian) {
    const Vec xv = Eigen::Map<const Vec>(x, n);
    if (!f_->Constraints(xv, &g_)) {
      non_finite_ = true;
      throw nlopt::forced_stop();
    }
    if (jacobian) jacobian_ = DenseJacobian(*f_, xv);
  }

  // result_k = g_i − b_i over the equality rows; grad (rows × n, row-major).
  static void Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
    auto* self = static_cast<NloptFormulationSolver*>(data);
    self->Evaluate(n, x, grad != nullptr);
    Eigen::Map<RowMajor> J(grad, grad ? m : 0, grad ? n : 0);
    for (unsigned k = 0; k < m; ++k) {
      const auto [i, b] = self->equality_[k];
      result[k] = self->g_[i] - b;
      if (grad) J.row(k) = self->jacobian_.row(i);
    }
  }

  // g_i − u_i ≤ 0 for the finite upper bounds, then l_i − g_i ≤ 0 for the finite lower ones.
  static void Inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data) {
    auto* self = static_cast<NloptFormulationSolver*>(data);
    self->Evaluate(n, x, grad != nullptr);
    Eigen::Map<RowMajor> J(grad, grad ? m : 0, grad ? n : 0);
    const size_t nu = self->upper_.size();
    for (unsigned k = 0; k < m; ++k) {
      const bool upper = k < nu;
      const auto [i, b] = upper ? self->upper_[k] : self->lower_[k - nu];
      result[k] = upper ? self->g_[i] - b : b - self->g_[i];
      if (grad && upper) J.row(k) = self->jacobian_.row(i);
      if (grad && !upper) J.row(k) = -self->jacobian_.row(i);
    }
  }

  struct Row {
    int index;
    double bound;
  };
  FormulationSolverOptions options_;
  const Formulation* f_ = nullptr;
  std::vector<Row> equality_, upper_, lower_;
  Vec gradient_, g_;
  Eigen::MatrixXd jacobian_;
  int evaluations_ = 0;
  bool non_finite_ = false;
};

}  // namespace

std::unique_ptr<FormulationSolver> MakeNloptFormulationSolver(const FormulationSolverOptions& o) {
  return std::make_unique<NloptFormulationSolver>(o);
}

}  // namespace cmglab::solvers
