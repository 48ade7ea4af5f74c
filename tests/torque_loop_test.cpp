// The fixed-step loop of the kinematics plant (RunTorqueGeneration, eq. 24,
// lib/src/sim/torque_simulation.cpp) against the steps written out by hand: it computes the
// kinematics at γ_{k+1} once, for the torque error and for the next step's law, with
// TorqueRunOptions::torque_recurrence it takes u^c from TorqueProfile::Sequence, and without
// report_index it skips the reported index.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/steering/law.hpp"

namespace {
using namespace cmglab;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Two sinusoids per axis, as the Monte Carlo draws them.
TorqueProfile TwoTermProfile() {
  TorqueProfile p;
  p.AddSinusoid(0, 0.4, 1.3, 0.2).AddSinusoid(0, 0.25, 2.7, -1.1);
  p.AddSinusoid(1, 0.5, 1.9, 2.0).AddSinusoid(1, 0.3, 1.1, 0.4);
  p.AddSinusoid(2, 0.35, 2.2, -0.7).AddSinusoid(2, 0.45, 1.6, 3.0);
  return p;
}

TorqueRunOptions EveryStep(double duration) {
  TorqueRunOptions run;
  run.dt = 0.001;
  run.duration = duration;
  run.sample_stride = 1;
  return run;
}

const VecN<4> kStart(0.3, -1.2, 2.1, 0.7);

// Every step of the loop is the law's own step at γ_k, from the law's own kinematics, bit for bit.
TEST(TorqueLoop, EveryStepIsTheLawsOwnStep) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const TorqueProfile u = TwoTermProfile();
  const TorqueRunOptions run = EveryStep(1.0);
  for (const char* name : {"pinv", "lee", "sda"}) {
    LawOptions o;
    o.law = name;
    o.index = IndexId::kV1;
    const auto law = MakeSteeringLaw<4>(o);
    const TorqueRunResult r = RunTorqueGeneration<4>(*law, model, kStart, u, run);
    ASSERT_EQ(r.samples.size(), 1000u) << name;
    SteerWorkspace<4> ws;
    SteerResult<4> step;
    Kinematics<4> next;
    VecN<4> gamma = kStart;
    for (long k = 0; k < 1000; ++k) {
      const double t = k * run.dt;
      law->Compute(model, gamma, u(t), t, &ws, &step);
      const TorqueSample& s = r.samples[k];
      for (int i = 0; i < 4; ++i) {
        ASSERT_TRUE(SameBits(s.gamma[i], gamma[i])) << name << " step " << k << " gimbal " << i;
        ASSERT_TRUE(SameBits(s.rates[i], step.rates[i])) << name << " step " << k;
      }
      ASSERT_TRUE(SameBits(s.index_value, step.index_value)) << name << " step " << k;
      ASSERT_TRUE(SameBits(s.condition_number, step.condition_number)) << name << " step " << k;
      gamma += run.dt * step.rates;
      ComputeKinematics(model, gamma, &next);
      ASSERT_TRUE(SameBits(s.torque_error, (next.F * step.rates - u(t)).norm())) << name << k;
    }
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(SameBits(r.stats.final_gamma[i], gamma[i])) << name;
  }
}

// Off, the profile overload is the std::function overload, bit for bit.
TEST(TorqueLoop, ProfileWithoutRecurrenceIsTheFunctionOverload) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const TorqueProfile u = TwoTermProfile();
  const std::function<Vec3(double)> f = [&u](double t) { return u(t); };
  TorqueRunOptions run = EveryStep(2.0);
  run.record = false;
  LawOptions o;
  o.law = "lee";
  const auto law = MakeSteeringLaw<4>(o);
  const TorqueRunStats a = RunTorqueGeneration<4>(*law, model, kStart, u, run).stats;
  const TorqueRunStats b = RunTorqueGeneration<4>(*law, model, kStart, f, run).stats;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(SameBits(a.final_gamma[i], b.final_gamma[i])) << i;
  EXPECT_TRUE(SameBits(a.max_torque_error, b.max_torque_error));
  EXPECT_TRUE(SameBits(a.rms_torque_error, b.rms_torque_error));
  EXPECT_TRUE(SameBits(a.min_sigma3, b.min_sigma3));
}

// Without the reported index (TorqueRunOptions::report_index = false, the Monte Carlo's setting)
// a law that evaluates no index of its own reports index value 0 and nothing else changes: the
// torque error and condition number of every step and every other statistic are the same bits.
// lee evaluates its own index, so its index values stay.
TEST(TorqueLoop, WithoutTheReportedIndexOnlyTheIndexValuesChange) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const TorqueProfile u = TwoTermProfile();
  TorqueRunOptions on = EveryStep(2.0), off = on;
  off.report_index = false;
  for (const char* name : {"pinv", "sr", "sda", "lg", "lee"}) {
    LawOptions o;
    o.law = name;
    const auto law = MakeSteeringLaw<4>(o);
    const TorqueRunResult a = RunTorqueGeneration<4>(*law, model, kStart, u, on);
    const TorqueRunResult b = RunTorqueGeneration<4>(*law, model, kStart, u, off);
    ASSERT_EQ(a.torque_error.size(), 2000u) << name;
    ASSERT_EQ(b.torque_error.size(), 2000u) << name;
    const bool own_index = std::string(name) == "lee";
    for (size_t k = 0; k < 2000; ++k) {
      ASSERT_TRUE(SameBits(a.torque_error[k], b.torque_error[k])) << name << " step " << k;
      ASSERT_TRUE(SameBits(a.condition_number[k], b.condition_number[k])) << name << " step " << k;
      if (own_index) {
        ASSERT_TRUE(SameBits(a.index_value[k], b.index_value[k])) << name << " step " << k;
      } else {
        ASSERT_EQ(b.index_value[k], 0.0) << name << " step " << k;
      }
    }
    const TorqueRunStats &sa = a.stats, &sb = b.stats;
    if (!own_index) {
      EXPECT_NE(sa.max_index_value, 0.0) << name << ": reported with the option on";
    }
    EXPECT_EQ(sb.max_index_value, own_index ? sa.max_index_value : 0.0) << name;
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(SameBits(sa.final_gamma[i], sb.final_gamma[i])) << name;
    for (auto field : {&TorqueRunStats::max_torque_error, &TorqueRunStats::rms_torque_error,
                       &TorqueRunStats::max_condition_number,
                       &TorqueRunStats::mean_condition_number, &TorqueRunStats::max_rate_norm,
                       &TorqueRunStats::min_sigma3, &TorqueRunStats::fraction_favourable})
      EXPECT_TRUE(SameBits(sa.*field, sb.*field)) << name;
    for (auto field : {&TorqueRunStats::fallback_steps, &TorqueRunStats::singular_steps,
                       &TorqueRunStats::nonfinite_steps, &TorqueRunStats::excess_error_steps})
      EXPECT_EQ(sa.*field, sb.*field) << name;
  }
}

// On, u^c comes from the recurrence: every step within the Sequence's drift bound of Evaluate
// (torque_profile.hpp), not all of them equal to it, and a smooth run's statistics as close.
TEST(TorqueLoop, RecurrenceCommandStaysWithinItsBound) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const TorqueProfile u = TwoTermProfile();
  TorqueRunOptions run = EveryStep(5.0);
  LawOptions o;
  o.law = "sr";
  const auto law = MakeSteeringLaw<4>(o);
  const TorqueRunResult plain = RunTorqueGeneration<4>(*law, model, kStart, u, run);
  run.torque_recurrence = true;
  const TorqueRunResult rec = RunTorqueGeneration<4>(*law, model, kStart, u, run);
  ASSERT_EQ(rec.samples.size(), plain.samples.size());
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  long differ = 0;
  for (size_t k = 0; k < rec.samples.size(); ++k) {
    const double t = static_cast<double>(k) * run.dt;
    const Vec3 exact = u(t);
    for (int c = 0; c < 3; ++c) {
      double amplitude = 0, angle = 0;
      for (const auto& s : u.sinusoids(c)) {
        amplitude += std::abs(s.amplitude);
        angle = std::max(angle, std::abs(s.frequency * t + s.phase));
      }
      const double bound =
          kEps * amplitude * (4 * TorqueProfile::Sequence::kAnchorEvery + 2 * angle);
      ASSERT_LE(std::abs(rec.samples[k].uc[c] - exact[c]), bound) << "step " << k << " axis " << c;
      differ += rec.samples[k].uc[c] != exact[c];
    }
  }
  EXPECT_GT(differ, 0) << "the recurrence was not used";
  const double e = plain.stats.max_torque_error;
  EXPECT_NEAR(rec.stats.max_torque_error, e, 1e-9 * e);
  EXPECT_NEAR(rec.stats.min_sigma3, plain.stats.min_sigma3, 1e-9);
}

TEST(TorqueLoop, ProfileOfOtherThanThreeChannelsIsAnError) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const auto law = MakeSteeringLaw<4>(LawOptions{});
  TorqueProfile two(2);
  try {
    RunTorqueGeneration<4>(*law, model, kStart, two, EveryStep(0.01));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 channels, expected 3"), std::string::npos) << e.what();
  }
}

}  // namespace
