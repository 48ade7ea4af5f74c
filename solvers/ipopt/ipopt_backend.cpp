// The Ipopt adapter: any Formulation (cmglab/steering/formulation.hpp) as an Ipopt TNLP that
// forwards to it, with its sparse Jacobian and Hessian structures, under the process-wide Ipopt
// lock; eq. (8) is one such formulation (Eq8Formulation). Ipopt's return status back onto the one
// Termination enum.
#include "ipopt_backend.hpp"

#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "cmglab/steering/eq8_formulation.hpp"

namespace cmglab::solvers {

namespace {

// Ipopt 3.11 with Debian's sequential MUMPS keeps process-wide state (MUMPS' Fortran module
// variables): two set-ups, solves or tear-downs at once corrupt it (a Monte Carlo sweep with an
// Ipopt case on two threads died in MUMPS with "Attempt to DEALLOCATE unallocated 'load_flops'").
// Every call into Ipopt holds this lock, so Ipopt solvers may be used from any number of threads;
// their solves then run one at a time. A namespace-scope std::mutex is constant-initialised: no
// guard variable that a thread could wait on.
std::mutex g_ipopt_mutex;

// Solve_Succeeded is kConverged, and Solved_To_Acceptable_Level too if `acceptable_converges`
// (FormulationSolverOptions::accept_acceptable; eq. (8) treats it as a failure, so that SolverLaw
// falls back to eq. (7)); iteration or time limits kMaxIterations; an invalid number kNonFinite;
// infeasibility or too few degrees of freedom kInfeasible; exceptions kException; the rest kFailed.
Termination FromIpopt(Ipopt::ApplicationReturnStatus status, bool acceptable_converges) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return Termination::kConverged;
    case Ipopt::Solved_To_Acceptable_Level:
      return acceptable_converges ? Termination::kConverged : Termination::kFailed;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return Termination::kMaxIterations;
    case Ipopt::Invalid_Number_Detected:
      return Termination::kNonFinite;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return Termination::kInfeasible;
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Unrecoverable_Exception:
      return Termination::kException;
    default:
      return Termination::kFailed;
  }
}

using Ipopt::Index;
using Ipopt::Number;
using Vec = Eigen::VectorXd;

class FormulationTnlp final : public Ipopt::TNLP {
 public:
  void Begin(const Formulation* f) {
    f_ = f;
    solution_.setConstant(f->num_variables(), std::numeric_limits<double>::quiet_NaN());
  }
  void End() { f_ = nullptr; }
  const Vec& solution() const { return solution_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = f_->num_variables();
    m = f_->num_constraints();
    nnz_jac_g = static_cast<Index>(f_->JacobianStructure().size());
    nnz_h_lag = static_cast<Index>(f_->HessianStructure().size());
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    Vec lo, up;
    f_->VariableBounds(&lo, &up);
    for (Index i = 0; i < n; ++i) x_l[i] = Clamp(lo[i]), x_u[i] = Clamp(up[i]);
    f_->ConstraintBounds(&lo, &up);
    for (Index j = 0; j < m; ++j) g_l[j] = Clamp(lo[j]), g_u[j] = Clamp(up[j]);
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // not asked for with the default options
    if (init_x) {
      Vec start;
      f_->StartingPoint(&start);
      if (start.size() != n) return false;
      Eigen::Map<Vec>(x, n) = start;
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return f_->Objective(Map(x, n), &obj_value, nullptr);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    double f;
    if (!f_->Objective(Map(x, n), &f, &gradient_)) return false;
    Eigen::Map<Vec>(grad_f, n) = gradient_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (!f_->Constraints(Map(x, n), &constraints_) || constraints_.size() != m) return false;
    Eigen::Map<Vec>(g, m) = constraints_;
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      const auto& s = f_->JacobianStructure();
      for (size_t k = 0; k < s.size(); ++k) iRow[k] = s[k].row, jCol[k] = s[k].col;
      return true;
    }
    return f_->JacobianValues(Map(x, n), values);
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      const auto& s = f_->HessianStructure();
      for (size_t k = 0; k < s.size(); ++k) iRow[k] = s[k].row, jCol[k] = s[k].col;
      return true;
    }
    multipliers_ = Eigen::Map<const Vec>(lambda, m);
    return f_->HessianValues(Map(x, n), obj_factor, multipliers_, values);
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Map(x, n);
  }

 private:
  static constexpr double kNoBound = 2e19;  // beyond nlp_{lower,upper}_bound_inf (±1e19)
  static double Clamp(double b) { return std::max(-kNoBound, std::min(kNoBound, b)); }
  static Vec Map(const Number* x, Index n) { return Eigen::Map<const Vec>(x, n); }
  const Formulation* f_ = nullptr;
  Vec solution_, gradient_, constraints_, multipliers_;
};

class IpoptFormulationSolver final : public FormulationSolver {
 public:
  explicit IpoptFormulationSolver(const FormulationSolverOptions& o)
      : accept_acceptable_(o.accept_acceptable) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("ipopt back-end: " + error);
    for (const auto& [key, value] : o.backend_options)
      throw std::invalid_argument("ipopt back-end: unknown option '" + key + "' (known: none)");
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);
    app_ = IpoptApplicationFactory();
    auto opt = app_->Options();
    const bool ok = opt->SetIntegerValue("print_level", 0) && opt->SetStringValue("sb", "yes") &&
                    opt->SetIntegerValue("max_iter", o.max_iterations) &&
                    opt->SetNumericValue("tol", o.tolerance) &&
                    opt->SetNumericValue("constr_viol_tol", o.constraint_tolerance) &&
                    // MUMPS' default 1000 % workspace margin: allocating it cost more than the
                    // factorisations of an mpc solve (callgrind, docs/solvers.md#the-mpc-law);
                    // Ipopt enlarges the workspace itself if MUMPS asks for more.
                    opt->SetIntegerValue("mumps_mem_percent", 5) &&
                    // No "solved to acceptable level" unless it counts as converged.
                    (o.accept_acceptable || opt->SetIntegerValue("acceptable_iter", 0)) &&
                    opt->SetNumericValue("bound_relax_factor", o.bound_relax);
    std::istringstream no_options_file;  // Initialize() would read ./ipopt.opt
    if (!ok || app_->Initialize(no_options_file) != Ipopt::Solve_Succeeded)
      throw std::runtime_error("ipopt formulation solver: setting Ipopt's options failed");
    nlp_ = new FormulationTnlp();
    tnlp_ = nlp_;
  }
  ~IpoptFormulationSolver() override {
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);  // MUMPS' tear-down touches its globals
    tnlp_ = nullptr;
    app_ = nullptr;
  }
  IpoptFormulationSolver(const IpoptFormulationSolver&) = delete;
  IpoptFormulationSolver& operator=(const IpoptFormulationSolver&) = delete;

  const char* name() const override { return "ipopt"; }

  SolverSummary Solve(const Formulation& f, Eigen::VectorXd* x) override {
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);
    auto opt = app_->Options();
    opt->SetStringValue("jac_c_constant", f.LinearConstraints() ? "yes" : "no");
    // With linear constraints the first Newton step gives the multipliers: Ipopt's least-squares
    // estimate (one more factorisation, 14 % of an mpc solve) is skipped, as for eq. (8).
    opt->SetNumericValue("constr_mult_init_max", f.LinearConstraints() ? 0.0 : 1000.0);
    opt->SetStringValue("hessian_constant", f.ConstantHessian() ? "yes" : "no");
    nlp_->Begin(&f);
    // Same structure as the last solve: keep Ipopt's algorithm objects.
    const Shape shape{&f, f.num_variables(), f.num_constraints(), f.JacobianStructure().size(),
                      f.HessianStructure().size()};
    const Ipopt::ApplicationReturnStatus status =
        shape == shape_ ? app_->ReOptimizeTNLP(tnlp_) : app_->OptimizeTNLP(tnlp_);
    shape_ = shape;
    nlp_->End();
    SolverSummary s;
    s.termination = FromIpopt(status, accept_acceptable_);
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
    s.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
    *x = nlp_->solution();
    if (!x->allFinite() && s.termination == Termination::kConverged)
      s.termination = Termination::kNonFinite;
    return s;
  }

 private:
  struct Shape {
    const Formulation* f = nullptr;  // a formulation's structure is fixed for its size
    int n = -1, m = -1;
    size_t nnz_jac = 0, nnz_h = 0;
    bool operator==(const Shape&) const = default;
  };
  bool accept_acceptable_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  FormulationTnlp* nlp_ = nullptr;  // owned by tnlp_
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp_;
  Shape shape_;
};

}  // namespace

std::unique_ptr<FormulationSolver> MakeIpoptFormulationSolver(const FormulationSolverOptions& o) {
  return std::make_unique<IpoptFormulationSolver>(o);
}

// Eq. (8) is an Eq8Formulation solved by the formulation adapter above.
CMGLAB_DEFINE_FORMULATION_SOLVER_BACKEND(MakeIpoptBackend, MakeIpoptFormulationSolver)

}  // namespace cmglab::solvers
