// Spacecraft rate control (§4.3) with the gimbal rates as plant states driven by a gimbal-rate
// servo (cmglab/dynamics/gimbal_servo.hpp): RK4 on x = (ω, γ, γ̇[, ξ]), controller eq. (25) and
// the steering law evaluated at every stage of every substep (ControlSampling::kContinuous) or
// once per step with the command held over it (kZeroOrderHold).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cmglab/dynamics/rk4_substeps.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"
#include "rate_loop_common.hpp"
#include "rate_loop_stats.hpp"

namespace cmglab {

namespace {

// One stage: controller (eq. 25) → law → command → plant derivative; with `hold` set, the plant
// derivative for the held command *hold (zero-order hold: no controller, no law).
template <int N>
struct ServoStage {
  const SteeringLaw<N>& law;
  const SpacecraftModel<N>& m;
  const SpacecraftRunOptions& o;
  ClosedLoopWorkspace<N> ws;
  VecN<N> command;
  Vec3 u = Vec3::Zero(), omega_e = Vec3::Zero();
  bool law_ran = false;
  const VecN<N>* hold = nullptr;
  long evaluations = 0;  // controller + law evaluations

  void operator()(double t, const GimbalPlantState<N>& x, GimbalPlantRate<N>* dx) {
    ComputeSpacecraftState(m, x.gamma, &ws.state);
    const SpacecraftState<N>& st = ws.state;
    if (hold) {
      GimbalPlantDerivative(m, st, o.servo, x, *hold, m.external_torque(t), dx);
      return;
    }
    ++evaluations;
    if (!(t == ws.reference_time)) {
      ws.reference = o.control.reference(t);
      ws.reference_time = t;
    }
    omega_e = ws.reference;
    // u = [K_P J_T (ω − ω^e) − ω × J_T ω + τ_i(γ̇, 0)] / (I_wh Ω), γ̇ the rate state  eq. (25)
    const VecN<N> no_accel = VecN<N>::Zero(m.size());
    u = RequiredTorque(m, st, o.control.K_P, x.omega, omega_e, x.rates, no_accel);
    law_ran = u.allFinite();
    if (law_ran) {
      ws.steer.index.kin = st.kin;
      law.ComputeOnKinematics(u, t, &ws.steer, &ws.steer_result);
      command = ws.steer_result.rates;
    } else {
      // Never reached with a finite state; the servo holds γ̇ on a non-finite command.
      command.setConstant(m.size(), std::numeric_limits<double>::quiet_NaN());
    }
    GimbalPlantDerivative(m, st, o.servo, x, command, m.external_torque(t), dx);
  }
};

template <int N>
void CheckServoRun(const SpacecraftModel<N>& m, const VecN<N>& gamma0, const Vec3& omega0,
                   const SpacecraftRunOptions& o) {
  internal::CheckRateRunInputs(m, gamma0, omega0, o);
  std::string error;
  if (!o.servo.IsValid(&error)) throw std::invalid_argument("spacecraft run: " + error);
  if (o.servo.mode == GimbalServoMode::kIdeal)
    throw std::invalid_argument("spacecraft run: the servo loop needs a servo mode, not 'ideal'");
  if (m.params.inertia != InertiaModel::kConsistent)
    throw std::invalid_argument("spacecraft run: gimbal servo '" + ToString(o.servo.mode) +
                                "' needs the consistent inertia model (with the paper's constant "
                                "J_T angular momentum is not conserved)");
  if (o.servo.mode == GimbalServoMode::kPi && !(m.params.I_cg > 0))
    throw std::invalid_argument("spacecraft run: the PI gimbal servo needs I_cg > 0");
}

// The stage state and derivatives of one RK4 step (sized once, reused).
template <int N>
struct Rk4Scratch {
  GimbalPlantState<N> xs;
  GimbalPlantRate<N> k2, k3, k4;
};

// One classical RK4 step from (t, y) with its first stage d1: *out = y + h/6 (k1 + 2 k2 + 2 k3 +
// k4). Returns the number of saturated stages.
template <int N>
int Rk4Step(ServoStage<N>& stage, double t, double h, const GimbalPlantState<N>& y,
            const GimbalPlantRate<N>& d1, Rk4Scratch<N>* w, GimbalPlantState<N>* out) {
  GimbalPlantRate<N>&k2 = w->k2, &k3 = w->k3, &k4 = w->k4;
  AdvanceGimbalPlant(y, 0.5 * h, d1, &w->xs);
  stage(t + 0.5 * h, w->xs, &k2);
  AdvanceGimbalPlant(y, 0.5 * h, k2, &w->xs);
  stage(t + 0.5 * h, w->xs, &k3);
  AdvanceGimbalPlant(y, h, k3, &w->xs);
  stage(t + h, w->xs, &k4);
  out->omega =
      y.omega + (h / 6) * (d1.omega_dot + 2 * k2.omega_dot + 2 * k3.omega_dot + k4.omega_dot);
  out->gamma =
      y.gamma + (h / 6) * (d1.gamma_dot + 2 * k2.gamma_dot + 2 * k3.gamma_dot + k4.gamma_dot);
  out->rates =
      y.rates + (h / 6) * (d1.rates_dot + 2 * k2.rates_dot + 2 * k3.rates_dot + k4.rates_dot);
  out->servo_integral = y.servo_integral + (h / 6) * (d1.integral_dot + 2 * k2.integral_dot +
                                                      2 * k3.integral_dot + k4.integral_dot);
  return d1.saturated + k2.saturated + k3.saturated + k4.saturated;
}

// γ̇(0) = the law's command at t = 0: three evaluations γ̇ ← law(u(γ̇)) from γ̇ = 0, diagnostics
// off (the servo starts in step with the law).
template <int N>
void StartInStep(ServoStage<N>* stage, GimbalPlantState<N>* x, GimbalPlantRate<N>* k1) {
  stage->ws.steer.diagnostics = false;
  for (int it = 0; it < 3; ++it) {
    (*stage)(0.0, *x, k1);
    if (stage->law_ran) x->rates = k1->command;
  }
}

// Substeps: fixed, or by error control relative to the momentum scale max(|L(x)|, N I_wh Ω)
// (rk4_substeps.hpp). *st: scratch.
template <int N>
Rk4SubstepOptions SubstepOptions(const SpacecraftModel<N>& m, const GimbalServoOptions& servo,
                                 const GimbalPlantState<N>& x, SpacecraftState<N>* st) {
  ComputeSpacecraftState(m, x.gamma, st);
  const double L_scale =
      std::max(TotalAngularMomentum(m, *st, x).norm(), m.size() * m.wheel_momentum());
  return {servo.max_step_ratio * servo.time_constant, servo.step_tolerance * L_scale};
}

void CopySubstepStats(const Rk4SubstepStats& sub, SpacecraftRunStats* s) {
  s->substeps = std::max(1, sub.max_per_interval);
  s->saturated_steps = sub.flagged;
  s->rk4_substeps = sub.substeps;
  s->rejected_substeps = sub.rejected;
  s->unresolved_substeps = sub.unresolved;
  s->min_substep = sub.substeps ? sub.min_step : 0.0;
}

}  // namespace

template <int N>
SpacecraftRunResult RunServoRateControl(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                                        const VecN<N>& gamma0, const Vec3& omega0,
                                        const SpacecraftRunOptions& o) {
  CheckServoRun(m, gamma0, omega0, o);
  const int n = m.size();

  SpacecraftRunResult res;
  SpacecraftRunStats& s = res.stats;
  SpacecraftSeries& ser = res.series;
  const long steps = std::lround(o.duration / o.dt);
  const double dt = o.dt, hw = m.wheel_momentum();
  if (o.record) internal::ReserveSeries(n, steps + 1, &ser);

  ServoStage<N> stage{law, m, o, {}, VecN<N>::Zero(n)};
  GimbalPlantRate<N> k1;
  Rk4Scratch<N> scratch;
  GimbalPlantState<N> x = MakeGimbalPlantState<N>(omega0, gamma0);
  StartInStep(&stage, &x, &k1);
  const Rk4SubstepOptions so = SubstepOptions(m, o.servo, x, &stage.ws.state);
  double h_next = so.h_max;
  Rk4SubstepStats sub;
  auto deriv = [&](double t, const GimbalPlantState<N>& y, GimbalPlantRate<N>* k) {
    stage(t, y, k);
  };
  // One RK4 step from (t, y) with its first stage k1; returns the saturated stages.
  auto step = [&](double t, double h, const GimbalPlantState<N>& y, const GimbalPlantRate<N>& d1,
                  GimbalPlantState<N>* out) { return Rk4Step(stage, t, h, y, d1, &scratch, out); };
  auto difference = [&](const GimbalPlantState<N>& a, const GimbalPlantState<N>& b) {
    return MomentumWeightedDifference(m, o.servo, a, b);
  };

  const bool hold = o.control_sampling == ControlSampling::kZeroOrderHold;
  VecN<N> held = VecN<N>::Zero(n);
  internal::RateLoopStats stats;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0;; ++k) {
    const double t = k * dt;
    stage.ws.steer.diagnostics = true;
    stage(t, x, &k1);  // stage 1 of the first substep: the recorded row k (the sample)
    const SteerResult<N>& r = stage.ws.steer_result;
    const double cond = stage.law_ran ? r.condition_number : 0.0;
    const double rate_norm = x.rates.norm();
    const double err = (x.omega - stage.omega_e).norm();
    const double torque_err = stage.law_ran ? hw * (r.torque - stage.u).norm() : 0.0;
    const double L = TotalAngularMomentum(m, stage.ws.state, x).norm();
    stats.Add(k, t, dt, o.start_window, cond, rate_norm, err, torque_err, hw, L, &s);
    if (stage.law_ran) {
      s.fallback_steps += r.diagnostics.fallback;
      s.solves.Add(r.diagnostics.solver_used, r.diagnostics.solver);
      s.b_indefinite_steps += r.diagnostics.b_indefinite;
      s.rate_limited_steps += r.diagnostics.rate_limited;
    }
    if (o.record)
      internal::AppendSeriesRow<N>({t, cond, rate_norm, err, torque_err, L}, x.omega, stage.omega_e,
                                   x.gamma, x.rates, &ser);
    if (k == steps) break;

    stage.ws.steer.diagnostics = false;
    // Zero-order hold: k1 already is the plant derivative for the sampled command.
    held = stage.command;
    stage.hold = hold ? &held : nullptr;
    Rk4Interval<GimbalPlantState<N>, GimbalPlantRate<N>>(so, t, dt, k1, &x, &h_next, &sub, deriv,
                                                         step, difference);
    stage.hold = nullptr;
    if (!x.omega.allFinite() || !x.gamma.allFinite() || !x.rates.allFinite())
      throw std::runtime_error(
          "spacecraft run: state became non-finite at t = " + std::to_string(t + dt) + " s");
  }
  s.law_evaluations = stage.evaluations;
  CopySubstepStats(sub, &s);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.steps = steps;
  const long rows = steps + 1;
  stats.Finish(rows, &s);
  s.final_gamma = x.gamma;
  s.final_omega = x.omega;
  return res;
}

template SpacecraftRunResult RunServoRateControl<4>(const SteeringLaw<4>&,
                                                    const SpacecraftModel<4>&, const VecN<4>&,
                                                    const Vec3&, const SpacecraftRunOptions&);
template SpacecraftRunResult RunServoRateControl<kDynamic>(const SteeringLaw<kDynamic>&,
                                                           const SpacecraftModel<kDynamic>&,
                                                           const VecN<kDynamic>&, const Vec3&,
                                                           const SpacecraftRunOptions&);

}  // namespace cmglab
