// The `mpc` law: the receding-horizon formulation (cmglab/steering/mpc.hpp) solved every h
// seconds by the formulation solver LawOptions::backend names; the first interval's rates are held
// for h. docs/solvers.md#the-mpc-law.
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cmglab/steering/mpc.hpp"
#include "cmglab/util.hpp"
#include "laws_internal.hpp"

namespace cmglab::internal {

std::vector<LawParameter> MpcParameters() {
  return {
      {"K", 20, 1, 200, "", "horizon: number of control intervals (an integer)"},
      {"h", 0.05, 1e-4, 10, "s", "interval length; one solve per interval, its rates held"},
      {"w_u", 1, 0, 1e6, "",
       "weight of the torque error norm(F rates - u)^2 at both ends of each interval"},
      {"w_u0", 1, 0, 1e6, "", "factor on w_u in the first interval (the one applied)"},
      {"discount", 1, 1e-6, 1, "", "factor discount^j on w_u in interval j (j >= 1)"},
      {"w_V", 1e-3, 0, 1e6, "", "weight of the index V at the end of each interval"},
      {"w_r", 1e-4, 0, 1e6, "", "weight of norm(rates)^2 per interval"},
      {"rate_max", 2, 1e-6, 1e3, "rad/s",
       "bound abs(rate_i) <= rate_max in every interval (and <= the law rate limit)"},
      {"preview", 1, 0, 1, "", "1: u_j = the plant's command at t + jh; 0: the current u held"},
      {"track", 1, 0, 1, "", "1: every step add pinv(F)(u - F rates) to the held rates"},
      {"max_iter", 100, 1, 10000, "", "solver iteration budget per solve"},
      {"starts", 1, 1, 3, "",
       "solves per interval: the warm start, then it +/- spread (best kept)"},
      {"spread", 1, 0, 1e3, "rad/s", "null-motion rate added to the extra starts"},
      {"nudge", 0.1, 0, 1e3, "rad/s", "null-motion rate added to a cold start (breaks symmetry)"},
  };
}

namespace {

MpcSettings SettingsFrom(const LawOptions& o) {
  auto v = [&](const char* name) { return LawParameterValue(o, name); };
  const double K = v("K");
  if (!(K >= 1) || K != std::floor(K))
    throw std::invalid_argument("law 'mpc': parameter mpc.K must be an integer >= 1");
  MpcSettings s;
  s.horizon = static_cast<int>(K);
  s.interval = v("h");
  s.w_torque = v("w_u");
  s.w_index = v("w_V");
  s.w_rate = v("w_r");
  s.w_first = v("w_u0");
  s.discount = v("discount");
  s.rate_max = v("rate_max");
  if (o.rate_limit > 0) s.rate_max = std::min(s.rate_max, o.rate_limit);
  s.index = o.index;
  s.Validate();
  return s;
}

template <int N>
class MpcLaw final : public SteeringLaw<N> {
 public:
  explicit MpcLaw(const LawOptions& o) : SteeringLaw<N>(o), settings_(SettingsFrom(o)) {
    preview_ = LawParameterValue(o, "preview") != 0;
    track_ = LawParameterValue(o, "track") != 0;
    nudge_ = LawParameterValue(o, "nudge");
    starts_ = static_cast<int>(LawParameterValue(o, "starts"));
    spread_ = LawParameterValue(o, "spread");
    if (starts_ != LawParameterValue(o, "starts"))
      throw std::invalid_argument("law 'mpc': parameter mpc.starts must be 1, 2 or 3");
    solver_options_.max_iterations = static_cast<int>(LawParameterValue(o, "max_iter"));
    solver_options_.objective_tolerance = solver_options_.tolerance;  // NLopt's ftol_rel
    const auto names = FormulationSolverNames();
    if (std::find(names.begin(), names.end(), o.backend) == names.end())
      throw std::invalid_argument("law 'mpc' needs a formulation solver back-end; '" + o.backend +
                                  "' is not one (available: " +
                                  (names.empty() ? std::string("none") : Join(names, ", ")) + ")");
    std::string why;  // e.g. Ceres, which solves bounded least squares only
    if (!MakeFormulationSolver(o.backend, solver_options_)
             ->Accepts(MpcFormulation(settings_, N == kDynamic ? 4 : N), &why))
      throw std::invalid_argument("law 'mpc': " + why);
  }

 protected:
  bool Rates(const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const override;

 private:
  struct State final : LawState {
    State(const MpcLaw* o, const MpcSettings& s, int n, const std::string& backend,
          const FormulationSolverOptions& so)
        : owner(o), formulation(s, n), solver(MakeFormulationSolver(backend, so)) {}
    const MpcLaw* owner;
    MpcFormulation formulation;
    std::unique_ptr<FormulationSolver> solver;
    Eigen::VectorXd plan;  // the last converged solution x
    bool have_plan = false;
    VecN<N> held;  // the rates held until next_solve
    double last_solve = 0, next_solve = 0;
    bool started = false;
    std::vector<Vec3> commands;
    Eigen::VectorXd start_rates;
  };
  State& StateOf(SteerWorkspace<N>* ws) const {
    auto* st = dynamic_cast<State*>(ws->law_state.get());
    if (st == nullptr || st->owner != this || st->formulation.n() != ws->index.kin.F.cols()) {
      ws->law_state.Reset(std::make_unique<State>(this, settings_,
                                                  static_cast<int>(ws->index.kin.F.cols()),
                                                  this->options_.backend, solver_options_));
      st = static_cast<State*>(ws->law_state.get());
    }
    return *st;
  }
  VecN<N> SafeRates(const Mat3N<N>& F, const Vec3& u) const {
    VecN<N> r = PseudoInverseRates<N>(F, u);
    ApplyRateLimit<N>(settings_.rate_max, &r);
    return r;
  }
  void Solve(State& st, const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const;
  void StartRates(State& st, const Mat3N<N>& F, const Vec3& u, double t) const;
  bool SolveOnce(State& st, const Kinematics<N>& kin, Eigen::VectorXd* x, double* objective,
                 SolverSummary* s) const;
  // The unit null direction of F (last right singular vector, its largest entry positive; zero
  // for n ≤ 3).
  static VecN<N> NullDirection(const Mat3N<N>& F) {
    const int n = static_cast<int>(F.cols());
    if (n <= 3) return VecN<N>::Zero(n);
    Eigen::JacobiSVD<Mat3N<N>> svd(F, Eigen::ComputeFullV);
    VecN<N> null = svd.matrixV().col(n - 1);
    Eigen::Index imax = 0;
    null.cwiseAbs().maxCoeff(&imax);
    return null[imax] < 0 ? VecN<N>(-null) : null;
  }

  MpcSettings settings_;
  bool preview_ = true, track_ = false;
  double nudge_ = 0, spread_ = 1;
  int starts_ = 1;
  FormulationSolverOptions solver_options_;
};

// The start of a solve: the last plan shifted by the intervals elapsed (its last interval
// repeated), or the clipped pseudo-inverse rates in every interval.
template <int N>
void MpcLaw<N>::StartRates(State& st, const Mat3N<N>& F, const Vec3& u, double t) const {
  const int K = settings_.horizon, n = static_cast<int>(F.cols());
  st.start_rates.resize(K * n);
  if (!st.have_plan) {
    VecN<N> r = SafeRates(F, u);
    if (nudge_ > 0) {
      // A symmetric start (γ = 0 and u along an axis) would keep every iterate symmetric.
      r += nudge_ * NullDirection(F);
      ApplyRateLimit<N>(settings_.rate_max, &r);
    }
    for (int j = 0; j < K; ++j) st.start_rates.segment(j * n, n) = r;
    return;
  }
  const int shift =
      std::max(0, static_cast<int>(std::lround((t - st.last_solve) / settings_.interval)));
  const MpcFormulation& f = st.formulation;
  for (int j = 0; j < K; ++j)
    st.start_rates.segment(j * n, n) = st.plan.segment(f.RateOffset(std::min(j + shift, K - 1)), n);
}

// One solve from st.start_rates: true (and x, *objective set) if it converged to a finite x with
// a finite cost. Adds its iterations and time to *s.
template <int N>
bool MpcLaw<N>::SolveOnce(State& st, const Kinematics<N>& kin, Eigen::VectorXd* x,
                          double* objective, SolverSummary* s) const {
  st.formulation.Set(kin.H, kin.F, st.commands, st.start_rates);
  SolverSummary r;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    r = st.solver->Solve(st.formulation, x);
  } catch (...) {
    r = SolverSummary{};
    r.termination = Termination::kException;
  }
  s->time_us +=
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  s->iterations += r.iterations;
  if (s->termination != Termination::kConverged) s->termination = r.termination;
  return r.termination == Termination::kConverged && x->size() == st.formulation.num_variables() &&
         x->allFinite() && st.formulation.Objective(*x, objective, nullptr);
}

template <int N>
void MpcLaw<N>::Solve(State& st, const Vec3& u, double t, SteerWorkspace<N>* ws,
                      SteerResult<N>* out) const {
  const Kinematics<N>& kin = ws->index.kin;
  const int K = settings_.horizon, n = static_cast<int>(kin.F.cols());
  st.commands.assign(K, u);
  if (preview_ && ws->command_preview) {
    for (int j = 1; j < K; ++j) {
      const Vec3 uj = ws->command_preview(t + j * settings_.interval);
      if (uj.allFinite()) st.commands[j] = uj;
    }
  }
  StartRates(st, kin.F, u, t);
  const Eigen::VectorXd warm = st.start_rates;
  SolverSummary& s = out->diagnostics.solver;
  s = SolverSummary{};
  s.termination = Termination::kFailed;
  out->diagnostics.solver_used = true;
  Eigen::VectorXd x, best;
  double objective = 0, best_objective = std::numeric_limits<double>::infinity();
  // Start 0: the warm start; starts 1, 2: it ± spread along the null direction of F in every
  // interval (another basin: the warm start alone may keep a symmetric, trapped path).
  for (int k = 0; k < starts_; ++k) {
    st.start_rates = warm;
    if (k > 0) {
      const VecN<N> dn = (k % 2 ? spread_ : -spread_) * NullDirection(kin.F);
      for (int j = 0; j < K; ++j) {
        VecN<N> r = warm.segment(j * n, n) + dn;
        ApplyRateLimit<N>(settings_.rate_max, &r);
        st.start_rates.segment(j * n, n) = r;
      }
    }
    if (SolveOnce(st, kin, &x, &objective, &s) && objective < best_objective) {
      best = x;
      best_objective = objective;
      s.termination = Termination::kConverged;
    }
  }
  st.last_solve = t;
  st.next_solve = t + settings_.interval;
  st.started = true;
  st.have_plan = std::isfinite(best_objective);
  if (st.have_plan) {
    st.plan = best;
    st.held = best.segment(st.formulation.RateOffset(0), n);
    ApplyRateLimit<N>(settings_.rate_max, &st.held);  // bounds met to the solver's tolerance
    s.objective = best_objective;
  } else {
    s.fallback = true;
    out->diagnostics.fallback = true;
  }
}

template <int N>
bool MpcLaw<N>::Rates(const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const {
  State& st = StateOf(ws);
  const double h = settings_.interval;
  const bool due = !st.started || t < st.last_solve - 1e-9 * h || t >= st.next_solve - 1e-9 * h;
  if (due) Solve(st, u, t, ws, out);
  const Mat3N<N>& F = ws->index.kin.F;
  if (!st.have_plan) {
    out->rates = SafeRates(F, u);  // the solve failed: the safe rates until the next solve
    out->diagnostics.fallback = true;
  } else {
    out->rates = st.held;
    if (track_) out->rates += PseudoInverseRates<N>(F, u - F * st.held);
    ApplyRateLimit<N>(settings_.rate_max, &out->rates);
  }
  if (!out->rates.allFinite()) out->rates = SafeRates(F, u);
  if (out->diagnostics.solver_used)
    out->diagnostics.solver.constraint_residual = (F * out->rates - u).norm();
  return false;
}

}  // namespace

template <int N>
std::unique_ptr<SteeringLaw<N>> MakeMpcLaw(const LawOptions& options) {
  return std::make_unique<MpcLaw<N>>(options);
}
CMGLAB_INSTANTIATE_LAW(MakeMpcLaw)

}  // namespace cmglab::internal
