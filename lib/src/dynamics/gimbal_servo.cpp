// Spacecraft + CMG plant with gimbal rates as states (see the header for the equations).
#include "cmglab/dynamics/gimbal_servo.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cmglab {

std::string ToString(GimbalServoMode m) {
  switch (m) {
    case GimbalServoMode::kIdeal:
      return "ideal";
    case GimbalServoMode::kFirstOrder:
      return "first_order";
    case GimbalServoMode::kPi:
      return "pi";
  }
  return "?";
}

GimbalServoMode GimbalServoModeFromString(std::string_view s) {
  std::string l(s);
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
  if (l == "ideal") return GimbalServoMode::kIdeal;
  if (l == "first_order") return GimbalServoMode::kFirstOrder;
  if (l == "pi") return GimbalServoMode::kPi;
  throw std::invalid_argument("unknown gimbal servo '" + std::string(s) +
                              "' (known: ideal, first_order, pi)");
}

bool GimbalServoOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(time_constant > 0) || !std::isfinite(time_constant))
    return fail("servo_time_constant must be > 0 and finite");
  if (!std::isfinite(integral_gain)) return fail("servo integral gain must be finite");
  if (!(rate_limit >= 0) || !std::isfinite(rate_limit))
    return fail("gimbal rate limit must be >= 0 and finite");
  if (!(accel_limit >= 0) || !std::isfinite(accel_limit))
    return fail("gimbal acceleration limit must be >= 0 and finite");
  if (!(max_step_ratio > 0) || !(max_step_ratio <= 2.5))
    return fail("servo max_step_ratio must be in (0, 2.5]");
  if (!(step_tolerance >= 0) || !(step_tolerance <= 1e-3))
    return fail("servo step_tolerance must be in [0, 1e-3]");
  return true;
}

double GimbalServoOptions::EffectiveIntegralGain() const {
  return integral_gain < 0 ? 1.0 / (4 * time_constant * time_constant) : integral_gain;
}

template <int N>
GimbalPlantState<N> MakeGimbalPlantState(const Vec3& omega, const VecN<N>& gamma,
                                         const VecN<N>& rates) {
  if (rates.size() != gamma.size())
    throw std::invalid_argument("gimbal plant: " + std::to_string(gamma.size()) +
                                " gimbal angles but " + std::to_string(rates.size()) + " rates");
  GimbalPlantState<N> x;
  x.omega = omega;
  x.gamma = gamma;
  x.rates = rates;
  x.servo_integral.setZero(gamma.size());
  return x;
}

template <int N>
GimbalPlantState<N> MakeGimbalPlantState(const Vec3& omega, const VecN<N>& gamma) {
  return MakeGimbalPlantState<N>(omega, gamma, VecN<N>::Zero(gamma.size()));
}

namespace {

// Clips v_i to ±limit (limit > 0); returns how many were clipped.
template <int N>
int Clip(double limit, VecN<N>* v) {
  if (!(limit > 0)) return 0;
  int clipped = 0;
  for (Eigen::Index i = 0; i < v->size(); ++i) {
    const double c = std::clamp((*v)[i], -limit, limit);
    clipped += c != (*v)[i];
    (*v)[i] = c;
  }
  return clipped;
}

// d_i = (I_cf − I_ch) ω_h ω_f − I_wh Ω ω_f: gyroscopic torque on gimbal i about g_i
// (Schaub & Junkins, VSCMG gimbal equation, with ω_s = ω_h, ω_t = ω_f).
template <int N>
VecN<N> GimbalGyroTorque(const SpacecraftModel<N>& m, const SpacecraftState<N>& s,
                         const Vec3& omega) {
  const VecN<N> wh = s.kin.H.transpose() * omega;
  const VecN<N> wf = s.kin.F.transpose() * omega;
  return (m.params.I_cf - m.params.I_ch) * wh.cwiseProduct(wf) - m.wheel_momentum() * wf;
}

}  // namespace

template <int N>
void GimbalPlantDerivative(const SpacecraftModel<N>& m, const SpacecraftState<N>& s,
                           const GimbalServoOptions& o, const GimbalPlantState<N>& x,
                           const VecN<N>& command, const Vec3& tau_e, GimbalPlantRate<N>* dx) {
  const int n = m.size();
  if (x.gamma.size() != n || x.rates.size() != n || x.servo_integral.size() != n ||
      command.size() != n)
    throw std::invalid_argument("gimbal plant: expected " + std::to_string(n) +
                                " gimbal angles, rates, integrals and commands");
  // Saturation of the command: non-finite components hold the current rate.
  dx->command = command;
  dx->saturated = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(command[i])) {
      dx->command[i] = std::isfinite(x.rates[i]) ? x.rates[i] : 0.0;
      ++dx->saturated;
    }
  }
  dx->saturated += Clip<N>(o.rate_limit, &dx->command);
  dx->integral_dot.setZero(n);
  const double I_cg = m.params.I_cg;

  if (o.mode == GimbalServoMode::kIdeal) {
    dx->gamma_dot = dx->command;
    dx->rates_dot.setZero(n);
    dx->motor_torque.setZero(n);
    dx->omega_dot = AngularAcceleration(m, s, x.omega, dx->gamma_dot, dx->rates_dot, tau_e);
    return;
  }
  dx->gamma_dot = x.rates;
  const VecN<N> d = GimbalGyroTorque(m, s, x.omega);
  if (o.mode == GimbalServoMode::kFirstOrder) {
    // γ̈ = (γ̇_c − γ̇)/τ_s, then the body equation (= eqs. (4)–(5) with J_T(γ)).
    dx->rates_dot = (dx->command - x.rates) / o.time_constant;
    dx->saturated += Clip<N>(o.accel_limit, &dx->rates_dot);
    dx->omega_dot = AngularAcceleration(m, s, x.omega, x.rates, dx->rates_dot, tau_e);
    // The motor torque that produces it: u = I_cg (Gᵀω̇ + γ̈) + d.
    dx->motor_torque = I_cg * (m.array.g.transpose() * dx->omega_dot + dx->rates_dot) + d;
    return;
  }
  // kPi: u = I_cg [(γ̇_c − γ̇)/τ_s + K_I ξ], clipped to I_cg accel_limit.
  dx->integral_dot = dx->command - x.rates;
  dx->motor_torque =
      I_cg * (dx->integral_dot / o.time_constant + o.EffectiveIntegralGain() * x.servo_integral);
  dx->saturated += Clip<N>(I_cg * o.accel_limit, &dx->motor_torque);
  // R: the body equation's right-hand side without the γ̈ term.
  const Vec3 R = tau_e - x.omega.cross(s.J * x.omega) - m.wheel_momentum() * (s.kin.F * x.rates) +
                 InternalTorque(m, s, x.omega, x.rates, VecN<N>(VecN<N>::Zero(n)));
  const Mat3 M = s.J - I_cg * m.array.g * m.array.g.transpose();
  SmallCholesky<3> M_llt;
  if (!M_llt.Compute(M))
    throw std::runtime_error("gimbal plant: J_T - I_cg G G^T is not positive definite");
  const VecN<N> net = dx->motor_torque - d;
  dx->omega_dot = R - m.array.g * net;
  M_llt.SolveInPlace(&dx->omega_dot);
  dx->rates_dot = net / I_cg - m.array.g.transpose() * dx->omega_dot;
}

template <int N>
void AdvanceGimbalPlant(const GimbalPlantState<N>& x, double h, const GimbalPlantRate<N>& dx,
                        GimbalPlantState<N>* out) {
  out->omega = x.omega + h * dx.omega_dot;
  out->gamma = x.gamma + h * dx.gamma_dot;
  out->rates = x.rates + h * dx.rates_dot;
  out->servo_integral = x.servo_integral + h * dx.integral_dot;
}

template <int N>
Vec3 TotalAngularMomentum(const SpacecraftModel<N>& m, const SpacecraftState<N>& s,
                          const GimbalPlantState<N>& x) {
  return AngularMomentum(m, s, x.omega, x.rates);
}

int ServoSubsteps(const GimbalServoOptions& o, double dt) {
  if (o.mode == GimbalServoMode::kIdeal) return 1;
  const double h_max = o.max_step_ratio * o.time_constant;
  // A relative slack keeps dt = k h_max exactly at k substeps.
  return std::max(1, static_cast<int>(std::ceil(dt / h_max * (1 - 1e-12))));
}

template <int N>
double MomentumWeightedDifference(const SpacecraftModel<N>& m, const GimbalServoOptions& o,
                                  const GimbalPlantState<N>& a, const GimbalPlantState<N>& b) {
  const double J = m.params.J_T.cwiseAbs().rowwise().sum().maxCoeff();  // ‖J_T‖∞ ≥ ‖J_T‖₂
  const double I_cg = m.params.I_cg;
  double e = J * (a.omega - b.omega).norm();
  e = std::max(e, m.wheel_momentum() * (a.gamma - b.gamma).norm());
  e = std::max(e, I_cg * (a.rates - b.rates).norm());
  e = std::max(e, I_cg / o.time_constant * (a.servo_integral - b.servo_integral).norm());
  // std::max drops a NaN second argument: report non-finite states explicitly.
  if (!a.omega.allFinite() || !a.gamma.allFinite() || !a.rates.allFinite() ||
      !b.omega.allFinite() || !b.gamma.allFinite() || !b.rates.allFinite())
    return std::numeric_limits<double>::quiet_NaN();
  return e;
}

#define CMGLAB_INSTANTIATE_GIMBAL_SERVO(N)                                                      \
  template GimbalPlantState<N> MakeGimbalPlantState<N>(const Vec3&, const VecN<N>&,             \
                                                       const VecN<N>&);                         \
  template GimbalPlantState<N> MakeGimbalPlantState<N>(const Vec3&, const VecN<N>&);            \
  template void GimbalPlantDerivative<N>(const SpacecraftModel<N>&, const SpacecraftState<N>&,  \
                                         const GimbalServoOptions&, const GimbalPlantState<N>&, \
                                         const VecN<N>&, const Vec3&, GimbalPlantRate<N>*);     \
  template void AdvanceGimbalPlant<N>(const GimbalPlantState<N>&, double,                       \
                                      const GimbalPlantRate<N>&, GimbalPlantState<N>*);         \
  template Vec3 TotalAngularMomentum<N>(const SpacecraftModel<N>&, const SpacecraftState<N>&,   \
                                        const GimbalPlantState<N>&);                            \
  template double MomentumWeightedDifference<N>(                                                \
      const SpacecraftModel<N>&, const GimbalServoOptions&, const GimbalPlantState<N>&,         \
      const GimbalPlantState<N>&);

CMGLAB_INSTANTIATE_GIMBAL_SERVO(4)
CMGLAB_INSTANTIATE_GIMBAL_SERVO(kDynamic)

}  // namespace cmglab
