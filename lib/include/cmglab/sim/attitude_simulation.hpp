// Attitude manoeuvres with a CMG cluster: quaternion-feedback control, a steering law, and the
// rigid-body + CMG equations of motion integrated by RK4 (docs/benchmarks.md#plant).
//
// Plant: the body + CMG equations of motion with the gimbal rates as states, driven by a
// gimbal-rate servo (dynamics/gimbal_servo.hpp), on the consistent inertia model, plus the
// attitude quaternion. With the CMG inertias I_cg = I_ch = I_cf = 0 and the ideal servo they are
// the equations of B. Wie, D. Bailey, C. Heiberg, JGCD 24(5), 2001, §II (h0: rotor momentum of one
// CMG, no external torque):
// clang-format off
//   q̇ = ½ q ⊗ (0, ω)                                  (attitude quaternion, body → inertial)
//   J ω̇ + ω × (J ω + h) = −ḣ,   h = h0 Σ h_i(γ),   ḣ = h0 F(γ) γ̇
//   L_inertial = R(q) L,  L = J_T(γ) ω + I_cg G γ̇ + h   is constant
// clang-format on
// Control loop, every step of length Δt (the sampled system of a flight computer):
//   1. τ from the quaternion feedback (dynamics/quaternion_feedback.hpp);
//   2. CMG momentum-rate command ḣ_c = −τ − ω × h (WBH 2001), normalised u = ḣ_c / h0 — the
//      torque the steering law is asked for (F γ̇ = u, the sign convention of law.hpp);
//   3. the law's rates γ̇_c, then the per-gimbal rate limit |γ̇_c,i| ≤ r (mode `scale`: the whole
//      vector scaled, keeping the torque direction; `clip`: each rate saturated, by the servo);
//   4. RK4 over the step with γ̇_c held (zero-order hold), in ServoSubsteps() substeps; the servo
//      (ideal, first order or PI, with its optional acceleration limit) turns γ̇_c into γ̇.
// Torque error, as §4.2: e_k = |F(γ_{k+1}) γ̇_c,k − u_k| (units of h0 per second), γ̇_c,k after
// the limit.
//
//   cmglab::AttitudePlant p;  p.J = Vec3(21400, 20100, 5000).asDiagonal();  p.h0 = 1000;
//   auto model = cmglab::MakeAttitudeModel<4>(array, p);
//   cmglab::AttitudeRunOptions o;  o.q_target = Eigen::Quaterniond(std::sqrt(0.84), 0.4, 0, 0);
//   auto r = cmglab::RunAttitudeManeuver<4>(*law, model, p, gamma0, o);
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "cmglab/dynamics/gimbal_servo.hpp"
#include "cmglab/dynamics/quaternion_feedback.hpp"
#include "cmglab/dynamics/rk4_substeps.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {

struct AttitudePlant {
  Mat3 J = Vec3(21400, 20100, 5000).asDiagonal();  // kg m², total at γ = 0 (WBH 2001)
  double h0 = 1000;                                // N m s, rotor momentum of one CMG
  double I_cg = 0, I_ch = 0, I_cf = 0;             // kg m², whole CMG (WBH 2001: neglected)
  // The servo; its rate_limit and accel_limit are set from AttitudeRunOptions.
  GimbalServoOptions servo{GimbalServoMode::kIdeal};
  bool IsValid(std::string* error) const;  // J SPD, h0 > 0, inertias >= 0, servo valid
  // As spacecraft parameters: inertia model kConsistent, I_wh Ω = h0.
  SpacecraftParameters Parameters() const;
};

// The spacecraft model of the plant. Throws std::invalid_argument for an invalid plant.
template <int N>
SpacecraftModel<N> MakeAttitudeModel(const Array& array, const AttitudePlant& plant);

enum class RateLimitMode { kScale, kClip };
std::string ToString(RateLimitMode m);                      // "scale" | "clip"
RateLimitMode RateLimitModeFromString(std::string_view s);  // throws std::invalid_argument

struct AttitudeRunOptions {
  double dt = 0.01;        // s, control period and RK4 step
  double duration = 20.0;  // s
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_target = Eigen::Quaterniond::Identity();
  Vec3 omega0 = Vec3::Zero();  // rad/s
  QuaternionFeedbackOptions control;
  double rate_limit = 0.0;  // rad/s, per gimbal; 0 = off
  RateLimitMode rate_limit_mode = RateLimitMode::kScale;
  double accel_limit = 0.0;  // rad/s², per gimbal (first_order, pi servos); 0 = off
  double settle_deg = 0.1;   // settling band of settling_time
  bool record = true;        // keep the per-step series
  bool IsValid(std::string* error) const;
};

// State of the integrated system: the attitude and the servo plant's (ω, γ, γ̇, ξ). q is
// normalised after every step.
template <int N>
struct AttitudeState {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  GimbalPlantState<N> x;
  double next_substep = 0;  // s, the error-controlled substep carried between steps (0: h_max)
};

// One row per step k = 0…steps−1 (the values at t_k and the rates applied over [t_k, t_k+1]).
struct AttitudeSeries {
  int n = 0;
  std::vector<double> t, torque_error, u_norm, attitude_error_deg, momentum_drift;
  std::vector<double> q, omega, u;   // 4 (x, y, z, w), 3, 3 per row
  std::vector<double> gamma, rates;  // n per row
  std::vector<char> rate_limited;    // the rate or acceleration limit changed the law's rates
  size_t size() const { return t.size(); }
};

struct AttitudeRunStats {
  SolveRecord solves;  // per solve of a solver law: wall time, iterations
  long steps = 0;
  double max_torque_error = 0, rms_torque_error = 0;  // units of h0 per second
  double max_rate = 0;                                // max_k,i |γ̇_i| (rad/s)
  // Steps where the rate limit changed the law's rates (scaled, or clipped by the servo), and
  // where the servo saturated anything (command or acceleration) at the step's first stage.
  long rate_limited_steps = 0, servo_saturated_steps = 0, fallback_steps = 0;
  // RK4 substeps kept, retried shorter, and kept at the smallest substep with the error above
  // servo.step_tolerance (StepAttitude).
  long rk4_substeps = 0, rejected_substeps = 0, unresolved_substeps = 0;
  // max_k |L_k − L_0| / max(|L_0|, N h0), L in inertial components (N h0: the momentum scale,
  // since L_0 = 0 for a start at rest with zero cluster momentum).
  double momentum_drift = 0;
  double peak_attitude_error_deg = 0, final_attitude_error_deg = 0;
  // Time after which the attitude error stays below settle_deg; negative if it never settles.
  double settling_time = -1;
  Eigen::VectorXd final_gamma;
  double seconds = 0;  // wall time (not bit-reproducible)
};

struct AttitudeRunResult {
  AttitudeRunStats stats;
  AttitudeSeries series;
};

// One control step of length dt with the rate command held: one RK4 step (ideal servo), or RK4
// substeps of at most max_step_ratio · τ_s, fixed (servo.step_tolerance = 0) or chosen by error
// control (dynamics/rk4_substeps.hpp); normalises q after every substep. Adds the substep counts
// to *stats if given. Returns the servo's saturation count at the first stage.
template <int N>
int StepAttitude(const SpacecraftModel<N>& model, const GimbalServoOptions& servo,
                 const VecN<N>& command, double dt, AttitudeState<N>* s,
                 Rk4SubstepStats* stats = nullptr);
// Total angular momentum in inertial components, R(q) L.
template <int N>
Vec3 InertialMomentum(const SpacecraftModel<N>& model, const AttitudeState<N>& s);

// Throws std::invalid_argument for invalid plant or options, or a wrong number of angles.
template <int N>
AttitudeRunResult RunAttitudeManeuver(const SteeringLaw<N>& law, const SpacecraftModel<N>& model,
                                      const AttitudePlant& plant, const VecN<N>& gamma0,
                                      const AttitudeRunOptions& options);

}  // namespace cmglab
