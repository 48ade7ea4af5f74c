// TorqueProfile (lib/include/cmglab/sim/torque_profile.hpp): values, derivatives, integrals and
// bounds worked out by hand at chosen times, the evaluation order the five former sinusoid types
// relied on, and the errors of the builders.
#include "cmglab/sim/torque_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cmglab::test {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(TorqueProfile, DefaultIsThreeZeroChannels) {
  const TorqueProfile p;
  EXPECT_EQ(p.channels(), 3);
  EXPECT_TRUE(p.IsZero());
  EXPECT_EQ(p(1.7), Vec3::Zero());
}

TEST(TorqueProfile, PaperTorqueAtHandPickedTimes) {
  const TorqueProfile u = TorqueProfile::Paper();
  // t = 0: (sin 1, sin(−1), sin 0).
  EXPECT_EQ(u(0.0), Vec3(std::sin(1.0), -std::sin(1.0), 0.0));
  // t = π/2 − 1 makes the first argument π/2: u_1 = 1 exactly.
  EXPECT_DOUBLE_EQ(u(kPi / 2 - 1)[0], 1.0);
  // u_3 = sin(√3 t): zero at t = π/√3, one at t = π/(2√3).
  EXPECT_NEAR(u(kPi / std::sqrt(3.0))[2], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(u(kPi / (2 * std::sqrt(3.0)))[2], 1.0);
  EXPECT_FALSE(u.IsZero());
}

TEST(TorqueProfile, ConstantPlusSumOfSinusoidsPerChannel) {
  TorqueProfile p = TorqueProfile::Constant(Vec3(1, -2, 0.5));
  p.AddSinusoid(0, 2, kPi, 0).AddSinusoid(0, 3, kPi / 2, 0).AddSinusoid(2, 4, 1, kPi / 2);
  // t = 1/2: channel 0 = 1 + 2 sin(π/2) + 3 sin(π/4) = 3 + 3/√2; channel 1 = −2;
  // channel 2 = 0.5 + 4 cos(1/2).
  const Vec3 v = p(0.5);
  EXPECT_DOUBLE_EQ(v[0], 3 + 3 / std::sqrt(2.0));
  EXPECT_EQ(v[1], -2.0);
  EXPECT_DOUBLE_EQ(v[2], 0.5 + 4 * std::cos(0.5));
  double bound[3] = {0, 0, 0};
  p.AccumulateBound(bound);
  EXPECT_EQ(bound[0], 1 + 2 + 3);
  EXPECT_EQ(bound[1], 2);
  EXPECT_EQ(bound[2], 0.5 + 4);
}

// The arithmetic the replaced types did, bit for bit: a·sin(ω t + φ) alone, c + a·sin(…), and
// 0 + term 1 + term 2 (the Monte Carlo profile).
TEST(TorqueProfile, EvaluationOrderIsTheDocumentedOne) {
  const double a = 0.37, w = 1.3, phi = -0.4, t = 2.9;
  const TorqueProfile one =
      TorqueProfile::Sinusoids(Vec3(a, a, a), Vec3(w, w, w), Vec3(phi, phi, phi));
  EXPECT_EQ(one(t)[1], a * std::sin(w * t + phi));
  const TorqueProfile cps = TorqueProfile::ConstantPlusSinusoids(
      Vec3(0.1, 0.2, 0.3), Vec3(a, 0, a), Vec3(w, w, w), Vec3(phi, phi, phi));
  EXPECT_EQ(cps(t)[0], 0.1 + a * std::sin(w * t + phi));
  EXPECT_EQ(cps(t)[1], 0.2);  // zero amplitude: no term
  EXPECT_EQ(cps.sinusoids(1).size(), 0u);
  TorqueProfile mc = TorqueProfile::Constant(Vec3::Zero());
  mc.AddSinusoid(2, 0.6, 2.1, 0.3).AddSinusoid(2, 0.25, 0.7, -1.1);
  double expect = 0;
  expect += 0.6 * std::sin(2.1 * t + 0.3);
  expect += 0.25 * std::sin(0.7 * t + -1.1);
  EXPECT_EQ(mc(t)[2], expect);
}

TEST(TorqueProfile, LinearAndHeldTables) {
  Eigen::MatrixXd v(3, 2);
  v << 0, 10,  //
      2, 10,   //
      2, -10;
  TorqueProfile lin(2), hold(2);
  lin.SetTable({1, 2, 4}, v, TorqueProfile::Interpolation::kLinear);
  hold.SetTable({1, 2, 4}, v, TorqueProfile::Interpolation::kHold);
  double x[2];
  lin.Evaluate(0.0, x);  // before the first row: held at row 0
  EXPECT_EQ(x[0], 0);
  EXPECT_EQ(x[1], 10);
  lin.Evaluate(1.5, x);
  EXPECT_EQ(x[0], 1);
  EXPECT_EQ(x[1], 10);
  lin.Evaluate(3.0, x);
  EXPECT_EQ(x[0], 2);
  EXPECT_EQ(x[1], 0);
  lin.Evaluate(9.0, x);  // after the last row: held at the last
  EXPECT_EQ(x[1], -10);
  hold.Evaluate(1.5, x);
  EXPECT_EQ(x[0], 0);
  hold.Evaluate(3.999, x);
  EXPECT_EQ(x[1], 10);
  hold.Evaluate(4.0, x);
  EXPECT_EQ(x[1], -10);
  // Slopes: channel 0 is 2 per s on (1, 2), channel 1 is −10 per s on (2, 4).
  double r[2], acc[2];
  lin.Derivatives(1.5, r, acc);
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r[1], 0);
  EXPECT_EQ(acc[0], 0);
  lin.Derivatives(3.0, r, acc);
  EXPECT_EQ(r[1], -10);
  hold.Derivatives(1.5, r, acc);
  EXPECT_EQ(r[0], 0);
  // ∫₀⁵ of channel 0, linear: 0 on [0, 1], 1 on [1, 2] (ramp 0 → 2), 2·3 on [2, 5] → 7.
  // Held: 0 on [0, 2], 2·3 → 6. Channel 1 linear: 10·2 + 0 on [2, 4] (10 → −10) − 10 → 10.
  double in[2] = {0, 0};
  lin.AccumulateIntegral(5.0, in);
  EXPECT_DOUBLE_EQ(in[0], 7);
  EXPECT_DOUBLE_EQ(in[1], 10);
  double ih[2] = {0, 0};
  hold.AccumulateIntegral(5.0, ih);
  EXPECT_DOUBLE_EQ(ih[0], 6);
  EXPECT_DOUBLE_EQ(ih[1], 10 * 4 - 10 * 1);
  double b[2] = {0, 0};
  lin.AccumulateBound(b);
  EXPECT_EQ(b[0], 2);
  EXPECT_EQ(b[1], 10);
}

TEST(TorqueProfile, DerivativesAndIntegralOfSinusoids) {
  TorqueProfile p = TorqueProfile::Constant(Eigen::VectorXd::Constant(1, 5.0));
  p.AddSinusoid(0, 2, 3, 0.5);
  const double t = 0.7, x = 3 * t + 0.5;
  double r, a;
  p.Derivatives(t, &r, &a);
  EXPECT_DOUBLE_EQ(r, 2 * 3 * std::cos(x));
  EXPECT_DOUBLE_EQ(a, -2 * 9 * std::sin(x));
  double in = 1;  // accumulates onto what is there
  p.AccumulateIntegral(t, &in);
  EXPECT_DOUBLE_EQ(in, 1 + 5 * t + 2.0 / 3 * (std::cos(0.5) - std::cos(x)));
  // ω = 0: a sin φ is a constant, its integral a t sin φ.
  TorqueProfile z(1);
  z.AddSinusoid(0, 2, 0, kPi / 6);
  double iz = 0;
  z.AccumulateIntegral(3, &iz);
  EXPECT_DOUBLE_EQ(iz, 3.0);
}

TEST(TorqueProfile, BuildersRejectBadInput) {
  EXPECT_THROW(TorqueProfile(0), std::invalid_argument);
  TorqueProfile p;
  EXPECT_THROW(p.AddSinusoid(3, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(p.AddSinusoid(0, std::nan(""), 1, 0), std::invalid_argument);
  EXPECT_THROW(p.SetConstant(-1, 0), std::invalid_argument);
  EXPECT_THROW(p.SetConstant(0, INFINITY), std::invalid_argument);
  EXPECT_THROW(p.SetTable({0, 0}, Eigen::MatrixXd::Zero(2, 3), TorqueProfile::Interpolation::kHold),
               std::invalid_argument);
  EXPECT_THROW(p.SetTable({0, 1}, Eigen::MatrixXd::Zero(2, 2), TorqueProfile::Interpolation::kHold),
               std::invalid_argument);
  EXPECT_THROW(p.SetTable({}, Eigen::MatrixXd::Zero(0, 3), TorqueProfile::Interpolation::kHold),
               std::invalid_argument);
  EXPECT_THROW(TorqueProfile::Sinusoids(Vec3::Zero(), Eigen::Vector2d::Zero(), Vec3::Zero()),
               std::invalid_argument);
  EXPECT_THROW(TorqueProfile(4)(0.0), std::logic_error);  // a Vec3 of a 4-channel profile
}

// Sequence (the recurrence of the fixed-step loops) against Evaluate at t_k = k·dt: within the
// bound of the header at every step, exact at the anchors, and after a jump in k; constants and
// tables as Evaluate adds them.
TEST(TorqueProfileSequence, RecurrenceStaysWithinItsDriftBoundOfEvaluate) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  TorqueProfile p = TorqueProfile::Constant(Vec3(0.1, 0, 0));
  p.AddSinusoid(0, 0.6, 3.0, 2.5).AddSinusoid(0, 0.2, 1.0, -1.0);
  p.AddSinusoid(1, 0.5, 2.2, 0.3).AddSinusoid(1, 0.4, 50.0, -3.0);  // ω dt = 0.05 per step
  p.AddSinusoid(2, 1.0, std::sqrt(3.0), 0.0).AddSinusoid(2, 0.3, 1.7, 3.1);
  const double dt = 1e-3;
  TorqueProfile::Sequence seq(p, dt);
  double worst = 0;  // |Sequence − Evaluate| / (ε Σ|a|)
  for (long k = 0; k <= 20000; ++k) {
    double a[3], b[3];
    seq.Evaluate(k, a);
    p.Evaluate(k * dt, b);
    for (int c = 0; c < 3; ++c) {
      double amplitude = 0, angle = 0;
      for (const auto& s : p.sinusoids(c)) {
        amplitude += std::abs(s.amplitude);
        angle = std::max(angle, std::abs(s.frequency * (k * dt) + s.phase));
      }
      const double bound =
          kEps * amplitude * (4 * TorqueProfile::Sequence::kAnchorEvery + 2 * angle);
      ASSERT_LE(std::abs(a[c] - b[c]), bound) << "step " << k << " channel " << c;
      if (k % TorqueProfile::Sequence::kAnchorEvery == 0) {
        ASSERT_EQ(a[c], b[c]) << "anchor " << k;
      }
      worst = std::max(worst, std::abs(a[c] - b[c]) / (kEps * amplitude));
    }
  }
  std::printf("Sequence vs Evaluate over 20000 steps: worst %.1f eps * sum|a|\n", worst);
  double a[3], b[3];
  seq.Evaluate(777, a);  // not the next step: re-anchored, exact
  p.Evaluate(777 * dt, b);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]);
  TorqueProfile table = TorqueProfile::Constant(Vec3(1, 2, 3));
  table.SetTable({0.0, 1.0}, Eigen::MatrixXd::Ones(2, 3), TorqueProfile::Interpolation::kLinear);
  TorqueProfile::Sequence seq_table(table, 0.25);
  for (long k = 0; k < 8; ++k) {
    seq_table.Evaluate(k, a);
    table.Evaluate(k * 0.25, b);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]);
  }
  EXPECT_THROW(TorqueProfile::Sequence(p, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace cmglab::test
