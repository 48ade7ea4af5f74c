// Quaternion-feedback attitude regulator for rest-to-rest eigenaxis manoeuvres
// (docs/benchmarks.md#controller).
//
// Source: B. Wie, H. Weiss, A. Arapostathis, "Quaternion feedback regulator for spacecraft
// eigenaxis rotations", JGCD 12(3), 375–380, 1989; as used with CMGs by B. Wie, D. Bailey,
// C. Heiberg, "Singularity robust steering logic for redundant single-gimbal control moment
// gyros", JGCD 24(5), 865–872, 2001. The slew-rate limit is the saturated form of B. Wie, J. Lu,
// "Feedback control logic for spacecraft eigenaxis rotations under slew rate and control
// constraints", JGCD 18(6), 1372–1379, 1995.
//
// Quaternions are Eigen::Quaterniond (scalar w = q4); q maps body to inertial components. The
// attitude error is q_e = q_c⁻¹ ⊗ q (body relative to the target q_c), taken with q_e4 ≥ 0 (the
// short way round); e = vec(q_e).
//
// clang-format off
//   τ = −K e − C ω                                              (WWA 1989, K = k J, C = c J)
//   linearised (e ≈ θ/2):  J θ̈ + C θ̇ + K θ/2 = 0  ⇒  K = 2 ω_n² J,  C = 2 ζ ω_n J
//   integral action:       τ −= (K / T_i) ∫ e dt                  (T_i > 0; off for T_i = 0)
//   slew-rate limit:       τ = −C (ω + sat_ω̄(C⁻¹ K e)) − …,   sat_ω̄(x) = x min(1, ω̄/|x|)
//                          (Wie & Lu 1995: a rest-to-rest slew cruises at |ω| = ω̄ about the
//                           eigenaxis; with K, C ∝ J, C⁻¹K = (ω_n/ζ) I)
//   optional: τ += ω × J ω  (cancel the body's gyroscopic torque; off by default, as WWA)
//
// Form kWie2002, the saturated PID of B. Wie, C. Heiberg, D. Bailey, "Rapid multitarget
// acquisition and pointing control of agile spacecraft", JGCD 25(1), 96–104, 2002 ("Wie's
// limiter"), with the gains of a public MATLAB recreation of WBH 2001's simulation:
//   τ = −J (2k sat_L(e + (1/T) ∫e dt) + c ω),   k = ω_n² + 2ζω_n/T,  c = 2ζω_n + 1/T
//   L_i = (c / 2k) min(√(4 a_i |e_i|), ω̄)       (per axis; a_i: the axis' acceleration limit)
// so that the commanded rate (2k/c) sat(·) is at most ω̄ and at most the rate from which the axis
// can still stop within |e_i| at a_i. Without integral action (T = 0) k = ω_n², c = 2ζω_n. An
// a_i = 0 drops that axis' braking term, ω̄ = 0 the slew term (both 0: no saturation). The
// integral is reset once when max_i |e_i| first falls below integral_reset_error (the
// recreation's one-time reset; 0 = never).
// clang-format on
//
//   cmglab::QuaternionFeedbackOptions o;  o.omega_n = 0.6;  o.zeta = 0.9;
//   cmglab::QuaternionFeedback c(J, o);
//   Vec3 tau = c.Torque(q, omega, q_target, integral_of_e);   // N m, body frame
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "cmglab/types.hpp"

namespace cmglab {

enum class FeedbackForm { kWWA1989, kWie2002 };
std::string ToString(FeedbackForm f);  // "wwa1989" | "wie2002"
// Throws std::invalid_argument naming the unknown form.
FeedbackForm FeedbackFormFromString(const std::string& s);

struct QuaternionFeedbackOptions {
  FeedbackForm form = FeedbackForm::kWWA1989;
  double omega_n = 0.6;            // rad/s, closed-loop natural frequency (linearised)
  double zeta = 0.9;               // damping ratio
  double integral_time = 0.0;      // s, T_i of the integral action; 0 = off
  double slew_rate_limit = 0.0;    // rad/s, ω̄ of the saturated law; 0 = off
  bool cancel_gyroscopic = false;  // add ω × J ω
  // kWie2002 only: a_i (rad/s²) of the limiter, and the one-time reset threshold of ∫e.
  Vec3 axis_accel = Vec3::Zero();
  double integral_reset_error = 0.0;
  // ω_n > 0, ζ > 0, T_i ≥ 0, ω̄ ≥ 0, a_i ≥ 0, reset ≥ 0, all finite; a_i and the reset only with
  // kWie2002. On failure writes the reason, returns false.
  bool IsValid(std::string* error) const;
};

// Vector part of q_e = q_c⁻¹ ⊗ q with q_e4 ≥ 0.
Vec3 AttitudeErrorVector(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_target);
// Rotation angle of q_e (rad, in [0, π]).
double AttitudeErrorAngle(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_target);

class QuaternionFeedback {
 public:
  // Throws std::invalid_argument for invalid options or a J that is not symmetric positive
  // definite.
  QuaternionFeedback(const Mat3& J, const QuaternionFeedbackOptions& options);
  const Mat3& K() const { return K_; }
  const Mat3& C() const { return C_; }
  const QuaternionFeedbackOptions& options() const { return o_; }
  // Control torque (N m, body frame). `integral` is ∫ e dt (ignored without integral action).
  Vec3 Torque(const Eigen::Quaterniond& q, const Vec3& omega, const Eigen::Quaterniond& q_target,
              const Vec3& integral) const;

 private:
  Vec3 Wie2002Torque(const Vec3& e, const Vec3& omega, const Vec3& integral) const;

  Mat3 J_, K_, C_, CinvK_;
  double k_ = 0, c_ = 0;  // kWie2002 gains
  QuaternionFeedbackOptions o_;
};

}  // namespace cmglab
