// The NLopt adapter: any Formulation (cmglab/steering/formulation.hpp) as an nlopt::opt, and
// NLopt's result codes back; eq. (8) is one such formulation (Eq8Formulation). What and why:
// nlopt_backend.hpp.
#include "nlopt_backend.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "cmglab/steering/eq8_formulation.hpp"

namespace cmglab::solvers {

namespace {

using Vec = Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class NloptFormulationSolver final : public FormulationSolver {
 public:
  explicit NloptFormulationSolver(const FormulationSolverOptions& o)
      : options_(o), auglag_(IsAuglag(o)) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("nlopt back-end: " + error);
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
    const unsigned un = static_cast<unsigned>(n);
    nlopt::opt opt(
        auglag_ ? (HasInequalities(f) ? nlopt::AUGLAG : nlopt::AUGLAG_EQ) : nlopt::LD_SLSQP, un);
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
    SetStops(&opt);
    if (auglag_) {  // unconstrained (bounded) sub-problems by L-BFGS
      nlopt::opt local(nlopt::LD_LBFGS, un);
      SetStops(&local);
      opt.set_local_optimizer(local);
    }
    return opt;
  }

  // xtol_rel = xtol_abs = tolerance, ftol_rel = objective_tolerance (if > 0), maxeval =
  // max_evaluations, or 5 max_iterations + 1 (NLopt counts objective evaluations; SLSQP's line
  // searches take several per iteration).
  void SetStops(nlopt::opt* opt) const {
    opt->set_xtol_rel(options_.tolerance);
    opt->set_xtol_abs(options_.tolerance);
    if (options_.objective_tolerance > 0) opt->set_ftol_rel(options_.objective_tolerance);
    opt->set_maxeval(options_.max_evaluations > 0 ? options_.max_evaluations
                                                  : 5 * options_.max_iterations + 1);
  }
  static bool HasInequalities(const Formulation& f) {
    Vec lo, up;
    f.ConstraintBounds(&lo, &up);
    for (int i = 0; i < lo.size(); ++i)
      if (lo[i] != up[i]) return true;
    return false;
  }
  // The "algorithm" option: "slsqp" (default) or "auglag"; any other key or value throws.
  static bool IsAuglag(const FormulationSolverOptions& o) {
    for (const auto& [key, value] : o.backend_options)
      if (key != "algorithm")
        throw std::invalid_argument("nlopt back-end: unknown option '" + key +
                                    "' (known: algorithm)");
    const auto it = o.backend_options.find("algorithm");
    if (it == o.backend_options.end() || it->second == "slsqp") return false;
    if (it->second == "auglag") return true;
    throw std::invalid_argument("nlopt back-end: unknown algorithm '" + it->second +
                                "' (known: slsqp, auglag)");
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
  bool auglag_;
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

// Eq. (8) is an Eq8Formulation solved by the formulation adapter above.
CMGLAB_DEFINE_FORMULATION_SOLVER_BACKEND(MakeNloptBackend, MakeNloptFormulationSolver)

}  // namespace cmglab::solvers
