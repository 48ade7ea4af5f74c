// Gimbal-rate servo plant (cmglab/dynamics/gimbal_servo.hpp) and the §4.3 loop in servo mode
// (RunServoRateControl):
//   - the plant derivative against Euler's equation dL/dt + ω × L = τ_e by central differences of
//     L along the state derivative (an independent check of ω̇ and γ̈), and the gimbal equation:
//     the first-order servo's motor torque, fed to the PI path's coupled solve, gives back the
//     same ω̇ and γ̈;
//   - closed loop, consistent inertia, no τ_e: |L| conserved to ≤ 1e-9 relative over 200 s for
//     every law (τ_s = 50 ms, dt = 5 ms so that 200 s per law stays fast; the 5 ms default is
//     measured by experiments/spacecraft_servo.toml), and the drift falls at RK4's order 4 as dt →
//     0;
//   - no NaN at dt = 1e-4 … 0.1 (servo mode); saturation counted; ideal mode of the plant API
//     equal to the old loop's eq. (4).
#include "cmglab/dynamics/gimbal_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"

namespace cmglab::test {
namespace {

void ReportServo(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::cout << "[ measured ] " << key << " = " << value << std::endl;
}

SpacecraftModel<4> Model(const Vec3& tau_e_constant = Vec3::Zero()) {
  SpacecraftParameters p;
  p.inertia = InertiaModel::kConsistent;
  return SpacecraftModel<4>(MakePyramid(4, kDefaultSkew), p,
                            TorqueProfile::Constant(tau_e_constant));
}

VecN<4> I1() { return VecN<4>(0, -85, 0, 95) * (std::numbers::pi / 180); }

GimbalPlantState<4> SomeState() {
  GimbalPlantState<4> x = MakeGimbalPlantState<4>(
      Vec3(0.02, -0.04, 0.03), VecN<4>(0.3, -1.2, 0.5, 1.9), VecN<4>(0.2, -0.5, 0.4, 0.1));
  x.servo_integral = VecN<4>(0.01, -0.02, 0.0, 0.03);
  return x;
}

// L at x + s dx (first order along the derivative): for the central difference of dL/dt.
Vec3 MomentumAlong(const SpacecraftModel<4>& m, const GimbalPlantState<4>& x,
                   const GimbalPlantRate<4>& dx, double step) {
  GimbalPlantState<4> y;
  AdvanceGimbalPlant(x, step, dx, &y);
  SpacecraftState<4> s;
  ComputeSpacecraftState(m, y.gamma, &s);
  return TotalAngularMomentum(m, s, y);
}

class ServoModes : public ::testing::TestWithParam<GimbalServoMode> {};

TEST_P(ServoModes, DerivativeSatisfiesEulerEquation) {
  const Vec3 tau_e(0.3, -0.2, 0.1);
  const SpacecraftModel<4> m = Model(tau_e);
  GimbalServoOptions o;
  o.mode = GetParam();
  const GimbalPlantState<4> x = SomeState();
  SpacecraftState<4> s;
  ComputeSpacecraftState(m, x.gamma, &s);
  GimbalPlantRate<4> dx;
  GimbalPlantDerivative(m, s, o, x, VecN<4>(0.5, 0.1, -0.3, 0.2), tau_e, &dx);
  const double e = 1e-5;
  const Vec3 dL = (MomentumAlong(m, x, dx, e) - MomentumAlong(m, x, dx, -e)) / (2 * e);
  const Vec3 L = TotalAngularMomentum(m, s, x);
  const Vec3 residual = dL + x.omega.cross(L) - tau_e;
  ReportServo("euler_residual_" + ToString(o.mode), residual.norm());
  EXPECT_LT(residual.norm(), 1e-7 * (1 + dL.norm()));
  EXPECT_GT(dx.rates_dot.norm(), 1.0);  // the servo really accelerates the gimbals
}

INSTANTIATE_TEST_SUITE_P(Gimbal, ServoModes,
                         ::testing::Values(GimbalServoMode::kFirstOrder, GimbalServoMode::kPi),
                         [](const auto& i) { return ToString(i.param); });

TEST(GimbalServo, FirstOrderMotorTorqueSatisfiesGimbalEquation) {
  // The first-order servo derives u = I_cg (Gᵀω̇ + γ̈) + d; the PI path solves the coupled body
  // and gimbal equations for a given u. Feeding it that u (as a pure proportional torque with a
  // command chosen to produce it) must give back the same accelerations.
  const SpacecraftModel<4> m = Model();
  const GimbalPlantState<4> x = SomeState();
  SpacecraftState<4> s;
  ComputeSpacecraftState(m, x.gamma, &s);
  GimbalServoOptions fo;
  GimbalPlantRate<4> a;
  GimbalPlantDerivative(m, s, fo, x, VecN<4>(0.5, 0.1, -0.3, 0.2), Vec3::Zero(), &a);
  GimbalServoOptions pi = fo;
  pi.mode = GimbalServoMode::kPi;
  pi.integral_gain = 0;
  GimbalPlantState<4> y = x;
  y.servo_integral.setZero();
  // u = I_cg (c − γ̇)/τ  ⇒  c = γ̇ + τ u / I_cg.
  const VecN<4> c = x.rates + fo.time_constant * a.motor_torque / m.params.I_cg;
  GimbalPlantRate<4> b;
  GimbalPlantDerivative(m, s, pi, y, c, Vec3::Zero(), &b);
  EXPECT_LT((a.omega_dot - b.omega_dot).norm(), 1e-12 * a.omega_dot.norm() + 1e-15);
  EXPECT_LT((a.rates_dot - b.rates_dot).norm(), 1e-9 * a.rates_dot.norm());
}

TEST(GimbalServo, IdealModeIsTheOldLoopsEquationFour) {
  const SpacecraftModel<4> m = Model();
  const GimbalPlantState<4> x = SomeState();
  SpacecraftState<4> s;
  ComputeSpacecraftState(m, x.gamma, &s);
  GimbalServoOptions o;
  o.mode = GimbalServoMode::kIdeal;
  const VecN<4> c(0.5, 0.1, -0.3, 0.2);
  GimbalPlantRate<4> dx;
  GimbalPlantDerivative(m, s, o, x, c, Vec3::Zero(), &dx);
  const Vec3 ref = AngularAcceleration(m, s, x.omega, c, VecN<4>(VecN<4>::Zero()), Vec3(0, 0, 0));
  EXPECT_EQ(dx.omega_dot, ref);
  EXPECT_EQ(dx.gamma_dot, c);
  EXPECT_TRUE(dx.rates_dot.isZero(0));
}

TEST(GimbalServo, NonFiniteAndLargeCommandsAreHeldClippedAndCounted) {
  const SpacecraftModel<4> m = Model();
  const GimbalPlantState<4> x = SomeState();
  SpacecraftState<4> s;
  ComputeSpacecraftState(m, x.gamma, &s);
  GimbalServoOptions o;
  o.rate_limit = 1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GimbalPlantRate<4> dx;
  GimbalPlantDerivative(m, s, o, x, VecN<4>(nan, 1e300, -5, 0.1), Vec3::Zero(), &dx);
  EXPECT_EQ(dx.saturated, 3);
  EXPECT_EQ(dx.command, VecN<4>(x.rates[0], 1.0, -1.0, 0.1));
  EXPECT_TRUE(dx.omega_dot.allFinite() && dx.rates_dot.allFinite());
  EXPECT_EQ(dx.rates_dot[0], 0.0);  // held
}

// ---- closed loop -----------------------------------------------------------------------

struct LoopSetting {
  double tau = 0.05;      // s, servo time constant
  double ratio = 0.5;     // max_step_ratio
  double rate_limit = 0;  // rad/s
  double tolerance = 0;   // step_tolerance (0: fixed substeps)
  GimbalServoMode mode = GimbalServoMode::kFirstOrder;
  GammaDdotMode gamma_ddot = GammaDdotMode::kPrevious;  // ideal mode only
  VecN<4> gamma0 = I1();
};

SpacecraftRunStats RunLoop(const LawOptions& lo, double dt, double duration,
                           const LoopSetting& ls) {
  const SpacecraftModel<4> m = Model();
  const auto law = MakeSteeringLaw<4>(lo);
  SpacecraftRunOptions o;
  o.dt = dt;
  o.duration = duration;
  o.record = false;
  o.servo.mode = ls.mode;
  o.servo.time_constant = ls.tau;
  o.servo.max_step_ratio = ls.ratio;
  o.servo.rate_limit = ls.rate_limit;
  o.servo.step_tolerance = ls.tolerance;
  o.control.gamma_ddot = ls.gamma_ddot;
  return RunRateControl<4>(*law, m, ls.gamma0, Vec3(0.01, 0.05, -0.01), o).stats;
}

// Fixed substeps (no error control), first-order servo.
SpacecraftRunStats RunLoop(const LawOptions& lo, double dt, double duration, double tau,
                           double ratio = 0.5, double rate_limit = 0) {
  LoopSetting ls;
  ls.tau = tau;
  ls.ratio = ratio;
  ls.rate_limit = rate_limit;
  return RunLoop(lo, dt, duration, ls);
}

LawOptions Law(const std::string& law, IndexId index = IndexId::kV3, double rho = 1.0) {
  LawOptions o;
  o.law = law;
  o.index = index;
  o.rho = rho;
  return o;
}

std::vector<std::pair<std::string, LawOptions>> EveryLaw() {
  std::vector<std::pair<std::string, LawOptions>> v = {{"pinv", Law("pinv")}};
  // ρ as chosen by the ρ sweep of experiments/spacecraft_control.toml (results/…/rho_sweep.csv).
  const double rho[7] = {0.01, 0.1, 0.1, 0.003, 0.003, 0.3, 0.1};
  for (int k = 0; k < 7; ++k) {
    const IndexId id = static_cast<IndexId>(k);
    v.push_back({"lee-" + ToString(id), Law("lee", id, rho[k])});
  }
  for (const char* l : {"sr", "gsr", "sda", "lg"}) v.push_back({l, Law(l)});
  return v;
}

TEST(ServoLoop, MomentumConservedOver200sForEveryLaw) {
  // τ_s = 50 ms, dt = 5 ms (one RK4 substep per dt): 40000 steps per law (~1 s per law).
  for (const auto& [name, lo] : EveryLaw()) {
    const SpacecraftRunStats st = RunLoop(lo, 0.005, 200, 0.05);
    ReportServo("momentum_drift_200s_" + name, st.momentum_drift);
    EXPECT_LE(st.momentum_drift, 1e-9) << name;
    EXPECT_GT(st.max_rate_norm, 0.05) << name;  // the gimbals did move
    EXPECT_EQ(st.substeps, 1) << name;
  }
}

// The committed experiment's servo and limit (experiments/spacecraft_servo.toml: τ_s = 5 ms,
// dt = 0.1 s, 2 rad/s per gimbal) with a continuous controller (control_sampling = "continuous";
// the experiment samples it, tests/spacecraft_sampled_servo_test.cpp), from I2 through the first
// singular pass (t ≈ 73.5 s). These laws ask for rates far beyond the limit there; the command is
// clipped (counted) and switches sign as the state crosses the singular surface. Fixed substeps of
// 2.5 ms do not resolve those switches (drift 1.9e-4 for pinv); the error-controlled substeps do.
TEST(ServoLoop, ExperimentSettingConservesMomentumThroughSingularPasses) {
  LoopSetting ls;
  ls.tau = 0.005;
  ls.rate_limit = 2.0;
  ls.gamma0 = VecN<4>(10, 55, 45, -10) * (std::numbers::pi / 180);
  const std::pair<std::string, LawOptions> laws[] = {{"pinv", Law("pinv")},
                                                     {"lee-V4", Law("lee", IndexId::kV4, 0.001)}};
  for (const auto& [name, lo] : laws) {
    ls.tolerance = GimbalServoOptions{}.step_tolerance;
    const SpacecraftRunStats st = RunLoop(lo, 0.1, 75, ls);
    ReportServo("adaptive_drift_I2_" + name, st.momentum_drift);
    ReportServo("adaptive_substeps_I2_" + name, st.rk4_substeps);
    EXPECT_LE(st.momentum_drift, 1e-9) << name;
    EXPECT_GT(st.saturated_steps, 0) << name;  // the limit was hit and counted
    EXPECT_LE(st.max_rate_norm, 4.0 + 1e-9) << name;
    if (name == "pinv") {
      ls.tolerance = 0;  // the old fixed substeps
      const SpacecraftRunStats fixed = RunLoop(lo, 0.1, 75, ls);
      ReportServo("fixed_drift_I2_pinv", fixed.momentum_drift);
      EXPECT_GT(fixed.momentum_drift, 1e-6);
      EXPECT_EQ(fixed.substeps, 40);
    }
  }
}

// Least-squares slope of log drift against log dt for lee-V3 from I1 over 20 s, τ_s = 50 ms, one
// fixed RK4 substep per dt = 50, 25, 12.5, 6.25 ms.
double DriftOrder(GimbalServoMode mode) {
  std::vector<double> x, y;
  for (double dt : {0.05, 0.025, 0.0125, 0.00625}) {
    LoopSetting ls;
    ls.ratio = 1.0;
    ls.mode = mode;
    const double d = RunLoop(Law("lee", IndexId::kV3, 0.1), dt, 20, ls).momentum_drift;
    ReportServo("drift_" + ToString(mode) + "_dt_" + std::to_string(dt), d);
    EXPECT_GT(d, 1e-14) << "drift at the rounding floor: the slope would be meaningless";
    x.push_back(std::log(dt));
    y.push_back(std::log(d));
  }
  const double n = x.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  ReportServo("drift_order_" + ToString(mode), slope);
  return slope;
}

TEST(ServoLoop, MomentumDriftConvergesAtRk4Order) {
  const double slope = DriftOrder(GimbalServoMode::kFirstOrder);
  EXPECT_GT(slope, 3.5);
  EXPECT_LT(slope, 5.0);
}

// The PI servo (motor torque as output, body and gimbal equations solved together) in the closed
// loop: conserved to 1e-9 over 200 s (pinv, lee-V1, lee-V3, gsr; error-controlled substeps: with
// one fixed 5 ms substep its start transient leaves 1.9e-9), with the drift at RK4's order.
TEST(ServoLoop, PiServoConservesMomentumOver200s) {
  for (const auto& [name, lo] : EveryLaw()) {
    if (name != "pinv" && name != "lee-V1" && name != "lee-V3" && name != "gsr") continue;
    LoopSetting ls;
    ls.mode = GimbalServoMode::kPi;
    ls.tolerance = GimbalServoOptions{}.step_tolerance;  // error-controlled substeps
    const SpacecraftRunStats st = RunLoop(lo, 0.005, 200, ls);
    ReportServo("pi_momentum_drift_200s_" + name, st.momentum_drift);
    EXPECT_LE(st.momentum_drift, 1e-9) << name;
    EXPECT_GT(st.max_rate_norm, 0.05) << name;  // the gimbals did move
    EXPECT_EQ(st.saturated_steps, 0) << name;
  }
}

TEST(ServoLoop, PiServoDriftConvergesAtRk4Order) {
  const double slope = DriftOrder(GimbalServoMode::kPi);
  EXPECT_GT(slope, 3.5);
  EXPECT_LT(slope, 5.0);
}

TEST(ServoLoop, NoNaNFromDt1e4To0p1InEveryMode) {
  // The default τ_s = 5 ms, error-controlled substeps; ideal mode with either γ̈ treatment
  // ("previous" only where the experiment accepts it, dt ≥ 0.05 s).
  // lee-V1 (the law whose rates the issue saw blow up) and pinv.
  struct Mode {
    GimbalServoMode servo;
    GammaDdotMode gamma_ddot;
  };
  const Mode modes[] = {{GimbalServoMode::kIdeal, GammaDdotMode::kPrevious},
                        {GimbalServoMode::kIdeal, GammaDdotMode::kNeglect},
                        {GimbalServoMode::kFirstOrder, GammaDdotMode::kPrevious},
                        {GimbalServoMode::kPi, GammaDdotMode::kPrevious}};
  for (const Mode& mode : modes) {
    for (double dt : {1e-4, 1e-3, 1e-2, 0.1}) {
      // Ideal "previous" diverges below dt = 0.05 s (the experiment refuses it there).
      if (mode.servo == GimbalServoMode::kIdeal && mode.gamma_ddot == GammaDdotMode::kPrevious &&
          dt < 0.05)
        continue;
      for (const auto& lo : {Law("lee", IndexId::kV1, 1.0), Law("pinv")}) {
        LoopSetting ls;
        ls.tau = 0.005;
        ls.tolerance = 1e-12;
        ls.mode = mode.servo;
        ls.gamma_ddot = mode.gamma_ddot;
        const std::string what = ToString(mode.servo) + "/" + ToString(mode.gamma_ddot) + " " +
                                 lo.law + " dt " + std::to_string(dt);
        SpacecraftRunStats st;
        try {
          st = RunLoop(lo, dt, std::min(std::max(200 * dt, 2.0), 20.0), ls);
        } catch (const std::exception& e) {
          FAIL() << what << ": " << e.what();
        }
        EXPECT_TRUE(std::isfinite(st.momentum_drift) && st.final_omega.allFinite() &&
                    st.final_gamma.allFinite() && std::isfinite(st.max_rate_norm))
            << what;
        ReportServo("momentum_drift_" + what, st.momentum_drift);
      }
    }
  }
}

TEST(ServoLoop, BlowingUpCommandIsSaturatedAndCounted) {
  // ρ = 1e4: lee's null motion asks for rates far beyond any gimbal; the servo's 1 rad/s limit
  // clips every component, counts the substeps, and momentum is still conserved.
  const SpacecraftRunStats st = RunLoop(Law("lee", IndexId::kV1, 1e4), 0.025, 20, 0.05, 0.5, 1.0);
  ReportServo("saturated_steps", st.saturated_steps);
  EXPECT_GT(st.saturated_steps, 0);
  EXPECT_LE(st.max_rate_norm, 2.0 + 1e-9);  // √4 × 1 rad/s
  EXPECT_TRUE(st.final_omega.allFinite() && std::isfinite(st.momentum_drift));
  // The clipped command switches within steps: RK4 loses its order there (drift reported only).
  ReportServo("saturated_momentum_drift", st.momentum_drift);
  const SpacecraftRunStats smooth =
      RunLoop(Law("lee", IndexId::kV1, 0.01), 0.025, 20, 0.05, 0.5, 1.0);
  EXPECT_EQ(smooth.saturated_steps, 0);
}

TEST(ServoLoop, RejectsPaperInertiaAndBadOptions) {
  SpacecraftParameters p;  // kPaper
  const SpacecraftModel<4> m(MakePyramid(4, kDefaultSkew), p);
  const auto law = MakeSteeringLaw<4>(Law("pinv"));
  SpacecraftRunOptions o;
  o.servo.mode = GimbalServoMode::kFirstOrder;
  EXPECT_THROW(RunRateControl<4>(*law, m, I1(), Vec3::Zero(), o), std::invalid_argument);
  GimbalServoOptions bad;
  bad.time_constant = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("servo_time_constant"), std::string::npos);
  EXPECT_THROW(GimbalServoModeFromString("second_order"), std::invalid_argument);
  EXPECT_EQ(ServoSubsteps(GimbalServoOptions{}, 0.1), 40);
  EXPECT_EQ(ServoSubsteps(GimbalServoOptions{}, 0.001), 1);
}

}  // namespace
}  // namespace cmglab::test
