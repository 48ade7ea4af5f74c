// Spacecraft + CMG plant with the gimbal rates as states, driven by a gimbal-rate servo.
//
// State x = (ω, γ, γ̇[, ξ]): body rate, gimbal angles, gimbal rates (and, for the PI servo, the
// integral ξ of the rate error). Input: the steering law's rate command γ̇_c and the external
// torque τ_e. The wheel speed Ω relative to its gimbal is constant (its motor holds it).
//
// clang-format off
// Total angular momentum about the centre of mass, body components (dynamics/spacecraft.hpp (*)):
//   L = J_T(γ) ω + I_cg G γ̇ + I_wh Ω Σ h_i,   G = [g_1 … g_N]
// Body + gimbal frames + wheels (Euler, dL/dt + ω × L = τ_e; Schaub & Junkins, "Analytical
// Mechanics of Space Systems", 4th ed., AIAA 2018, §4.8, VSCMG equations with Ω̇ = 0):
//   J_T(γ) ω̇ = τ_e − ω × L − J̇_T ω − I_cg G γ̈ − I_wh Ω F γ̇,
//   J̇_T ω  = (I_ch − I_cf) Σ γ̇_i (f_i h_iᵀ + h_i f_iᵀ) ω                (= eqs. (4)–(5))
// Gimbal i about g_i (same reference; h × f = g, ω_h = h_iᵀω, ω_f = f_iᵀω), motor torque u_i:
//   I_cg (g_iᵀ ω̇ + γ̈_i) = u_i − d_i,   d_i = (I_cf − I_ch) ω_h ω_f − I_wh Ω ω_f
// Servo modes (the command first saturated: |γ̇_c,i| ≤ rate_limit, non-finite → x.rates_i):
//   kIdeal       γ̇ = γ̇_c (the paper's assumption); γ̈ neglected (0); x.rates is not a state here
//                (dx.gamma_dot = command, dx.rates_dot = 0). L is NOT conserved in this mode.
//   kFirstOrder  γ̈ = (γ̇_c − γ̇) / τ_s, |γ̈_i| ≤ accel_limit: a feedback-linearised motor loop
//                (as Basilisk's gimbal-rate servo for VSCMGs: u = I_cg(g ᵀω̇ + γ̈_des) + d).
//                γ̈ is then known exactly and ω̇ follows from the body equation.
//   kPi          u_i = I_cg [ (γ̇_c,i − γ̇_i)/τ_s + K_I ξ_i ],  ξ̇ = γ̇_c − γ̇,  |u_i| ≤ I_cg accel_limit:
//                the motor torque is the output; body and gimbal equations are solved together,
//                (J_T − I_cg G Gᵀ) ω̇ = R − G (u − d),  γ̈ = (u − d)/I_cg − Gᵀ ω̇,
//                R = τ_e − ω × L − J̇_T ω − I_wh Ω F γ̇. Gyroscopic torques d are disturbances.
// clang-format on
// With τ_e = 0 and InertiaModel::kConsistent, L is a constant of the motion in kFirstOrder and
// kPi whatever the command (the servo torques are internal). With kPaper (J_T constant) the same
// equations are evaluated on the constant J_T (dL/dt + ω × L = τ_e − J̇_T ω: not conserved); the
// spacecraft experiment rejects that combination.
//
// Stiffness: the servo pole is −1/τ_s; classical RK4 is stable on it for h < 2.78 τ_s.
// ServoSubsteps() gives the number of RK4 substeps that keeps h ≤ max_step_ratio · τ_s.
// Accuracy: near a singular pass a law's command changes on time scales far shorter than τ_s
// (∂γ̇_c/∂γ ~ |u|/σ_3², and the rates it asks for grow like 1/σ_3), which a substep chosen from
// τ_s alone does not resolve. With step_tolerance > 0 the substeps are chosen by error control
// (dynamics/rk4_substeps.hpp) on MomentumWeightedDifference, relative to the momentum scale.
//
//   cmglab::SpacecraftModel<4> m(array, params);       // params.inertia = kConsistent
//   cmglab::GimbalServoOptions so;                     // first order, τ_s = 5 ms
//   cmglab::GimbalPlantState<4> x = cmglab::MakeGimbalPlantState<4>(omega0, gamma0);
//   cmglab::SpacecraftState<4> s;
//   cmglab::ComputeSpacecraftState(m, x.gamma, &s);    // kinematics and J_T at x.gamma
//   cmglab::GimbalPlantRate<4> dx;
//   cmglab::GimbalPlantDerivative(m, s, so, x, command, tau_e, &dx);
//   cmglab::AdvanceGimbalPlant(x, h, dx, &x_stage);    // x + h dx (for an RK stage)
//   Vec3 L = cmglab::TotalAngularMomentum(m, s, x);
#pragma once

#include <string>
#include <string_view>

#include "cmglab/dynamics/spacecraft.hpp"

namespace cmglab {

enum class GimbalServoMode { kIdeal, kFirstOrder, kPi };
std::string ToString(GimbalServoMode m);  // "ideal" | "first_order" | "pi"
// Throws std::invalid_argument naming the unknown string.
GimbalServoMode GimbalServoModeFromString(std::string_view s);

struct GimbalServoOptions {
  GimbalServoMode mode = GimbalServoMode::kFirstOrder;
  double time_constant = 0.005;  // s, τ_s (kPi: proportional gain 1/τ_s)
  double integral_gain = -1;     // 1/s², K_I of kPi; < 0: 1/(4 τ_s²) (critically damped)
  double rate_limit = 0;         // rad/s, |γ̇_c,i| ≤ rate_limit (0: off)
  double accel_limit = 0;        // rad/s², |γ̈_i| ≤ accel_limit (0: off)
  double max_step_ratio = 0.5;   // RK4 substep h ≤ max_step_ratio · τ_s (in (0, 2.5])
  // Local error bound of an RK4 substep (step doubling), relative to the momentum scale
  // max(|L_0|, N I_wh Ω), in the norm of MomentumWeightedDifference; 0: fixed substeps.
  double step_tolerance = 1e-12;
  // time_constant > 0, limits ≥ 0, max_step_ratio in (0, 2.5], step_tolerance in [0, 1e-3],
  // all finite.
  bool IsValid(std::string* error) const;
  double EffectiveIntegralGain() const;
};

template <int N>
struct GimbalPlantState {
  Vec3 omega = Vec3::Zero();  // ω, rad/s, body frame
  VecN<N> gamma;              // γ, rad
  VecN<N> rates;              // γ̇, rad/s
  VecN<N> servo_integral;     // ξ (kPi), rad; zero otherwise
};

// ω, γ, γ̇ given (γ̇ = 0 without rates), ξ = 0. Throws std::invalid_argument on a size mismatch.
template <int N>
GimbalPlantState<N> MakeGimbalPlantState(const Vec3& omega, const VecN<N>& gamma,
                                         const VecN<N>& rates);
template <int N>
GimbalPlantState<N> MakeGimbalPlantState(const Vec3& omega, const VecN<N>& gamma);

template <int N>
struct GimbalPlantRate {
  Vec3 omega_dot = Vec3::Zero();  // ω̇
  VecN<N> gamma_dot;              // γ̇ (kIdeal: the saturated command)
  VecN<N> rates_dot;              // γ̈ (exact; kIdeal: 0)
  VecN<N> integral_dot;           // ξ̇ (kPi), else 0
  VecN<N> motor_torque;           // u_i, N m, gimbal motor torque (kIdeal: 0)
  VecN<N> command;                // the command after saturation
  int saturated = 0;  // components of the command or γ̈/u clipped, or non-finite (held)
};

// The state derivative for rate command `command` (any value; saturated as above) and external
// torque tau_e. s must hold ComputeSpacecraftState(m, x.gamma). Never throws for a non-finite
// command (held and counted); throws std::invalid_argument for wrong sizes or invalid options.
template <int N>
void GimbalPlantDerivative(const SpacecraftModel<N>& m, const SpacecraftState<N>& s,
                           const GimbalServoOptions& o, const GimbalPlantState<N>& x,
                           const VecN<N>& command, const Vec3& tau_e, GimbalPlantRate<N>* dx);

// *out = x + h dx (every state component; out may alias x).
template <int N>
void AdvanceGimbalPlant(const GimbalPlantState<N>& x, double h, const GimbalPlantRate<N>& dx,
                        GimbalPlantState<N>* out);

// L = J_T(γ) ω + I_cg G γ̇ + I_wh Ω Σ h_i at x (s at x.gamma).
template <int N>
Vec3 TotalAngularMomentum(const SpacecraftModel<N>& m, const SpacecraftState<N>& s,
                          const GimbalPlantState<N>& x);

// RK4 substeps per step dt: the smallest m with dt/m ≤ max_step_ratio · τ_s (1 for kIdeal).
int ServoSubsteps(const GimbalServoOptions& o, double dt);

// Size of the state difference a − b in N m s: the largest change of L each part can cause to
// first order, max(‖J_T‖∞ ‖δω‖, I_wh Ω ‖δγ‖, I_cg ‖δγ̇‖, I_cg ‖δξ‖ / τ_s) (∂L/∂γ_i = I_wh Ω f_i
// + O(I_c ω); ξ acts through u = I_cg K_I ξ over ~τ_s). NaN or ∞ if a state is not finite.
template <int N>
double MomentumWeightedDifference(const SpacecraftModel<N>& m, const GimbalServoOptions& o,
                                  const GimbalPlantState<N>& a, const GimbalPlantState<N>& b);

}  // namespace cmglab
