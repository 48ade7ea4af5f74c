// The scenario engine (cmglab/sim/scenario.hpp): a scenario runs the plant's own simulation with
// the options it names (the same numbers as calling it directly), its summary and series mean one
// thing for every plant, and a scenario that cannot run is refused with a message naming the field.
#include "cmglab/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <thread>
#include <vector>

#include "cmglab/sim/scenario_score.hpp"

namespace cmglab {
namespace {

Scenario ShortTorque(const Array& array, const std::string& law) {
  Scenario s = PaperTorqueScenario();
  s.array = array;
  s.gamma0 = Eigen::VectorXd::Constant(array.size(), 0.1);
  s.law.law = law;
  s.duration = 1.0;
  return s;
}

double Sigma3(const Array& array, const Eigen::VectorXd& gamma) {
  const ArrayModel<kDynamic> model(array);
  Kinematics<kDynamic> k;
  ComputeKinematics(model, gamma, &k);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(k.F).singularValues()[2];
}

// RunTorqueGeneration called directly, on the path RunScenario takes for the array.
template <int N>
TorqueRunResult Direct(const Scenario& s, const TorqueRunOptions& o) {
  const auto law = MakeSteeringLaw<N>(s.law);
  const VecN<N> g0 = s.gamma0;
  return RunTorqueGeneration<N>(*law, ArrayModel<N>(s.array), g0, TorqueProfile::Paper(), o);
}

void ExpectSameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "entry " << i;
}

// The kinematics scenario is RunTorqueGeneration with the scenario's options, bit for bit, for
// the fixed-size (4 CMGs) and the dynamic-size (6 CMGs) paths.
TEST(Scenario, KinematicsPlantIsTheTorqueSimulationWithTheScenarioOptions) {
  for (const Array& array : {MakePyramid(4, kDefaultSkew), MakePyramid(6, kDefaultSkew)}) {
    const Scenario s = ShortTorque(array, "lee");
    const ScenarioResult r = RunScenario(s);
    TorqueRunOptions o;
    o.dt = s.dt, o.duration = s.duration, o.sample_stride = 10;
    const TorqueRunResult direct = array.size() == 4 ? Direct<4>(s, o) : Direct<kDynamic>(s, o);
    EXPECT_EQ(r.plant, "gimbal_kinematics");
    EXPECT_EQ(r.summary.steps, 1000);
    EXPECT_DOUBLE_EQ(r.summary.horizon, 1.0);
    ExpectSameBits(r.summary.final_gamma, direct.stats.final_gamma);
    EXPECT_EQ(r.summary.max_torque_error, direct.stats.max_torque_error);
    EXPECT_EQ(r.summary.rms_torque_error, direct.stats.rms_torque_error);
    EXPECT_FALSE(r.summary.momentum_drift.has_value());
    // One series row per sample (every 10th step), with the sample's angles.
    ASSERT_EQ(r.series.size(), direct.samples.size());
    ASSERT_EQ(r.series.size(), 100u);
    EXPECT_EQ(r.series.gamma[5 * array.size() + 1], direct.samples[5].gamma[1]);
    EXPECT_EQ(r.series.u_norm[7], direct.samples[7].uc.norm());
  }
}

// σ3 of the series is the smallest singular value of F at the row's angles (an SVD here, an
// eigenvalue of F Fᵀ in the engine).
TEST(Scenario, SeriesSigma3IsTheSmallestSingularValueOfF) {
  const Array array = MakePyramid(4, kDefaultSkew);
  const ScenarioResult r = RunScenario(ShortTorque(array, "pinv"));
  for (size_t row : {size_t{0}, size_t{40}, r.series.size() - 1}) {
    const Eigen::VectorXd g = Eigen::Map<const Eigen::VectorXd>(&r.series.gamma[row * 4], 4);
    EXPECT_NEAR(r.series.sigma3[row], Sigma3(array, g), 1e-12) << "row " << row;
  }
}

// The scenario's rate limit is the law's when the law sets none; the same limit set in the law
// gives the same bits. Rows at the limit are flagged.
TEST(Scenario, RateLimitOfTheScenarioActsAsTheLawsOwn) {
  Scenario s = ShortTorque(MakePyramid(4, kDefaultSkew), "pinv");
  s.recording.stride = 1;
  s.rate_limit = 0.5;
  const ScenarioResult a = RunScenario(s);
  Scenario t = s;
  t.rate_limit = 0;
  t.law.rate_limit = 0.5;
  const ScenarioResult b = RunScenario(t);
  ExpectSameBits(a.summary.final_gamma, b.summary.final_gamma);
  EXPECT_EQ(a.law.rate_limit, 0.5);
  long limited = 0;
  for (size_t k = 0; k < a.series.size(); ++k) {
    EXPECT_LE(a.series.max_abs_rate[k], 0.5 * (1 + 1e-12));
    limited += a.series.rate_limited[k];
  }
  EXPECT_GT(limited, 0);  // the paper's u^c needs more than 0.5 rad/s within 1 s
  EXPECT_EQ(limited, std::get<TorqueRunResult>(a.detail).stats.rate_limited_steps);
}

// The rate loop: the plant's result, with the torque error in units of I_wh Ω per second; the
// summary's rms is the rms of the series column.
TEST(Scenario, RateLoopSummaryIsInUnitsOfTheRotorMomentum) {
  Scenario s = PaperRateLoopScenario();
  s.law.law = "pinv";
  s.gamma0 = Eigen::Vector4d(0.3, -0.2, 0.1, 0.4);
  s.duration = 20;
  const ScenarioResult r = RunScenario(s);
  const auto& d = std::get<SpacecraftRunResult>(r.detail);
  const double hw = RateLoopPlant{}.params.I_wh * RateLoopPlant{}.params.Omega;
  EXPECT_EQ(r.plant, "rate_loop");
  EXPECT_EQ(r.summary.steps, 200);
  ASSERT_EQ(r.series.size(), 201u);  // rows k = 0…steps
  double sum = 0, max = 0;
  for (size_t k = 0; k < r.series.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.series.torque_error[k], d.series.torque_error[k] / hw);
    sum += r.series.torque_error[k] * r.series.torque_error[k];
    max = std::max(max, r.series.torque_error[k]);
  }
  EXPECT_DOUBLE_EQ(r.summary.rms_torque_error, std::sqrt(sum / r.series.size()));
  EXPECT_DOUBLE_EQ(r.summary.max_torque_error, max);
  ASSERT_TRUE(r.summary.momentum_drift.has_value());
  EXPECT_EQ(*r.summary.momentum_drift, d.stats.momentum_drift);
  // The command is the rate reference: a zero ω^e changes the run.
  Scenario z = s;
  z.command = TorqueProfile(3);
  const ScenarioResult rz = RunScenario(z);
  EXPECT_NE(rz.summary.final_gamma, r.summary.final_gamma);
}

// The attitude plant: the slew's statistics, the scenario's rate limit applied by the plant.
TEST(Scenario, AttitudePlantAppliesTheScenarioRateLimit) {
  Scenario s;
  s.name = "slew";
  AttitudeManeuverPlant p;
  p.run.q_target = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vec3::UnitX()));
  s.plant = p;
  s.law.law = "sr";
  s.gamma0 = Eigen::Vector4d::Zero();
  s.integrator = Integrator::kRK4;
  s.dt = 0.01;
  s.duration = 5;
  s.rate_limit = 0.3;
  const ScenarioResult r = RunScenario(s);
  const auto& d = std::get<AttitudeRunResult>(r.detail);
  EXPECT_EQ(r.plant, "attitude");
  EXPECT_EQ(r.summary.steps, 500);
  EXPECT_LE(d.stats.max_rate, 0.3 * (1 + 1e-12));
  EXPECT_GT(d.stats.rate_limited_steps, 0);
  ASSERT_EQ(r.series.attitude_error_deg.size(), r.series.size());
  EXPECT_LT(r.series.attitude_error_deg.back(), r.series.attitude_error_deg.front());
}

void ExpectRefused(const Scenario& s, const std::string& what) {
  const std::string e = ValidateScenario(s);
  EXPECT_NE(e.find(what), std::string::npos) << "message: " << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  try {
    RunScenario(s);
    ADD_FAILURE() << "ran: " << what;
  } catch (const std::invalid_argument& x) {
    EXPECT_EQ(std::string(x.what()), e);
  }
}

TEST(Scenario, RefusesWhatCannotRunNamingTheField) {
  Scenario s = ShortTorque(MakePyramid(4, kDefaultSkew), "lee");
  s.name = "case-a";
  EXPECT_EQ(ValidateScenario(s), "");
  Scenario t = s;
  t.gamma0 = Eigen::Vector3d::Zero();
  ExpectRefused(t, "scenario 'case-a': gamma0: expected 4 angles, got 3");
  t = s;
  t.gamma0[2] = std::nan("");
  ExpectRefused(t, "gamma0[2]: not a finite number");
  t = s;
  t.dt = 0;
  ExpectRefused(t, "dt: must be a finite number > 0");
  t = s;
  t.duration = 1e9;
  ExpectRefused(t, "more than 1e8 steps");
  t = s;
  t.integrator = Integrator::kRK4;
  ExpectRefused(t, "integrator: the gimbal_kinematics plant integrates by explicit Euler");
  t = s;
  t.command = TorqueProfile(2);
  ExpectRefused(t, "command: expected 3 channels, got 2");
  t = s;
  t.rate_limit = -1;
  ExpectRefused(t, "rate_limit: must be a finite number >= 0");
  t = s;
  t.law.law = "no-such-law";
  ExpectRefused(t, "law: unknown steering law 'no-such-law' (known: pinv, lee");
  t = s;
  t.law.backend = "matlab";
  ExpectRefused(t, "law: unknown back-end 'matlab' (known: analytic");
  t = s;
  t.law.c = -1;
  ExpectRefused(t, "law: ");
  Scenario r = PaperRateLoopScenario();
  r.recording.stride = 10;
  ExpectRefused(r, "recording.stride: the rate_loop plant records every step");
  r = PaperRateLoopScenario();
  r.integrator = Integrator::kExplicitEuler;
  ExpectRefused(r, "integrator: the rate_loop plant integrates by RK4, not euler");
  Scenario a = r;
  a.plant = AttitudeManeuverPlant{};
  a.integrator = Integrator::kRK4;
  ExpectRefused(a, "command: the attitude plant tracks its target attitude");
}

// With a law made by the caller, a scenario rate limit the law does not have is refused (it
// could not be applied), and a 4-CMG law is refused for another array.
TEST(Scenario, CallersLawMustCarryTheRateLimitAndFitTheArray) {
  Scenario s = ShortTorque(MakePyramid(4, kDefaultSkew), "pinv");
  s.rate_limit = 1.0;
  const auto law = MakeSteeringLaw<4>(s.law);
  EXPECT_THROW(RunScenario<4>(s, *law), std::invalid_argument);
  Scenario six = ShortTorque(MakePyramid(6, kDefaultSkew), "pinv");
  EXPECT_THROW(RunScenario<4>(six, *law), std::invalid_argument);
  s.rate_limit = 0;
  EXPECT_NO_THROW(RunScenario<4>(s, *law));
}

// The scorecard of a hand-made series, every number worked out by hand: 10 rows 0.1 s apart,
// |u| = 1; the torque is missed (error > 0.5 |u|) on rows 2–7 (0.6 s > 0.5 s: trapped); σ3 drops
// below 0.05 at row 2 (t = 0.2 s), is deepest at row 4, whose γ is the pyramid's elliptic state
// (−90°, 0, 90°, 0), and is back above 0.15 at row 6 (escape at 0.6 s); the rate limit acts on
// rows 3–5 (0.3 s).
TEST(ScenarioScore, HandMadeSeries) {
  ScenarioResult r;
  r.summary.horizon = 1.0;
  r.summary.max_torque_error = 0.9;
  ScenarioSeries& s = r.series;
  s.n = 4;
  const double sigma3[10] = {0.3, 0.1, 0.04, 0.03, 0.02, 0.06, 0.2, 0.3, 0.3, 0.3};
  for (int k = 0; k < 10; ++k) {
    s.t.push_back(0.1 * k);
    s.u_norm.push_back(1.0);
    s.torque_error.push_back(k >= 2 && k <= 7 ? 0.9 : 0.1);
    s.sigma3.push_back(sigma3[k]);
    s.max_abs_rate.push_back(k == 5 ? 2.0 : 1.0);
    s.rate_limited.push_back(k >= 3 && k <= 5);
    const Eigen::Vector4d g =
        k == 4 ? Eigen::Vector4d(-M_PI / 2, 0, M_PI / 2, 0) : Eigen::Vector4d::Zero();
    for (int i = 0; i < 4; ++i) s.gamma.push_back(g[i]);
  }
  const ScenarioScore sc = ScoreScenario(MakePyramid(4, kDefaultSkew), r, 0.1, {});
  EXPECT_TRUE(sc.trapped);
  EXPECT_NEAR(sc.trapped_time, 0.6, 1e-12);
  EXPECT_NEAR(sc.first_singular_time, 0.2, 1e-12);
  EXPECT_EQ(sc.first_singular_type, "elliptic");
  EXPECT_NEAR(sc.escape_time, 0.6, 1e-12);
  EXPECT_EQ(sc.min_sigma3, 0.02);
  EXPECT_EQ(sc.max_rate, 2.0);
  EXPECT_TRUE(sc.rate_limit_hit);
  EXPECT_NEAR(sc.rate_limited_time, 0.3, 1e-12);
  EXPECT_EQ(sc.max_torque_error, 0.9);
  EXPECT_EQ(sc.settling_time, -1);  // not an attitude run
  // Missed on five rows only (0.5 s, not longer than 0.5 s): not trapped.
  s.torque_error[7] = 0.1;
  EXPECT_FALSE(ScoreScenario(MakePyramid(4, kDefaultSkew), r, 0.1, {}).trapped);
}

// A run of constant u = 0.95·axis from γ = 0 on the pyramid with β = acos 0.6 (its envelope
// radius along x, y and z is 2 + 2 cos β = 4 sin β = 3.2: Σ_i |g_i × d| at the symmetric
// minimiser), rows every 0.01 s for 6 s, the torque produced exactly until `lost_from` and not at
// all after it. 0.95 keeps the thresholds away from row boundaries: the commanded momentum after
// row k, 0.0095 (k + 1), first exceeds 0.9 × 3.2 after row 303 and 3.2 after row 336.
ScenarioResult ConstantTorqueRun(const Vec3& axis, double lost_from) {
  ScenarioResult r;
  ScenarioSeries& s = r.series;
  TorqueRunResult& detail = r.detail.emplace<TorqueRunResult>();
  s.n = 4;
  for (int k = 0; k < 600; ++k) {
    const double t = 0.01 * k;
    s.t.push_back(t);
    s.u_norm.push_back(0.95);
    s.torque_error.push_back(t >= lost_from - 1e-9 ? 1.0 : 0.0);
    s.sigma3.push_back(0.5);
    s.max_abs_rate.push_back(1.0);
    s.rate_limited.push_back(0);
    for (int i = 0; i < 4; ++i) s.gamma.push_back(0.0);
    detail.samples.push_back(
        {t, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4), 0.95 * axis, 0, 1, 0, 0, 1});
  }
  r.summary.horizon = 6.0;
  return r;
}

// The commanded momentum after row k is 0.0095 (k + 1)·axis: its ratio to the envelope is
// 0.0095 (k + 1) / 3.2 along each axis.
TEST(ScenarioScore, CommandedMomentumRatioAlongTheAxes) {
  const Array pyr = MakePyramid(4, std::acos(0.6));
  const Vec3 axes[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& axis : axes) {
    const std::vector<double> ratio = CommandedMomentumRatio(pyr, ConstantTorqueRun(axis, 9), 0.01);
    ASSERT_EQ(ratio.size(), 600u);
    for (size_t k : {0u, 100u, 319u, 599u})
      EXPECT_NEAR(ratio[k], (k + 1) * 0.0095 / 3.2, 1e-9)
          << "row " << k << " axis " << axis.transpose();
  }
  // The feedback plants are not judged: no ratio.
  ScenarioResult rate_loop = ConstantTorqueRun(Vec3::UnitX(), 9);
  rate_loop.detail = SpacecraftRunResult{};
  EXPECT_TRUE(CommandedMomentumRatio(pyr, rate_loop, 0.01).empty());
  ScenarioResult attitude = ConstantTorqueRun(Vec3::UnitX(), 9);
  attitude.detail = AttitudeRunResult{};
  EXPECT_TRUE(CommandedMomentumRatio(pyr, attitude, 0.01).empty());
}

// Torque lost only once the commanded momentum is beyond the envelope (3.2 h along x, passed
// after row 336, t = 3.36 s) is saturation, not a trap; lost from 2.0 s it is a trap of 1.36 s.
TEST(ScenarioScore, SaturationIsNotATrap) {
  const Array pyr = MakePyramid(4, std::acos(0.6));
  const ScenarioScore at_envelope =
      ScoreScenario(pyr, ConstantTorqueRun(Vec3::UnitX(), 3.36), 0.01, {});
  EXPECT_FALSE(at_envelope.trapped);
  EXPECT_EQ(at_envelope.trapped_time, 0);
  EXPECT_EQ(at_envelope.lost_time, 0);
  EXPECT_NEAR(at_envelope.saturated_time, 2.64, 1e-9);  // rows 336…599
  EXPECT_NEAR(at_envelope.saturation_onset, 3.36, 1e-9);
  EXPECT_NEAR(at_envelope.near_envelope_time, 3.03, 1e-9);
  EXPECT_EQ(at_envelope.max_torque_error_inside, 0);
  EXPECT_EQ(at_envelope.min_sigma3_inside, 0.5);

  const ScenarioScore early = ScoreScenario(pyr, ConstantTorqueRun(Vec3::UnitX(), 2.0), 0.01, {});
  EXPECT_TRUE(early.trapped);
  EXPECT_NEAR(early.trapped_time, 1.36, 1e-9);  // rows 200…335
  EXPECT_NEAR(early.lost_time, 1.36, 1e-9);
  EXPECT_NEAR(early.saturated_time, 2.64, 1e-9);
  EXPECT_EQ(early.max_torque_error_inside, 1.0);
  EXPECT_NEAR(early.rms_torque_error_inside, std::sqrt(103.0 / 303), 1e-12);  // rows 200…302

  // A feedback plant (here the rate loop) is not judged: every loss counts, as before.
  ScenarioResult rate_loop = ConstantTorqueRun(Vec3::UnitX(), 3.36);
  rate_loop.detail = SpacecraftRunResult{};
  const ScenarioScore unknown = ScoreScenario(pyr, rate_loop, 0.01, {});
  EXPECT_TRUE(unknown.trapped);
  EXPECT_NEAR(unknown.trapped_time, 2.64, 1e-9);
  EXPECT_EQ(unknown.saturated_time, -1);
  EXPECT_EQ(unknown.max_torque_error_inside, -1);
}

TEST(Scenario, IntegratorNamesRoundTrip) {
  for (Integrator i : {Integrator::kExplicitEuler, Integrator::kRK4})
    EXPECT_EQ(IntegratorFromString(ToString(i)), i);
  EXPECT_THROW(IntegratorFromString("rk45"), std::invalid_argument);
}

// Scenarios run concurrently (a script's thread pool, the Monte Carlo workers) give the serial
// runs' bits: the analytic laws keep no state outside their per-run workspace. Fixed-size and
// dynamic-size paths, the rate-loop plant, and one caller-made law shared by every thread.
TEST(Scenario, ConcurrentRunsGiveTheSerialRunsBits) {
  std::vector<Scenario> jobs;
  for (const char* law : {"pinv", "lee", "gsr", "sda", "lg"})
    for (const Array& a : {MakePyramid(4, kDefaultSkew), MakePyramid(6, kDefaultSkew)})
      jobs.push_back(ShortTorque(a, law));
  Scenario loop = PaperRateLoopScenario();
  loop.duration = 2.0;
  jobs.push_back(loop);
  const Scenario shared = ShortTorque(MakePyramid(4, kDefaultSkew), "lee");
  const auto law = MakeSteeringLaw<4>(shared.law);
  std::vector<ScenarioResult> serial;
  for (const auto& s : jobs) serial.push_back(RunScenario(s));
  const ScenarioResult shared_serial = RunScenario<4>(shared, *law);

  std::vector<ScenarioResult> parallel(jobs.size()), shared_parallel(4);
  std::vector<std::thread> threads;
  for (size_t j = 0; j < jobs.size(); ++j)
    threads.emplace_back([&, j] { parallel[j] = RunScenario(jobs[j]); });
  for (auto& r : shared_parallel) threads.emplace_back([&] { r = RunScenario<4>(shared, *law); });
  for (auto& t : threads) t.join();
  for (size_t j = 0; j < jobs.size(); ++j) {
    SCOPED_TRACE(jobs[j].law.law + " on " + std::to_string(jobs[j].array.size()) + " CMGs, " +
                 parallel[j].plant);
    EXPECT_EQ(parallel[j].series.gamma, serial[j].series.gamma);
    EXPECT_EQ(parallel[j].series.torque_error, serial[j].series.torque_error);
    EXPECT_EQ(parallel[j].summary.max_torque_error, serial[j].summary.max_torque_error);
  }
  for (const auto& r : shared_parallel) EXPECT_EQ(r.series.gamma, shared_serial.series.gamma);
}

}  // namespace
}  // namespace cmglab
