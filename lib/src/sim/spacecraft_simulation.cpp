// Spacecraft rate control (§4.3): controller eq. (25), steering law per RK4 stage, eqs. (4)–(5).
#include "cmglab/sim/spacecraft_simulation.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cmglab/util.hpp"
#include "rate_loop_common.hpp"
#include "rate_loop_stats.hpp"

namespace cmglab {

namespace {

// The value of a two-valued option named by `names` (case-insensitive); std::invalid_argument
// naming the unknown string and the known ones otherwise.
template <class E>
E TwoWayFromString(std::string_view s, const char* what, const char* const (&names)[2], E first,
                   E second) {
  const std::string l = Lower(s);
  if (l == names[0]) return first;
  if (l == names[1]) return second;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(s) +
                              "' (known: " + names[0] + ", " + names[1] + ")");
}

constexpr const char* kGammaDdotNames[2] = {"neglect", "previous"};
constexpr const char* kTauINames[2] = {"previous", "fixed_point"};
constexpr const char* kSamplingNames[2] = {"continuous", "zero_order_hold"};

}  // namespace

std::string ToString(GammaDdotMode m) {
  return kGammaDdotNames[m == GammaDdotMode::kNeglect ? 0 : 1];
}
std::string ToString(TauIMode m) { return kTauINames[m == TauIMode::kPrevious ? 0 : 1]; }
std::string ToString(ControlSampling m) {
  return kSamplingNames[m == ControlSampling::kContinuous ? 0 : 1];
}

GammaDdotMode GammaDdotModeFromString(std::string_view s) {
  return TwoWayFromString(s, "gamma_ddot treatment", kGammaDdotNames, GammaDdotMode::kNeglect,
                          GammaDdotMode::kPrevious);
}
TauIMode TauIModeFromString(std::string_view s) {
  return TwoWayFromString(s, "tau_i treatment", kTauINames, TauIMode::kPrevious,
                          TauIMode::kFixedPoint);
}
ControlSampling ControlSamplingFromString(std::string_view s) {
  return TwoWayFromString(s, "control sampling", kSamplingNames, ControlSampling::kContinuous,
                          ControlSampling::kZeroOrderHold);
}

bool RateControlOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(K_P >= 0) || !std::isfinite(K_P)) return fail("K_P must be >= 0");
  if (reference.channels() != 3) return fail("the rate reference needs 3 channels");
  if (tau_i_iterations < 1 || tau_i_iterations > 100)
    return fail("tau_i_iterations must be in [1, 100]");
  return true;
}

template <int N>
Vec3 RequiredTorque(const SpacecraftModel<N>& m, const SpacecraftState<N>& s, double K_P,
                    const Vec3& omega, const Vec3& omega_e, const VecN<N>& rate_estimate,
                    const VecN<N>& gamma_ddot) {
  // u = [K_P J_T (ω − ω^e) − ω × J_T ω + τ_i] / (I_wh Ω)                               eq. (25)
  const Vec3 Jw = s.J * omega;
  const Vec3 tau_i = InternalTorque(m, s, omega, rate_estimate, gamma_ddot);
  return (K_P * (s.J * (omega - omega_e)) - omega.cross(Jw) + tau_i) / m.wheel_momentum();
}

template <int N>
void EvaluateClosedLoop(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                        const RateControlOptions& o, double t, const Vec3& omega,
                        const VecN<N>& gamma, const VecN<N>& rate_estimate,
                        const VecN<N>& gamma_ddot, ClosedLoopWorkspace<N>* ws,
                        ClosedLoopEvaluation<N>* out) {
  ComputeSpacecraftState(m, gamma, &ws->state);
  const SpacecraftState<N>& st = ws->state;
  if (!(t == ws->reference_time)) {
    ws->reference = o.reference(t);
    ws->reference_time = t;
  }
  out->omega_e = ws->reference;
  out->tau_e = m.external_torque(t);
  // Eq. (25) as u = (base + τ_i,rate(γ̇_est)) / (I_wh Ω), base = K_P J_T (ω − ω^e) − ω × J_T ω
  // + τ_i,fixed; the plant's eq. (4) reuses J_T ω and τ_i,fixed.
  const double hw = m.wheel_momentum();
  const Vec3 Jw = st.J * omega;
  const Vec3 tau_fixed = InternalTorqueFixed(m, st, omega, gamma_ddot);
  const Vec3 base = o.K_P * (st.J * (omega - out->omega_e)) - omega.cross(Jw) + tau_fixed;
  const int evaluations = o.tau_i == TauIMode::kFixedPoint ? o.tau_i_iterations : 1;
  ws->steer.index.kin = st.kin;  // the law works on the kinematics computed above
  const bool diagnostics = ws->steer.diagnostics;
  out->rates = rate_estimate;
  out->held = false;
  for (int it = 0; it < evaluations; ++it) {
    out->u = (base + InternalTorqueRate(m, st, omega, out->rates)) / hw;
    if (!out->u.allFinite()) {
      // The torque overflowed (kPrevious γ̈ estimate unstable at small Δt, docs/spacecraft.md#
      // gimbal-servo): the law is not called, the rate estimate is held (zero if not finite),
      // and the caller counts the stage.
      if (!out->rates.allFinite()) out->rates.setZero(m.size());
      out->held = true;
      break;
    }
    // Only the last iteration's diagnostics are reported.
    ws->steer.diagnostics = diagnostics && it + 1 == evaluations;
    law.ComputeOnKinematics(out->u, t, &ws->steer, &ws->steer_result);
    out->rates = ws->steer_result.rates;
  }
  ws->steer.diagnostics = diagnostics;
  out->law_evaluations = evaluations;
  // J_T ω̇ = −ω × J_T ω − I_wh Ω F γ̇ + τ_i(γ̇, γ̈) + τ_e                                eq. (4)
  const Vec3 rhs = -omega.cross(Jw) - hw * (st.kin.F * out->rates) + tau_fixed +
                   InternalTorqueRate(m, st, omega, out->rates) + out->tau_e;
  out->omega_dot = st.J_llt.Solve(rhs);
}

namespace {

// The ideal loop evaluates the law at every stage: it has no held command.
void RequireContinuousSampling(const SpacecraftRunOptions& o) {
  if (o.control_sampling != ControlSampling::kContinuous)
    throw std::invalid_argument("spacecraft run: control sampling '" +
                                ToString(o.control_sampling) +
                                "' needs a gimbal servo mode (the ideal loop has no held command)");
}

// Stages 2–4 of classical RK4 over [t, t + dt] from stage 1 (e1), each stage's τ_i estimate the
// previous stage's rates; *previous ends at stage 4's. w_stage, g_stage: scratch (sized once).
template <int N>
void LaterStages(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                 const RateControlOptions& c, double t, double dt, const Vec3& omega,
                 const VecN<N>& gamma, const VecN<N>& alpha, const ClosedLoopEvaluation<N>& e1,
                 ClosedLoopWorkspace<N>* ws, ClosedLoopEvaluation<N>* e2,
                 ClosedLoopEvaluation<N>* e3, ClosedLoopEvaluation<N>* e4, VecN<N>* previous,
                 Vec3* w_stage, VecN<N>* g_stage) {
  *previous = e1.rates;
  *w_stage = omega + 0.5 * dt * e1.omega_dot;
  *g_stage = gamma + 0.5 * dt * e1.rates;
  EvaluateClosedLoop(law, m, c, t + 0.5 * dt, *w_stage, *g_stage, *previous, alpha, ws, e2);
  *previous = e2->rates;
  *w_stage = omega + 0.5 * dt * e2->omega_dot;
  *g_stage = gamma + 0.5 * dt * e2->rates;
  EvaluateClosedLoop(law, m, c, t + 0.5 * dt, *w_stage, *g_stage, *previous, alpha, ws, e3);
  *previous = e3->rates;
  *w_stage = omega + dt * e3->omega_dot;
  *g_stage = gamma + dt * e3->rates;
  EvaluateClosedLoop(law, m, c, t + dt, *w_stage, *g_stage, *previous, alpha, ws, e4);
  *previous = e4->rates;
}

}  // namespace

template <int N>
SpacecraftRunResult RunRateControl(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                                   const VecN<N>& gamma0, const Vec3& omega0,
                                   const SpacecraftRunOptions& o) {
  if (o.servo.mode != GimbalServoMode::kIdeal)
    return RunServoRateControl(law, m, gamma0, omega0, o);
  RequireContinuousSampling(o);
  internal::CheckRateRunInputs(m, gamma0, omega0, o);
  const int n = m.size();

  SpacecraftRunResult res;
  SpacecraftRunStats& s = res.stats;
  SpacecraftSeries& ser = res.series;
  const long steps = std::lround(o.duration / o.dt);
  const double dt = o.dt;
  if (o.record) internal::ReserveSeries(n, steps + 1, &ser);

  ClosedLoopWorkspace<N> ws;
  ClosedLoopEvaluation<N> e1, e2, e3, e4;
  VecN<N> gamma = gamma0, g_stage, previous, alpha, zero;
  zero.setZero(n);
  alpha.setZero(n);
  Vec3 omega = omega0, w_stage;
  const bool use_alpha = o.control.gamma_ddot == GammaDdotMode::kPrevious;
  const double hw = m.wheel_momentum();

  // The first estimate of γ̇ for τ_i: the law's rates with γ̇ = 0 in τ_i (one evaluation).
  ws.steer.diagnostics = false;
  EvaluateClosedLoop(law, m, o.control, 0.0, omega, gamma, zero, zero, &ws, &e1);
  previous = e1.rates;
  s.law_evaluations += e1.law_evaluations;

  internal::RateLoopStats stats;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0;; ++k) {
    const double t = k * dt;
    // Stage 1 at (t_k, ω_k, γ_k): also the recorded row k.
    ws.steer.diagnostics = true;
    EvaluateClosedLoop(law, m, o.control, t, omega, gamma, previous, alpha, &ws, &e1);
    s.law_evaluations += e1.law_evaluations;
    const SteerResult<N>& r = ws.steer_result;
    const double cond = r.condition_number;
    const double rate_norm = e1.rates.norm();
    const double err = (omega - e1.omega_e).norm();
    const double torque_err = hw * (r.torque - e1.u).norm();
    const double L = AngularMomentum(m, ws.state, omega, e1.rates).norm();
    stats.Add(k, t, dt, o.start_window, cond, rate_norm, err, torque_err, hw, L, &s);
    s.fallback_steps += r.diagnostics.fallback;
    s.solves.Add(r.diagnostics.solver_used, r.diagnostics.solver);
    s.b_indefinite_steps += r.diagnostics.b_indefinite;
    s.rate_limited_steps += r.diagnostics.rate_limited;
    if (o.record)
      internal::AppendSeriesRow<N>({t, cond, rate_norm, err, torque_err, L}, omega, e1.omega_e,
                                   gamma, e1.rates, &ser);
    if (k == steps) break;

    // Stages 2–4 (classical RK4); the law is evaluated at each, diagnostics off.
    ws.steer.diagnostics = false;
    LaterStages(law, m, o.control, t, dt, omega, gamma, alpha, e1, &ws, &e2, &e3, &e4, &previous,
                &w_stage, &g_stage);
    s.law_evaluations += e2.law_evaluations + e3.law_evaluations + e4.law_evaluations;
    s.saturated_steps += e1.held || e2.held || e3.held || e4.held;

    omega += (dt / 6) * (e1.omega_dot + 2 * e2.omega_dot + 2 * e3.omega_dot + e4.omega_dot);
    gamma += (dt / 6) * (e1.rates + 2 * e2.rates + 2 * e3.rates + e4.rates);
    // γ̈ held over the next step: finite difference of this step's rates (t_{k+1} minus t_k).
    if (use_alpha) alpha = (e4.rates - e1.rates) / dt;
    if (!omega.allFinite() || !gamma.allFinite())
      throw std::runtime_error(
          "spacecraft run: state became non-finite at t = " + std::to_string(t + dt) + " s");
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.steps = steps;
  const long rows = steps + 1;
  stats.Finish(rows, &s);
  s.final_gamma = gamma;
  s.final_omega = omega;
  return res;
}

template <int N>
PrescribedRunResult RunPrescribedGimbals(
    const SpacecraftModel<N>& m, const Vec3& omega0,
    const std::function<void(double, VecN<N>*, VecN<N>*, VecN<N>*)>& motion,
    const PrescribedRunOptions& o) {
  if (!(o.dt > 0) || !(o.duration >= 0))
    throw std::invalid_argument("prescribed run: dt must be > 0 and duration >= 0");
  PrescribedRunResult res;
  const long steps = std::lround(o.duration / o.dt);
  const double dt = o.dt;
  SpacecraftState<N> st;
  VecN<N> g, r, a;
  Vec3 omega = omega0;
  auto wdot = [&](double t, const Vec3& w) {
    motion(t, &g, &r, &a);
    ComputeSpacecraftState(m, g, &st);
    return AngularAcceleration(m, st, w, r, a, m.external_torque(t));
  };
  auto momentum = [&](double t, const Vec3& w) {
    motion(t, &g, &r, &a);
    ComputeSpacecraftState(m, g, &st);
    return AngularMomentum(m, st, w, r).norm();
  };
  const double L0 = momentum(0.0, omega);
  res.initial_momentum_norm = L0;
  double L = L0;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    if (k > 0) L = momentum(t, omega);
    const double drift = (L - L0) / L0;
    res.max_relative_drift = std::max(res.max_relative_drift, std::abs(drift));
    res.final_relative_drift = drift;
    if (o.record_stride > 0 && k % o.record_stride == 0) {
      res.t.push_back(t);
      res.momentum_norm.push_back(L);
    }
    if (k == steps) break;
    const Vec3 k1 = wdot(t, omega);
    const Vec3 k2 = wdot(t + 0.5 * dt, omega + 0.5 * dt * k1);
    const Vec3 k3 = wdot(t + 0.5 * dt, omega + 0.5 * dt * k2);
    const Vec3 k4 = wdot(t + dt, omega + dt * k3);
    omega += (dt / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  res.steps = steps;
  res.final_omega = omega;
  return res;
}

#define CMGLAB_INSTANTIATE_SPACECRAFT_SIM(N)                                                       \
  template Vec3 RequiredTorque<N>(const SpacecraftModel<N>&, const SpacecraftState<N>&, double,    \
                                  const Vec3&, const Vec3&, const VecN<N>&, const VecN<N>&);       \
  template void EvaluateClosedLoop<N>(const SteeringLaw<N>&, const SpacecraftModel<N>&,            \
                                      const RateControlOptions&, double, const Vec3&,              \
                                      const VecN<N>&, const VecN<N>&, const VecN<N>&,              \
                                      ClosedLoopWorkspace<N>*, ClosedLoopEvaluation<N>*);          \
  template SpacecraftRunResult RunRateControl<N>(const SteeringLaw<N>&, const SpacecraftModel<N>&, \
                                                 const VecN<N>&, const Vec3&,                      \
                                                 const SpacecraftRunOptions&);                     \
  template PrescribedRunResult RunPrescribedGimbals<N>(                                            \
      const SpacecraftModel<N>&, const Vec3&,                                                      \
      const std::function<void(double, VecN<N>*, VecN<N>*, VecN<N>*)>&,                            \
      const PrescribedRunOptions&);

CMGLAB_INSTANTIATE_SPACECRAFT_SIM(4)
CMGLAB_INSTANTIATE_SPACECRAFT_SIM(kDynamic)

}  // namespace cmglab
