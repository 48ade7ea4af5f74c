#include "cmglab/sim/attitude_simulation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cmglab/dynamics/rk4_substeps.hpp"

namespace cmglab {

bool AttitudePlant::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!J.allFinite() || (J - J.transpose()).norm() > 1e-12 * J.norm() ||
      J.llt().info() != Eigen::Success)
    return fail("J must be symmetric positive definite");
  if (!(std::isfinite(h0) && h0 > 0)) return fail("h0 must be > 0");
  for (double v : {I_cg, I_ch, I_cf})
    if (!(std::isfinite(v) && v >= 0)) return fail("CMG inertias must be >= 0");
  if (servo.mode == GimbalServoMode::kPi && !(I_cg > 0))
    return fail("the pi servo needs I_cg > 0 (its output is the motor torque)");
  return servo.IsValid(error);
}

SpacecraftParameters AttitudePlant::Parameters() const {
  SpacecraftParameters p;
  p.J_T = J;
  p.I_cg = I_cg;
  p.I_ch = I_ch;
  p.I_cf = I_cf;
  // Only the product I_wh Ω enters the equations of motion.
  p.Omega = 1000;
  p.I_wh = h0 / p.Omega;
  p.inertia = InertiaModel::kConsistent;
  return p;
}

template <int N>
SpacecraftModel<N> MakeAttitudeModel(const Array& array, const AttitudePlant& plant) {
  std::string error;
  if (!plant.IsValid(&error)) throw std::invalid_argument("attitude plant: " + error);
  return SpacecraftModel<N>(array, plant.Parameters());
}

std::string ToString(RateLimitMode m) { return m == RateLimitMode::kScale ? "scale" : "clip"; }

RateLimitMode RateLimitModeFromString(std::string_view s) {
  if (s == "scale") return RateLimitMode::kScale;
  if (s == "clip") return RateLimitMode::kClip;
  throw std::invalid_argument("unknown rate-limit mode '" + std::string(s) +
                              "' (known: scale, clip)");
}

bool AttitudeRunOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(dt) && dt > 0)) return fail("dt must be > 0");
  if (!(std::isfinite(duration) && duration > 0)) return fail("duration must be > 0");
  if (duration / dt > 1e8) return fail("duration / dt gives more than 1e8 steps");
  for (const auto* q : {&q0, &q_target})
    if (!q->coeffs().allFinite() || std::abs(q->norm() - 1) > 1e-9)
      return fail("quaternions must be unit (|q| = 1 within 1e-9)");
  if (!omega0.allFinite()) return fail("omega0 must be finite");
  if (!(std::isfinite(rate_limit) && rate_limit >= 0)) return fail("rate_limit must be >= 0");
  if (!(std::isfinite(accel_limit) && accel_limit >= 0)) return fail("accel_limit must be >= 0");
  if (!(std::isfinite(settle_deg) && settle_deg > 0)) return fail("settle_deg must be > 0");
  return control.IsValid(error);
}

namespace {

// d/dt of (x, q): the servo plant's derivative with the command held and q̇ = ½ q ⊗ (0, ω).
template <int N>
struct AttitudeRate {
  GimbalPlantRate<N> dx;
  Eigen::Vector4d dq;
};

template <int N>
struct AttitudeStepper {
  const SpacecraftModel<N>& m;
  const GimbalServoOptions& servo;
  const VecN<N>& command;
  SpacecraftState<N> ss;
  AttitudeState<N> y;

  void Derivative(const AttitudeState<N>& s, AttitudeRate<N>* k) {
    ComputeSpacecraftState(m, s.x.gamma, &ss);
    GimbalPlantDerivative(m, ss, servo, s.x, command, Vec3::Zero(), &k->dx);
    const Eigen::Quaterniond w(0, s.x.omega[0], s.x.omega[1], s.x.omega[2]);
    k->dq = 0.5 * (s.q * w).coeffs();
  }
  // One classical RK4 step of length h from s (stage 1 given); q normalised after it.
  int Step(double h, const AttitudeState<N>& s, const AttitudeRate<N>& k1, AttitudeState<N>* out) {
    AttitudeRate<N> k[4];
    k[0] = k1;
    const double c[4] = {0, 0.5 * h, 0.5 * h, h};
    for (int i = 1; i < 4; ++i) {
      AdvanceGimbalPlant(s.x, c[i], k[i - 1].dx, &y.x);
      y.q.coeffs() = s.q.coeffs() + c[i] * k[i - 1].dq;
      Derivative(y, &k[i]);
    }
    const Eigen::Vector4d q =
        s.q.coeffs() + h / 6 * (k[0].dq + 2 * k[1].dq + 2 * k[2].dq + k[3].dq);
    if (out != &s) out->x = s.x;
    AdvanceGimbalPlant(out->x, h / 6, k[0].dx, &out->x);
    AdvanceGimbalPlant(out->x, h / 3, k[1].dx, &out->x);
    AdvanceGimbalPlant(out->x, h / 3, k[2].dx, &out->x);
    AdvanceGimbalPlant(out->x, h / 6, k[3].dx, &out->x);
    out->q.coeffs() = q;
    out->q.normalize();
    return k[0].dx.saturated + k[1].dx.saturated + k[2].dx.saturated + k[3].dx.saturated;
  }
};

}  // namespace

template <int N>
int StepAttitude(const SpacecraftModel<N>& m, const GimbalServoOptions& servo,
                 const VecN<N>& command, double dt, AttitudeState<N>* s, Rk4SubstepStats* stats) {
  AttitudeStepper<N> st{m, servo, command, {}, *s};
  AttitudeRate<N> k1;
  st.Derivative(*s, &k1);
  const int saturated = k1.dx.saturated;
  // Ideal servo: one RK4 step (no stiffness). Servo modes: substeps fixed or by error control
  // relative to the momentum scale max(|L|, N h0) (dynamics/rk4_substeps.hpp).
  Rk4SubstepOptions o{dt, 0.0};
  double L_scale = 0;
  if (servo.mode != GimbalServoMode::kIdeal) {
    L_scale = std::max(TotalAngularMomentum(m, st.ss, s->x).norm(), m.size() * m.wheel_momentum());
    o = {servo.max_step_ratio * servo.time_constant, servo.step_tolerance * L_scale};
  }
  if (!(s->next_substep > 0)) s->next_substep = o.h_max;
  Rk4SubstepStats local;
  Rk4Interval<AttitudeState<N>, AttitudeRate<N>>(
      o, 0.0, dt, k1, s, &s->next_substep, stats ? stats : &local,
      [&](double, const AttitudeState<N>& y, AttitudeRate<N>* k) { st.Derivative(y, k); },
      [&](double, double h, const AttitudeState<N>& y, const AttitudeRate<N>& d1,
          AttitudeState<N>* out) { return st.Step(h, y, d1, out); },
      [&](const AttitudeState<N>& a, const AttitudeState<N>& b) {
        return std::max(MomentumWeightedDifference(m, servo, a.x, b.x),
                        L_scale * (a.q.coeffs() - b.q.coeffs()).norm());
      });
  return saturated;
}

template <int N>
Vec3 InertialMomentum(const SpacecraftModel<N>& m, const AttitudeState<N>& s) {
  SpacecraftState<N> ss;
  ComputeSpacecraftState(m, s.x.gamma, &ss);
  return s.q * TotalAngularMomentum(m, ss, s.x);
}

namespace {

void CheckAttitudeRun(const AttitudePlant& plant, const AttitudeRunOptions& o, int n, long angles) {
  std::string error;
  if (!plant.IsValid(&error)) throw std::invalid_argument("attitude plant: " + error);
  if (!o.IsValid(&error)) throw std::invalid_argument("attitude run: " + error);
  if (o.accel_limit > 0 && plant.servo.mode == GimbalServoMode::kIdeal)
    throw std::invalid_argument("attitude run: accel_limit needs a first_order or pi servo");
  if (angles != n)
    throw std::invalid_argument("expected " + std::to_string(n) + " gimbal angles, got " +
                                std::to_string(angles));
}

// Step 3's rate limit: `scale` the whole vector here; `clip` each rate (what the servo does, so
// that the torque error is computed with the rates applied). Returns whether it acted.
template <int N>
bool LimitRates(const AttitudeRunOptions& o, VecN<N>* rates) {
  if (!(o.rate_limit > 0)) return false;
  if (o.rate_limit_mode == RateLimitMode::kScale) return ApplyRateLimit<N>(o.rate_limit, rates);
  bool limited = false;
  for (Eigen::Index i = 0; i < rates->size(); ++i) {
    const double c = std::clamp((*rates)[i], -o.rate_limit, o.rate_limit);
    limited |= c != (*rates)[i];
    (*rates)[i] = c;
  }
  return limited;
}

// The controller's integral of e (forward Euler, the flight computer's integrator), reset once
// when the error first falls below integral_reset_error (FeedbackForm::kWie2002).
void AdvanceIntegral(const AttitudeRunOptions& o, const Vec3& e, Vec3* integral, bool* reset) {
  if (!(o.control.integral_time > 0)) return;
  if (!*reset && o.control.integral_reset_error > 0 &&
      e.cwiseAbs().maxCoeff() < o.control.integral_reset_error) {
    integral->setZero();
    *reset = true;
  }
  *integral += o.dt * e;
}

// The row of step k (the values at t_k and the rates applied over the step), but its torque error
// and limit flag (known after the step).
template <int N>
void RecordRow(double t, const Vec3& u, double att_deg, double drift, const AttitudeState<N>& s,
               const VecN<N>& rates, AttitudeSeries* ser) {
  const int n = static_cast<int>(rates.size());
  ser->t.push_back(t);
  ser->u_norm.push_back(u.norm());
  ser->attitude_error_deg.push_back(att_deg);
  ser->momentum_drift.push_back(drift);
  for (int i = 0; i < 4; ++i) ser->q.push_back(s.q.coeffs()[i]);
  for (int i = 0; i < 3; ++i) ser->omega.push_back(s.x.omega[i]);
  for (int i = 0; i < 3; ++i) ser->u.push_back(u[i]);
  for (int i = 0; i < n; ++i) ser->gamma.push_back(s.x.gamma[i]);
  for (int i = 0; i < n; ++i) ser->rates.push_back(rates[i]);
}

}  // namespace

template <int N>
AttitudeRunResult RunAttitudeManeuver(const SteeringLaw<N>& law, const SpacecraftModel<N>& model,
                                      const AttitudePlant& plant, const VecN<N>& gamma0,
                                      const AttitudeRunOptions& o) {
  CheckAttitudeRun(plant, o, model.size(), gamma0.size());
  const int n = model.size();
  GimbalServoOptions servo = plant.servo;
  servo.rate_limit = o.rate_limit;  // after `scale` a no-op; for `clip` the saturation
  servo.accel_limit = o.accel_limit;
  const QuaternionFeedback controller(plant.J, o.control);
  const double h0 = model.wheel_momentum();
  AttitudeRunResult res;
  AttitudeRunStats& st = res.stats;
  AttitudeSeries& ser = res.series;
  ser.n = n;
  const long steps = std::lround(o.duration / o.dt);
  AttitudeState<N> s;
  s.q = o.q0;
  s.x = MakeGimbalPlantState<N>(o.omega0, gamma0);
  VecN<N> rates;
  Vec3 integral = Vec3::Zero();
  bool integral_reset = false;
  SteerWorkspace<N> ws;
  ws.diagnostics = false;
  SteerResult<N> r;
  Kinematics<N> next;
  const Vec3 L0 = InertialMomentum(model, s);
  const double L_scale = std::max(L0.norm(), n * h0);
  double sum_sq = 0, last_outside = 0;
  bool settled = false;
  Rk4SubstepStats sub;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0;; ++k) {
    const double t = k * o.dt;
    const double att_deg = AttitudeErrorAngle(s.q, o.q_target) * 180 / std::numbers::pi;
    const double drift = (InertialMomentum(model, s) - L0).norm() / L_scale;
    st.momentum_drift = std::max(st.momentum_drift, drift);
    st.peak_attitude_error_deg = std::max(st.peak_attitude_error_deg, att_deg);
    st.final_attitude_error_deg = att_deg;
    if (att_deg >= o.settle_deg) last_outside = t;
    settled = att_deg < o.settle_deg;
    if (k == steps) break;
    // 1–2: control torque and the CMG momentum-rate command ḣ_c = −τ − ω × h (WBH 2001).
    ComputeKinematics(model.array, s.x.gamma, &ws.index.kin);
    const Vec3 h = h0 * TotalMomentum(ws.index.kin);
    const Vec3 tau = controller.Torque(s.q, s.x.omega, o.q_target, integral);
    const Vec3 u = (-tau - s.x.omega.cross(h)) / h0;
    // 3: the law, then the rate limit (scale here; clip by the servo).
    law.ComputeOnKinematics(u, t, &ws, &r);
    rates = r.rates;
    const bool limited = LimitRates<N>(o, &rates);
    st.fallback_steps += r.diagnostics.fallback || r.diagnostics.solver.fallback;
    st.solves.Add(r.diagnostics.solver_used, r.diagnostics.solver);
    AdvanceIntegral(o, AttitudeErrorVector(s.q, o.q_target), &integral, &integral_reset);
    if (o.record) RecordRow<N>(t, u, att_deg, drift, s, rates, &ser);
    // 4: RK4 over the step with the command held.
    const int saturated = StepAttitude(model, servo, rates, o.dt, &s, &sub);
    st.rate_limited_steps += limited;
    st.servo_saturated_steps += saturated > 0;
    ComputeKinematics(model.array, s.x.gamma, &next);
    const double err = (next.F * rates - u).norm();
    sum_sq += err * err;
    st.max_torque_error = std::max(st.max_torque_error, err);
    st.max_rate = std::max(st.max_rate, rates.cwiseAbs().maxCoeff());
    if (o.record) {
      ser.torque_error.push_back(err);
      ser.rate_limited.push_back(limited || saturated > 0);
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  st.steps = steps;
  st.rk4_substeps = sub.substeps;
  st.rejected_substeps = sub.rejected;
  st.unresolved_substeps = sub.unresolved;
  st.rms_torque_error = steps ? std::sqrt(sum_sq / steps) : 0;
  st.settling_time = settled ? last_outside : -1;
  st.final_gamma = s.x.gamma;
  return res;
}

#define CMGLAB_INSTANTIATE_ATTITUDE(N)                                                        \
  template SpacecraftModel<N> MakeAttitudeModel<N>(const Array&, const AttitudePlant&);       \
  template int StepAttitude<N>(const SpacecraftModel<N>&, const GimbalServoOptions&,          \
                               const VecN<N>&, double, AttitudeState<N>*, Rk4SubstepStats*);  \
  template Vec3 InertialMomentum<N>(const SpacecraftModel<N>&, const AttitudeState<N>&);      \
  template AttitudeRunResult RunAttitudeManeuver<N>(                                          \
      const SteeringLaw<N>&, const SpacecraftModel<N>&, const AttitudePlant&, const VecN<N>&, \
      const AttitudeRunOptions&);
CMGLAB_INSTANTIATE_ATTITUDE(4)
CMGLAB_INSTANTIATE_ATTITUDE(kDynamic)
#undef CMGLAB_INSTANTIATE_ATTITUDE

}  // namespace cmglab
