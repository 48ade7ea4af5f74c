// The §4.3 loop in servo mode with a sampled controller (ControlSampling::kZeroOrderHold,
// cmglab/sim/spacecraft_simulation.hpp): eq. (25) and the law once per dt, the rate command held
// over the step, as experiments/spacecraft_servo.toml runs it:
//   - the committed setting (first-order servo τ_s = 5 ms, 2 rad/s per gimbal, dt = 0.1 s, error
//     control 1e-12) from I2 over 200 s: pinv and lg, whose rates blow up at I2's singular passes,
//     conserve |L| to ≤ 1e-9 with the clipped commands counted and no unresolved substep;
//   - the drift falls at RK4's order 4 as the fixed substep shrinks at a fixed control step (the
//     sampled controller is the same discrete system at every substep, so only the plant's
//     integration error changes);
//   - as dt → 0 the sampled loop approaches the continuous one at order 1 (a zero-order hold);
//   - one law evaluation per step; the ideal loop refuses a held command.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"

namespace cmglab::test {
namespace {

void ReportSampled(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::cout << "[ measured ] " << key << " = " << value << std::endl;
}

constexpr double kDeg = std::numbers::pi / 180;

SpacecraftModel<4> SampledModel() {
  SpacecraftParameters p;
  p.inertia = InertiaModel::kConsistent;
  return SpacecraftModel<4>(MakePyramid(4, kDefaultSkew), p);
}

VecN<4> I2() { return VecN<4>(10, 55, 45, -10) * kDeg; }

LawOptions SampledLaw(const std::string& name) {
  LawOptions o;
  o.law = name;
  return o;
}

// experiments/spacecraft_servo.toml's [spacecraft] and [simulation] (dt = 0.1 s).
SpacecraftRunOptions Committed(double duration) {
  SpacecraftRunOptions o;
  o.duration = duration;
  o.record = false;
  o.servo.mode = GimbalServoMode::kFirstOrder;
  o.servo.time_constant = 0.005;
  o.servo.rate_limit = 2.0;
  o.servo.max_step_ratio = 0.5;
  o.servo.step_tolerance = 1e-12;
  o.control_sampling = ControlSampling::kZeroOrderHold;
  return o;
}

SpacecraftRunStats RunLoop(const std::string& law, const VecN<4>& gamma0,
                           const SpacecraftRunOptions& o) {
  const auto l = MakeSteeringLaw<4>(SampledLaw(law));
  return RunRateControl<4>(*l, SampledModel(), gamma0, Vec3(0.01, 0.05, -0.01), o).stats;
}

TEST(SampledServo, CommittedSettingConservesMomentumFromI2WithTheClipCounted) {
  for (const char* law : {"pinv", "lg"}) {
    const SpacecraftRunStats st = RunLoop(law, I2(), Committed(200));
    ReportSampled(std::string("zoh_drift_I2_") + law, st.momentum_drift);
    ReportSampled(std::string("zoh_substeps_I2_") + law, st.rk4_substeps);
    EXPECT_LE(st.momentum_drift, 1e-9) << law;
    EXPECT_GT(st.saturated_steps, 0) << law << ": the 2 rad/s limit was hit and counted";
    EXPECT_EQ(st.unresolved_substeps, 0) << law << ": smooth between samples";
    EXPECT_LE(st.max_rate_norm, 4.0 + 1e-9) << law;  // √4 × 2 rad/s
    EXPECT_TRUE(st.final_omega.allFinite() && st.final_gamma.allFinite()) << law;
    // One controller + law evaluation per row, plus the three that start the servo at t = 0.
    EXPECT_EQ(st.law_evaluations, st.steps + 1 + 3) << law;
  }
}

// Fixed substeps h = r τ_s, r = 1/2 … 1/16, dt = 0.1 s, pinv from I2 over 80 s (through the
// first saturated singular pass). Least-squares slope of log drift against log h.
TEST(SampledServo, DriftFallsAtRk4OrderAsTheSubstepShrinks) {
  std::vector<double> x, y;
  std::vector<Vec3> final_omega;
  for (double r : {0.5, 0.25, 0.125, 0.0625}) {
    SpacecraftRunOptions o = Committed(80);
    o.servo.step_tolerance = 0;
    o.servo.max_step_ratio = r;
    const SpacecraftRunStats st = RunLoop("pinv", I2(), o);
    ReportSampled("zoh_fixed_drift_ratio_" + std::to_string(r), st.momentum_drift);
    EXPECT_GT(st.saturated_steps, 0) << r;
    EXPECT_GT(st.momentum_drift, 1e-14) << "drift at the rounding floor: the slope is meaningless";
    x.push_back(std::log(r));
    y.push_back(std::log(st.momentum_drift));
    final_omega.push_back(st.final_omega);
  }
  const double n = x.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  ReportSampled("zoh_drift_order", slope);
  EXPECT_GT(slope, 3.5);
  EXPECT_LT(slope, 5.0);
  // The state converges too (same sampled trajectory): successive differences of ω(80 s) fall by
  // more than 2³ per halving (2⁴ at order 4).
  for (size_t i = 0; i + 2 < final_omega.size(); ++i) {
    const double a = (final_omega[i] - final_omega[i + 1]).norm();
    const double b = (final_omega[i + 1] - final_omega[i + 2]).norm();
    ReportSampled("zoh_omega_difference_ratio_" + std::to_string(i), a / b);
    EXPECT_GT(a / b, 8.0) << i;
  }
}

// A held command is a first-order approximation of the continuous controller in the sample
// period: from I1 (lee-V3, ρ = 0.1, no clipping) the difference of ω(20 s) between the sampled
// and the continuous controller falls like dt (slope of log difference against log dt ≈ 1).
TEST(SampledServo, ApproachesTheContinuousControllerLinearlyInDt) {
  LawOptions lo = SampledLaw("lee");
  lo.index = IndexId::kV3;
  lo.rho = 0.1;
  const auto law = MakeSteeringLaw<4>(lo);
  const VecN<4> i1 = VecN<4>(0, -85, 0, 95) * kDeg;
  auto final_omega = [&](ControlSampling sampling, double dt) {
    SpacecraftRunOptions o = Committed(20);
    o.dt = dt;
    o.control_sampling = sampling;
    const SpacecraftRunStats st =
        RunRateControl<4>(*law, SampledModel(), i1, Vec3(0.01, 0.05, -0.01), o).stats;
    EXPECT_EQ(st.saturated_steps, 0);
    EXPECT_LE(st.momentum_drift, 1e-9);
    return st.final_omega;
  };
  const Vec3 continuous = final_omega(ControlSampling::kContinuous, 0.1);
  std::vector<double> e;
  for (double dt : {0.1, 0.05, 0.025}) {
    e.push_back((final_omega(ControlSampling::kZeroOrderHold, dt) - continuous).norm());
    ReportSampled("zoh_minus_continuous_dt_" + std::to_string(dt), e.back());
  }
  for (size_t i = 0; i + 1 < e.size(); ++i) {
    const double order = std::log2(e[i] / e[i + 1]);
    ReportSampled("zoh_sampling_order_" + std::to_string(i), order);
    EXPECT_GT(order, 0.8) << i;
    EXPECT_LT(order, 1.3) << i;
  }
}

TEST(SampledServo, IdealLoopRefusesAHeldCommand) {
  SpacecraftRunOptions o = Committed(1);
  o.servo.mode = GimbalServoMode::kIdeal;
  EXPECT_THROW(RunLoop("pinv", I2(), o), std::invalid_argument);
  EXPECT_EQ(ControlSamplingFromString("Zero_Order_Hold"), ControlSampling::kZeroOrderHold);
  EXPECT_EQ(ToString(ControlSampling::kContinuous), "continuous");
  EXPECT_THROW(ControlSamplingFromString("zoh"), std::invalid_argument);
}

}  // namespace
}  // namespace cmglab::test
