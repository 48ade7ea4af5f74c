#include "cmglab/dynamics/quaternion_feedback.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cmglab {

std::string ToString(FeedbackForm f) { return f == FeedbackForm::kWie2002 ? "wie2002" : "wwa1989"; }

FeedbackForm FeedbackFormFromString(const std::string& s) {
  if (s == "wwa1989") return FeedbackForm::kWWA1989;
  if (s == "wie2002") return FeedbackForm::kWie2002;
  throw std::invalid_argument("unknown feedback form '" + s + "' (known: wwa1989, wie2002)");
}

bool QuaternionFeedbackOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(omega_n) && omega_n > 0)) return fail("omega_n must be > 0");
  if (!(std::isfinite(zeta) && zeta > 0)) return fail("zeta must be > 0");
  if (!(std::isfinite(integral_time) && integral_time >= 0))
    return fail("integral_time must be >= 0");
  if (!(std::isfinite(slew_rate_limit) && slew_rate_limit >= 0))
    return fail("slew_rate_limit must be >= 0");
  if (!(axis_accel.allFinite() && axis_accel.minCoeff() >= 0))
    return fail("axis_accel entries must be >= 0");
  if (!(std::isfinite(integral_reset_error) && integral_reset_error >= 0))
    return fail("integral_reset_error must be >= 0");
  if (form != FeedbackForm::kWie2002 && (axis_accel != Vec3::Zero() || integral_reset_error > 0))
    return fail("axis_accel and integral_reset_error need form wie2002");
  return true;
}

Vec3 AttitudeErrorVector(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_target) {
  const Eigen::Quaterniond qe = q_target.conjugate() * q;
  return qe.w() >= 0 ? Vec3(qe.vec()) : Vec3(-qe.vec());
}

double AttitudeErrorAngle(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_target) {
  const Eigen::Quaterniond qe = q_target.conjugate() * q;
  // 2 atan2(|vec|, |w|) is accurate near 0 as well as near π (acos is not).
  return 2 * std::atan2(qe.vec().norm(), std::abs(qe.w()));
}

QuaternionFeedback::QuaternionFeedback(const Mat3& J, const QuaternionFeedbackOptions& o)
    : J_(J), o_(o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("quaternion feedback: " + error);
  if (!J.allFinite() || (J - J.transpose()).norm() > 1e-12 * J.norm() ||
      J.llt().info() != Eigen::Success)
    throw std::invalid_argument("quaternion feedback: J must be symmetric positive definite");
  // Linearised closed loop J θ̈ + C θ̇ + K θ/2 = 0 (e ≈ θ/2) with K, C ∝ J (WWA 1989).
  K_ = 2 * o.omega_n * o.omega_n * J;
  C_ = 2 * o.zeta * o.omega_n * J;
  CinvK_ = (o.omega_n / o.zeta) * Mat3::Identity();
  const double inv_T = o.integral_time > 0 ? 1 / o.integral_time : 0;
  k_ = o.omega_n * o.omega_n + 2 * o.zeta * o.omega_n * inv_T;
  c_ = 2 * o.zeta * o.omega_n + inv_T;
}

Vec3 QuaternionFeedback::Wie2002Torque(const Vec3& e, const Vec3& omega,
                                       const Vec3& integral) const {
  const Vec3 x = o_.integral_time > 0 ? Vec3(e + integral / o_.integral_time) : e;
  Vec3 sat = x;
  for (int i = 0; i < 3; ++i) {
    double rate = std::numeric_limits<double>::infinity();
    if (o_.axis_accel[i] > 0) rate = std::sqrt(4 * o_.axis_accel[i] * std::abs(e[i]));
    if (o_.slew_rate_limit > 0) rate = std::min(rate, o_.slew_rate_limit);
    const double L = c_ / (2 * k_) * rate;  // +∞ without either limit
    sat[i] = std::clamp(x[i], -L, L);
  }
  return -J_ * (2 * k_ * sat + c_ * omega);
}

Vec3 QuaternionFeedback::Torque(const Eigen::Quaterniond& q, const Vec3& omega,
                                const Eigen::Quaterniond& q_target, const Vec3& integral) const {
  const Vec3 e = AttitudeErrorVector(q, q_target);
  Vec3 tau;
  if (o_.form == FeedbackForm::kWie2002) {
    tau = Wie2002Torque(e, omega, integral);
  } else if (o_.slew_rate_limit > 0) {
    // Wie & Lu 1995: τ = −C (ω + sat(C⁻¹K e)), the saturation a scaling of the whole vector
    // (the eigenaxis direction is kept).
    Vec3 w_cmd = CinvK_ * e;
    const double n = w_cmd.norm();
    if (n > o_.slew_rate_limit) w_cmd *= o_.slew_rate_limit / n;
    tau = -C_ * (omega + w_cmd);
  } else {
    tau = -K_ * e - C_ * omega;  // WWA 1989
  }
  if (o_.form == FeedbackForm::kWWA1989 && o_.integral_time > 0)
    tau -= (K_ * integral) / o_.integral_time;
  if (o_.cancel_gyroscopic) tau += omega.cross(J_ * omega);
  return tau;
}

}  // namespace cmglab
