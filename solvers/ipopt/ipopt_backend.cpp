// Ipopt adapter: eq. (8) as an Ipopt TNLP and Ipopt's return status back (formulation and why:
// ipopt_backend.hpp).
#include "ipopt_backend.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "ipopt_common.hpp"

namespace cmglab::solvers {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// The TNLP of the problem set before each solve: x = γ̇, g(x) = F x, g_l = g_u = u.
template <int N>
class SteeringTnlp final : public Ipopt::TNLP {
 public:
  void Begin(const SteeringProblem<N>* p, const VecN<N>* start) {
    problem_ = p;
    start_ = start;
    solution_.setConstant(p->num_rates(), std::numeric_limits<double>::quiet_NaN());
  }
  void End() { problem_ = nullptr; }
  const VecN<N>& solution() const { return solution_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = problem_->num_rates();
    m = 3;
    nnz_jac_g = 3 * n;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kNoBound;
      x_u[i] = kNoBound;
    }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = problem_->u()[j];
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // not asked for with the default options
    if (init_x) Eigen::Map<VecN<N>>(x, n) = *start_;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return problem_->Evaluate(Eigen::Map<const VecN<N>>(x, n), &obj_value, nullptr, nullptr);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    double f;
    if (!problem_->Evaluate(Eigen::Map<const VecN<N>>(x, n), &f, &gradient_, nullptr)) return false;
    Eigen::Map<VecN<N>>(grad_f, n) = gradient_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    Eigen::Map<Vec3> gv(g);
    gv.noalias() = problem_->F() * Eigen::Map<const VecN<N>>(x, n);
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    for (Index j = 0, k = 0; j < 3; ++j) {
      for (Index i = 0; i < n; ++i, ++k) {
        if (values == nullptr) {
          iRow[k] = j;
          jCol[k] = i;
        } else {
          values[k] = problem_->F()(j, i);
        }
      }
    }
    return true;
  }
  // Lower triangle of σ_f ∇²φ; the linear constraints add nothing.
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index i = 0, k = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    double f;
    if (!problem_->Evaluate(Eigen::Map<const VecN<N>>(x, n), &f, nullptr, &hessian_)) return false;
    for (Index i = 0, k = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) values[k] = obj_factor * hessian_(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const VecN<N>>(x, n);
  }

 private:
  static constexpr double kNoBound = 2e19;  // beyond nlp_{lower,upper}_bound_inf (±1e19)
  const SteeringProblem<N>* problem_ = nullptr;
  const VecN<N>* start_ = nullptr;
  VecN<N> solution_, gradient_;
  MatN<N> hessian_;
};

// Ipopt 3.11 with Debian's sequential MUMPS keeps process-wide state (MUMPS' Fortran module
// variables): two set-ups, solves or tear-downs at once corrupt it (a Monte Carlo sweep with an
// Ipopt case on two threads died in MUMPS with "Attempt to DEALLOCATE unallocated 'load_flops'").
// Every call into Ipopt holds this lock, so Ipopt laws may be used from any number of threads;
// their solves then run one at a time. A namespace-scope std::mutex is constant-initialised: no
// guard variable that a thread could wait on. Defined below, outside this anonymous namespace:
// the formulation adapter (ipopt_formulation.cpp) takes the same lock.

template <int N>
class IpoptBackend final : public SolverBackend<N> {
 public:
  explicit IpoptBackend(const SolverOptions& o) {
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument("ipopt back-end: " + error);
    RequireKnownBackendOptions(o, "ipopt", {});
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);
    app_ = IpoptApplicationFactory();
    auto opt = app_->Options();
    bool ok =
        opt->SetIntegerValue("print_level", 0) && opt->SetStringValue("sb", "yes") &&
        opt->SetIntegerValue("max_iter", o.max_iterations) &&
        opt->SetNumericValue("tol", o.tolerance) &&
        opt->SetNumericValue("constr_viol_tol", o.constraint_tolerance) &&
        opt->SetIntegerValue("acceptable_iter", 0) &&
        opt->SetStringValue("jac_c_constant", "yes") &&
        opt->SetStringValue("hessian_constant", o.problem == ProblemKind::kModel ? "yes" : "no") &&
        // Cost, not accuracy: with linear constraints the first Newton step yields the
        // multipliers, so Ipopt's least-squares estimate (one more factorisation) is
        // skipped; MUMPS' default 1000 % workspace margin costs more to allocate than the
        // 7×7 KKT system costs to factorise.
        opt->SetNumericValue("constr_mult_init_max", 0.0) &&
        opt->SetIntegerValue("mumps_mem_percent", 5);
    std::istringstream no_options_file;  // Initialize() would read ./ipopt.opt
    ok = ok && app_->Initialize(no_options_file) == Ipopt::Solve_Succeeded;
    if (!ok) throw std::runtime_error("ipopt back-end: setting Ipopt's options failed");
    nlp_ = new SteeringTnlp<N>();
    tnlp_ = nlp_;
  }

  ~IpoptBackend() override {
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);  // MUMPS' tear-down touches its globals
    tnlp_ = nullptr;
    app_ = nullptr;
  }
  IpoptBackend(const IpoptBackend&) = delete;
  IpoptBackend& operator=(const IpoptBackend&) = delete;

  const char* name() const override { return "ipopt"; }

  SolverSummary Solve(const SteeringProblem<N>& problem, const VecN<N>& warm_start,
                      VecN<N>* rates) override {
    std::lock_guard<std::mutex> lock(g_ipopt_mutex);
    nlp_->Begin(&problem, &warm_start);
    // The structure (n, 3 constraints, dense Jacobian and Hessian) is the same every step:
    // ReOptimizeTNLP keeps Ipopt's algorithm objects and linear solver instead of rebuilding them.
    const int n = problem.num_rates();
    const Ipopt::ApplicationReturnStatus status =
        n == solved_n_ ? app_->ReOptimizeTNLP(tnlp_) : app_->OptimizeTNLP(tnlp_);
    solved_n_ = n;
    nlp_->End();
    SolverSummary s;
    s.termination = FromIpopt(status, false);
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
    s.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
    *rates = nlp_->solution();
    return s;
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  SteeringTnlp<N>* nlp_ = nullptr;  // owned by tnlp_
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp_;
  int solved_n_ = -1;  // size of the last problem solved (-1: none yet)
};

}  // namespace

std::mutex g_ipopt_mutex;

CMGLAB_DEFINE_SOLVER_BACKEND(MakeIpoptBackend, IpoptBackend)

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

}  // namespace cmglab::solvers
