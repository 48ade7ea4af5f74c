// Spacecraft angular-rate control with CMGs (paper §4.3, Figs. 5–6): the controller of eq. (25),
// any steering law turning its torque into gimbal rates, and the dynamics of eqs. (4)–(5)
// (cmglab/dynamics/spacecraft.hpp) integrated by RK4 with a fixed step (paper: Δt = 0.1 s).
//
// Controller, eq. (25), with the sign convention of eq. (6) (τ_CMG = −I_wh Ω F γ̇):
//   F γ̇ = u := [K_P J_T (ω − ω^e) − ω × J_T ω + τ_i] / (I_wh Ω),
//   ω^e(t) = a ∘ sin(b t + φ), the paper's a = 0.1 (1, 1, 1), b = (0.1, 0.2, 0.3), φ = 0.
// Put into eq. (4), a law that meets F γ̇ = u exactly gives J_T ω̇ = −K_P J_T (ω − ω^e) + τ_e, i.e.
// ω̇ = −K_P (ω − ω^e) without external torque, whatever the law — when the τ_i in u is the τ_i the
// plant feels. J_T is the model's (J_T(γ) in the consistent model: the controller knows it; "all
// states known", §4.3). τ_e is a disturbance the controller does not know.
//
// Two terms need a choice (RateControlOptions, kept in the experiment's TOML):
//  * γ̈ in τ_i (eq. 5, first term). The rates are an algebraic output of the law, so γ̈ is not a
//    state. kNeglect: γ̈ = 0 in the controller and in the plant. kPrevious: over step k, γ̈ is held
//    at the finite difference of the previous step's rates, (γ̇⁽⁴⁾_{k−1} − γ̇⁽¹⁾_{k−1}) / Δt (stage
//    4 at t_k minus stage 1 at t_{k−1}), zero over the first step; the same value is used by the
//    controller and the plant (so the closed loop is unaffected by it, only momentum is). It feeds
//    back through τ_i with a loop gain ~ I_cg ‖F⁺G‖ / (I_wh Ω Δt): unstable at small Δt (rates
//    of 1e4 rad/s at Δt = 1e-3 s); the experiment refuses it below Δt = 0.05 s
//    (docs/spacecraft.md#gimbal-acceleration). Exact γ̈: a servo mode.
//  * τ_i depends on γ̇ itself (eq. 5): the controller is implicit in γ̇. kPrevious: the controller's
//    τ_i uses the rates of the previous law evaluation (previous RK4 stage; before the first
//    step, the rates computed with γ̇ = 0 in τ_i); the plant's τ_i uses the rates the law returns.
//    kFixedPoint: at every stage, iterate γ̇ ← law(u(τ_i(γ̇))) tau_i_iterations times starting from
//    the previous stage's rates (the map contracts by ~(I_cg + |I_ch − I_cf|)‖ω‖/(I_wh Ω σ3), ~1e-3
//    in the paper's runs). With converged iterations the controller's and the plant's τ_i agree
//    and the identity J_T ω̇ = −K_P J_T (ω − ω^e) holds exactly for torque-exact laws.
//
// The steering law is evaluated at every RK4 stage (at the stage's time, γ and ω); stage 1 of step
// k gives the rates, condition number and torque recorded at t_k. k = 0…steps: the final state is
// evaluated too. The 4-CMG loop allocates nothing apart from the recorded series (reserved ahead).
//
//   cmglab::SpacecraftModel<4> m(cmglab::MakePyramid(4, cmglab::kDefaultSkew), {});
//   auto law = cmglab::MakeSteeringLaw<4>(o);
//   cmglab::SpacecraftRunOptions ro;                 // Δt = 0.1 s, 200 s, τ_i and γ̈ "previous"
//   auto r = cmglab::RunRateControl<4>(*law, m, gamma0, omega0, ro);
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "cmglab/dynamics/gimbal_servo.hpp"
#include "cmglab/dynamics/spacecraft.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {

enum class GammaDdotMode { kNeglect, kPrevious };
// When the controller (eq. 25) and the steering law are evaluated in a servo mode:
// kContinuous   at every RK4 stage of every substep (a continuous-time controller);
// kZeroOrderHold once per step at t_k = k Δt (a flight computer's control sample), the rate
//               command held over [t_k, t_k + Δt) (zero-order hold;
//               docs/spacecraft.md#gimbal-servo).
enum class ControlSampling { kContinuous, kZeroOrderHold };
std::string ToString(ControlSampling m);                        // "continuous" | "zero_order_hold"
ControlSampling ControlSamplingFromString(std::string_view s);  // throws std::invalid_argument
enum class TauIMode { kPrevious, kFixedPoint };
std::string ToString(GammaDdotMode m);  // "neglect" | "previous"
std::string ToString(TauIMode m);       // "previous" | "fixed_point"
// Throw std::invalid_argument naming the unknown string.
GammaDdotMode GammaDdotModeFromString(std::string_view s);
TauIMode TauIModeFromString(std::string_view s);

struct RateControlOptions {
  double K_P = 0.2;  // Table 1
  // ω^e(t) (§4.3; rad/s): the paper's 0.1 sin((0.1, 0.2, 0.3) t) by default. Three channels.
  TorqueProfile reference =
      TorqueProfile::Sinusoids(Vec3(0.1, 0.1, 0.1), Vec3(0.1, 0.2, 0.3), Vec3::Zero());
  // Default: one law evaluation per RK4 stage (the rates of the previous stage in τ_i).
  TauIMode tau_i = TauIMode::kPrevious;
  int tau_i_iterations = 3;  // law evaluations per stage for kFixedPoint (≥ 1)
  GammaDdotMode gamma_ddot = GammaDdotMode::kPrevious;
  // K_P ≥ 0, reference with three channels, tau_i_iterations in [1, 100].
  bool IsValid(std::string* error) const;
};

// ω(t) of the ideal closed loop ω̇ = −K_P (ω − ω^e(t)), ω(0) = ω0: what eq. (25) gives, whatever
// the law, when the torque is met exactly and τ_e = 0 (docs/spacecraft.md). Closed form, per axis,
// with k = K_P, as the superposition over the reference's constant c and sinusoids a sin(bt + φ):
// clang-format off
//   ω(t) = e^{−kt} (ω0 − p(0)) + p(t),
//   p(t) = c + Σ a k (k sin(bt + φ) − b cos(bt + φ)) / (k² + b²)     (c only for k > 0; a term with
//                                                                    k² + b² = 0 contributes 0)
// clang-format on
// Throws std::invalid_argument for a reference with a table (no closed form here).
Vec3 IdealClosedLoopRate(const RateControlOptions& control, const Vec3& omega0, double t);
// max over k and axes i of |omega[3k + i] − IdealClosedLoopRate(t[k])_i| (omega: 3 per row, as
// SpacecraftSeries); 0 for no row.
double MaxIdealDeviation(const RateControlOptions& control, const Vec3& omega0,
                         const std::vector<double>& t, const std::vector<double>& omega);

// u of eq. (25), normalised by I_wh Ω, with τ_i evaluated at rates `rate_estimate` and γ̈.
template <int N>
Vec3 RequiredTorque(const SpacecraftModel<N>& m, const SpacecraftState<N>& s, double K_P,
                    const Vec3& omega, const Vec3& omega_e, const VecN<N>& rate_estimate,
                    const VecN<N>& gamma_ddot);

// Scratch of one closed-loop evaluation, sized once.
template <int N>
struct ClosedLoopWorkspace {
  SpacecraftState<N> state;
  SteerWorkspace<N> steer;
  SteerResult<N> steer_result;
  // ω^e at the last time asked (RK4 stages 2 and 3 share a time).
  double reference_time = std::numeric_limits<double>::quiet_NaN();
  Vec3 reference = Vec3::Zero();
};

template <int N>
struct ClosedLoopEvaluation {
  Vec3 omega_dot;  // eq. (4) with the law's rates
  VecN<N> rates;   // γ̇ from the law
  Vec3 u;          // eq. (25) as given to the law (last iteration)
  Vec3 omega_e;    // ω^e(t)
  Vec3 tau_e;      // τ_e(t)
  int law_evaluations = 0;
  bool held = false;  // u was not finite: the law was not called, the rate estimate held
};

// One evaluation of the closed loop at (t, ω, γ): eq. (25) → law → γ̇ → eq. (4) → ω̇. The law's
// diagnostics (condition number, …) are in ws->steer_result; set ws->steer.diagnostics to have
// them computed. Throws what the law throws (non-finite input).
template <int N>
void EvaluateClosedLoop(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                        const RateControlOptions& o, double t, const Vec3& omega,
                        const VecN<N>& gamma, const VecN<N>& rate_estimate,
                        const VecN<N>& gamma_ddot, ClosedLoopWorkspace<N>* ws,
                        ClosedLoopEvaluation<N>* out);

struct SpacecraftRunOptions {
  double dt = 0.1;           // s, RK4 step (paper)
  double duration = 200;     // s (docs/paper.md#horizons: the paper gives none)
  double start_window = 10;  // s: max_rate_norm_start is the peak ‖γ̇‖ over [0, start_window]
  RateControlOptions control;
  // kIdeal (default): γ̇ = the law's output, the loop above (the paper). kFirstOrder / kPi: the
  // gimbal rates are plant states driven by the servo (RunServoRateControl below).
  GimbalServoOptions servo{GimbalServoMode::kIdeal};
  // Servo modes only (kIdeal needs kContinuous: std::invalid_argument otherwise).
  ControlSampling control_sampling = ControlSampling::kContinuous;
  bool record = true;  // keep the per-step series (off for timing)
};

// One row per step boundary t_k = k Δt, k = 0…steps (stage-1 values).
struct SpacecraftSeries {
  int n = 0;  // CMGs
  std::vector<double> t, condition_number, rate_norm, tracking_error, torque_error, momentum_norm;
  std::vector<double> omega, omega_e;  // 3 per row
  std::vector<double> gamma, rates;    // n per row
  size_t size() const { return t.size(); }
};

// Statistics over the rows k = 0…steps.
struct SpacecraftRunStats {
  SolveRecord solves;  // per solve of a solver law: wall time, iterations
  long steps = 0;
  long law_evaluations = 0;
  double max_condition_number = 0, mean_condition_number = 0;  // finite values only
  double max_rate_norm = 0;                                    // max ‖γ̇_k‖ (rad/s)
  double mean_rate_norm = 0;                                   // mean ‖γ̇_k‖
  double max_rate_norm_start = 0;                              // over t_k ≤ start_window
  double rms_tracking_error = 0;  // sqrt(mean ‖ω_k − ω^e(t_k)‖²)
  double max_tracking_error = 0, final_tracking_error = 0;
  // Largest |F γ̇_k − u_k| · I_wh Ω: torque asked of the law and not delivered (N m).
  double max_torque_error = 0;
  // sqrt(mean_k (|F γ̇_k − u_k|)²): the torque error in units of I_wh Ω per second (as §4.2's),
  // root mean square over the rows.
  double rms_normalised_torque_error = 0;
  // max_k | |L_k| − |L_0| | / |L_0|, L as in dynamics/spacecraft.hpp (*). Conserved only by the
  // consistent model without τ_e; the γ̈ and τ_i choices and RK4 contribute to it.
  double momentum_drift = 0;
  double initial_momentum_norm = 0;
  long fallback_steps = 0, b_indefinite_steps = 0, rate_limited_steps = 0, nonfinite_steps = 0;
  // Servo mode: RK4 substeps in which some stage's rate command was clipped by the gimbal rate
  // or acceleration limit or was not finite (held). Ideal mode: steps whose torque u was not
  // finite (the law was not called; the previous rates were held).
  long saturated_steps = 0;
  // Servo mode: the most RK4 substeps kept in one dt (fixed substeps: ServoSubsteps); 1 in
  // ideal mode.
  int substeps = 1;
  // Servo mode: RK4 substeps kept in the whole run, retried shorter by the error control, and kept
  // at the smallest substep with the error above servo.step_tolerance (dynamics/rk4_substeps.hpp);
  // the smallest kept substep (s).
  long rk4_substeps = 0, rejected_substeps = 0, unresolved_substeps = 0;
  double min_substep = 0;
  Eigen::VectorXd final_gamma;
  Vec3 final_omega = Vec3::Zero();
  double seconds = 0;  // wall time of the loop (not bit-reproducible)
};

struct SpacecraftRunResult {
  SpacecraftRunStats stats;
  SpacecraftSeries series;  // empty unless options.record
};

// Throws std::invalid_argument for invalid options or sizes. With options.servo.mode other than
// kIdeal it runs RunServoRateControl.
template <int N>
SpacecraftRunResult RunRateControl(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                                   const VecN<N>& gamma0, const Vec3& omega0,
                                   const SpacecraftRunOptions& options);

// The closed loop with the gimbal rates as plant states (cmglab/dynamics/gimbal_servo.hpp),
// state x = (ω, γ, γ̇[, ξ]), integrated by classical RK4 in substeps (fixed or error-controlled,
// dynamics/rk4_substeps.hpp). kContinuous: the controller and the law are evaluated at every
// stage on the stage's state, so the command is a function of (t, x). kZeroOrderHold: they are
// evaluated once per step at (t_k, x_k) and the command is held over the step, so between samples
// the plant's right-hand side is smooth in x (the clip acts on a constant). Controller eq. (25)
// with τ_i(γ̇, γ̈ = 0): γ̇ is the measured rate state (explicit: no fixed point, no finite
// difference); the γ̈ term of τ_i is left out of the controller (it would make u depend on the
// command being computed) and is exact in the plant. γ̇(0) = the law's command at t = 0 (three
// fixed-point evaluations): the servo starts in step with the law. Rows and statistics at t_k = k
// dt as above; rates and rate_norm are the plant's γ̇. Needs InertiaModel::kConsistent
// (std::invalid_argument otherwise: with the constant J_T momentum is not conserved).
template <int N>
SpacecraftRunResult RunServoRateControl(const SteeringLaw<N>& law, const SpacecraftModel<N>& m,
                                        const VecN<N>& gamma0, const Vec3& omega0,
                                        const SpacecraftRunOptions& options);

// ---- Controller off: gimbals at prescribed angles γ(t) (with γ̇(t), γ̈(t)) -------------------

// γ(t) of a profile with one channel per gimbal (e.g. γ_i = c_i + a_i sin(ω_i t + φ_i)), with its
// exact derivatives γ̇, γ̈ (TorqueProfile::Derivatives), as RunPrescribedGimbals takes it.
template <int N>
std::function<void(double, VecN<N>*, VecN<N>*, VecN<N>*)> GimbalMotion(TorqueProfile angles) {
  return [angles = std::move(angles)](double t, VecN<N>* gamma, VecN<N>* rates, VecN<N>* accel) {
    const int n = angles.channels();
    gamma->resize(n);
    rates->resize(n);
    accel->resize(n);
    angles.Evaluate(t, gamma->data());
    angles.Derivatives(t, rates->data(), accel->data());
  };
}

struct PrescribedRunOptions {
  double dt = 0.01;
  double duration = 1000;
  long record_stride = 0;  // keep |L| every k-th step (0: none)
};

struct PrescribedRunResult {
  long steps = 0;
  double initial_momentum_norm = 0;
  double max_relative_drift = 0;    // max_k | |L_k| − |L_0| | / |L_0|
  double final_relative_drift = 0;  // (|L_end| − |L_0|) / |L_0|, signed
  Vec3 final_omega = Vec3::Zero();
  std::vector<double> t, momentum_norm;  // every record_stride-th step
};

// Integrates ω by RK4 under eq. (4) with τ_e of the model, the gimbals following motion(t) exactly
// (γ, γ̇, γ̈ at every stage time). For the conservation tests.
template <int N>
PrescribedRunResult RunPrescribedGimbals(
    const SpacecraftModel<N>& m, const Vec3& omega0,
    const std::function<void(double, VecN<N>*, VecN<N>*, VecN<N>*)>& motion,
    const PrescribedRunOptions& options);

}  // namespace cmglab
