// The steering benchmark suite (experiments/steering_benchmarks.toml, docs/benchmarks.md): the
// published outcomes where they are unambiguous, the attitude plant's conservation of angular
// momentum, the quaternion-feedback controller, and the experiment's strict input.
#include "steering_benchmarks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "case_name.hpp"
#include "cmglab/dynamics/quaternion_feedback.hpp"
#include "cmglab/sim/attitude_simulation.hpp"
#include "cmglab/singularity/classify.hpp"
#include "experiment_util.hpp"

namespace cmglab::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
const double kBeta = std::acos(0.6);  // Valk et al. 2018, WBH 2001: 53.13°

bench::CaseSpec ConstCase(const Vec3& u, const Eigen::Vector4d& gamma0_deg, double rate_limit) {
  bench::CaseSpec c;
  c.name = "const";
  c.kind = bench::CaseKind::kConstantTorque;
  c.array = MakePyramid(4, kBeta);
  c.gamma0 = gamma0_deg * kDeg;
  c.torque = u;
  c.dt = 0.001;
  c.duration = 6.0;
  c.rate_limit = rate_limit;
  return c;
}

bench::CaseSpec RollCase(const Eigen::Vector4d& gamma0_deg) {
  bench::CaseSpec c;
  c.name = "roll";
  c.kind = bench::CaseKind::kAttitude;
  c.array = MakePyramid(4, kBeta);
  c.gamma0 = gamma0_deg * kDeg;
  c.dt = 0.01;
  // 30 s: with the slew-rate limit of 0.05 rad/s chosen here the 47° roll cruises for ~16 s; at
  // 20 s every law is still 0.37° off (same for every law: the controller, not the steering).
  c.duration = 30.0;
  c.rate_limit = 2.0;
  c.attitude.q_target = Eigen::Quaterniond(std::sqrt(0.84), 0.4, 0, 0);
  c.attitude.control.omega_n = 0.6;
  c.attitude.control.zeta = 0.9;
  c.attitude.control.slew_rate_limit = 0.05;
  return c;
}

bench::ScoreRow RunScored(const bench::CaseSpec& c, const std::string& law,
                          bench::Trace* trace = nullptr) {
  const bench::Trace tr = bench::RunBenchCase(c, ParseCaseName(law, LawOptions{}), 0);
  if (trace) *trace = tr;
  return bench::Score(c, law, tr, bench::Scoring{});
}

// Valk et al. 2018: with u = [1, 0, 0] from γ = 0, pinv moves gimbals 1 and 3 only and reaches
// the elliptic state (−90°, 0, 90°, 0), |H| = 2 cos β = 1.2 h, at t = 1.2 s; after it the torque
// is not produced. With the 2 rad/s rate limit it stalls there (does not jump through).
TEST(SteeringBenchmarks, ConstXPinvReachesTheEllipticStateAndStalls) {
  const bench::CaseSpec c = ConstCase(Vec3(1, 0, 0), Eigen::Vector4d::Zero(), 2.0);
  bench::Trace tr;
  const bench::ScoreRow r = RunScored(c, "pinv", &tr);
  // Gimbals 2 and 4 never move.
  double max_g24 = 0;
  for (size_t k = 0; k < tr.series.t.size(); ++k)
    max_g24 = std::max(
        {max_g24, std::abs(tr.series.gamma[4 * k + 1]), std::abs(tr.series.gamma[4 * k + 3])});
  EXPECT_LT(max_g24, 1e-9);
  // The elliptic state is reached and held to the end (stall, no jump through).
  const Eigen::Vector4d target(-90 * kDeg, 0, 90 * kDeg, 0);
  EXPECT_LT((r.final_gamma - target).cwiseAbs().maxCoeff(), 2 * kDeg) << r.final_gamma.transpose();
  EXPECT_LE(r.max_rate, 2.0 + 1e-12);
  EXPECT_TRUE(r.rate_limit_hit);
  // The torque stops being produced close to t = 1.2 s (|H| = 1.2 h at u = 1 h/s).
  size_t first_miss = tr.series.t.size();
  for (size_t k = 0; k < tr.series.t.size() && first_miss == tr.series.t.size(); ++k)
    if (tr.series.torque_error[k] > 0.5) first_miss = k;
  ASSERT_LT(first_miss, tr.series.t.size());
  EXPECT_NEAR(tr.series.t[first_miss], 1.2, 0.05);
  EXPECT_TRUE(r.trapped);
  // Lost from ≈ 1.28 s to the end at 6 s: trapped until the commanded momentum t·x reaches the
  // envelope along x, 2 + 2 cos β = 3.2 h (after the row at 3.199 s), saturated after it.
  EXPECT_NEAR(r.trapped_time, 3.2 - tr.series.t[first_miss], 2e-3);
  EXPECT_NEAR(r.lost_time, r.trapped_time, 1e-12);
  EXPECT_NEAR(r.saturation_onset, 3.2, 1.5e-3);
  EXPECT_NEAR(r.saturated_time, 6.0 - 3.2, 2e-3);
  EXPECT_LT(r.escape_time, 0);
  // The state it stalls in is the elliptic singularity of the classifier.
  const auto info = ClassifySingularity(c.array, r.final_gamma, {1e-9, 1e-8, 1.0});
  EXPECT_EQ(info.type, SingularityType::kElliptic);
  EXPECT_EQ(r.first_singular_type, "elliptic");
}

// Without the rate limit the discrete-time pinv run does jump through: rates far above 2 rad/s
// and a gimbal moving by about π in a few steps (the behaviour the limit removes).
TEST(SteeringBenchmarks, ConstXPinvWithoutRateLimitJumps) {
  const bench::CaseSpec c = ConstCase(Vec3(1, 0, 0), Eigen::Vector4d::Zero(), 0.0);
  bench::Trace tr;
  const bench::ScoreRow r = RunScored(c, "pinv", &tr);
  EXPECT_GT(r.max_rate, 10.0);
  const Eigen::Vector4d stall(-90 * kDeg, 0, 90 * kDeg, 0);
  EXPECT_GT((r.final_gamma - stall).cwiseAbs().maxCoeff(), 45 * kDeg);
}

// SR (λ = λ0 exp(−μ det)) is trapped at the same state: at an elliptic singularity with u along
// the singular direction, Fᵀ(FFᵀ + λI)⁻¹u has no component that leaves it.
TEST(SteeringBenchmarks, ConstXSrIsTrapped) {
  const bench::ScoreRow r = RunScored(ConstCase(Vec3(1, 0, 0), Eigen::Vector4d::Zero(), 2.0), "sr");
  EXPECT_TRUE(r.trapped);
  EXPECT_LT(r.escape_time, 0);
}

// GSR (WBH 2001) with its dither leaves the singular state and produces the torque again.
TEST(SteeringBenchmarks, ConstXGsrEscapes) {
  const bench::ScoreRow r =
      RunScored(ConstCase(Vec3(1, 0, 0), Eigen::Vector4d::Zero(), 2.0), "gsr");
  EXPECT_GE(r.first_singular_time, 0);
  EXPECT_GT(r.escape_time, r.first_singular_time);
  // Published: GSR gets out. Computed: it does leave the singular state, but only after the
  // torque has been missed for longer than the 0.5 s trap time, so the scorecard marks it trapped
  // (the escape is late, not absent). Asserted as computed.
  EXPECT_TRUE(r.trapped) << "trapped_time " << r.trapped_time << ", escape " << r.escape_time;
  EXPECT_LT(r.escape_time, 6.0);
}

// WBH 2001: the 47° roll from γ = 0 reaches the target with every law.
TEST(SteeringBenchmarks, RollFromZeroEveryAnalyticLawSettles) {
  const bench::CaseSpec c = RollCase(Eigen::Vector4d::Zero());
  std::vector<std::string> laws = {"pinv", "sr", "gsr", "sda", "lg"};
  for (int k = 1; k <= 7; ++k) {
    laws.push_back("lee-V" + std::to_string(k));
    laws.push_back("lee-V" + std::to_string(k) + "-th0.1");
    laws.push_back("lee-V" + std::to_string(k) + "-floor");
  }
  for (const auto& law : laws) {
    const bench::ScoreRow r = RunScored(c, law);
    EXPECT_GE(r.settling_time, 0) << law << " never settles within 0.1°";
    EXPECT_LT(r.settling_time, 30.0) << law;
    EXPECT_LT(r.final_attitude_error_deg, 0.1) << law;
    EXPECT_NEAR(r.peak_attitude_error_deg, 2 * std::asin(0.4) / kDeg, 1e-6) << law;
  }
}

// No external torque: total angular momentum (inertial components) is constant. With the ideal
// servo and massless gimbals (WBH's plant) and with a first-order servo and gimbal inertia.
bench::CaseSpec ServoRollCase(double step_tolerance) {
  bench::CaseSpec c = RollCase(Eigen::Vector4d(90, 0, -90, 0));
  c.plant.I_cg = 5, c.plant.I_ch = 8, c.plant.I_cf = 6;
  c.plant.servo.mode = GimbalServoMode::kFirstOrder;
  c.plant.servo.time_constant = 0.02;
  c.plant.servo.step_tolerance = step_tolerance;
  c.attitude.omega0 = Vec3(0.01, -0.02, 0.015);
  return c;
}

TEST(SteeringBenchmarks, MomentumIsConservedOverAManoeuvre) {
  bench::CaseSpec ideal = RollCase(Eigen::Vector4d(90, 0, -90, 0));
  ideal.attitude.omega0 = Vec3(0.01, -0.02, 0.015);
  // First-order servo: substeps by error control (the default tolerance, 1e-12).
  for (const bench::CaseSpec& c : {ideal, ServoRollCase(GimbalServoOptions{}.step_tolerance)}) {
    const bench::ScoreRow r = RunScored(c, "gsr");
    EXPECT_LE(r.momentum_drift, 1e-9) << ToString(c.plant.servo.mode);
    EXPECT_GT(r.max_rate, 0.01);  // the gimbals did move
  }
}

// Why fixed substeps were not enough (the 6.3e-8 of the issue): the rate command is held over each
// 10 ms control step, so every step starts a servo transient e^{-t/τ_s}; one RK4 substep of
// h = 0.5 τ_s integrates it with a relative error ~ (h/τ_s)^5/120. The drift is truncation error,
// falling at RK4's order as the substep shrinks (no inconsistent term: it would not fall).
TEST(SteeringBenchmarks, FixedServoSubstepsDriftAtRk4Order) {
  std::vector<double> drift;
  for (double ratio : {0.5, 0.25, 0.125}) {
    bench::CaseSpec c = ServoRollCase(0.0);
    c.plant.servo.max_step_ratio = ratio;
    drift.push_back(RunScored(c, "gsr").momentum_drift);
  }
  EXPECT_GT(drift[0], 1e-8);  // the figure of the issue, above its 1e-9
  for (size_t i = 1; i < drift.size(); ++i) {
    const double order = std::log2(drift[i - 1] / drift[i]);
    EXPECT_GT(order, 3.5) << "halving " << i;
    EXPECT_LT(order, 5.0) << "halving " << i;
  }
}

TEST(SteeringBenchmarks, QuaternionFeedbackGainsAndSlewLimit) {
  const Mat3 J = Vec3(21400, 20100, 5000).asDiagonal();
  QuaternionFeedbackOptions o;
  o.omega_n = 0.5;
  o.zeta = 0.8;
  const QuaternionFeedback plain(J, o);
  EXPECT_NEAR((plain.K() - 2 * 0.25 * J).norm(), 0, 1e-9);
  EXPECT_NEAR((plain.C() - 2 * 0.8 * 0.5 * J).norm(), 0, 1e-9);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
  const Vec3 w(0.01, 0, 0);
  const Vec3 tau = plain.Torque(q, w, I, Vec3::Zero());
  EXPECT_NEAR(tau[0], -2 * 0.25 * 21400 * std::sin(0.15) - 2 * 0.8 * 0.5 * 21400 * 0.01, 1e-9);
  EXPECT_NEAR(AttitudeErrorAngle(q, I), 0.3, 1e-14);
  // Saturated: τ = −C (ω + ω̄ ê) once (ω_n/ζ)|e| exceeds ω̄.
  o.slew_rate_limit = 0.02;
  const QuaternionFeedback sat(J, o);
  const Vec3 ts = sat.Torque(q, w, I, Vec3::Zero());
  EXPECT_NEAR(ts[0], -2 * 0.8 * 0.5 * 21400 * (0.01 + 0.02), 1e-9);
  // The short way round: q and −q give the same torque.
  const Eigen::Quaterniond mq(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR((plain.Torque(mq, w, I, Vec3::Zero()) - tau).norm(), 0, 1e-9);
}

// Wie, Heiberg & Bailey 2002's saturated PID (FeedbackForm::kWie2002): without limits or integral
// action it is WWA 1989's law; at rest with a large error each axis asks for the rate
// min(√(4 a_i |e_i|), ω̄) (τ_i = −J_ii c · that rate); the integral enters inside the saturation.
TEST(SteeringBenchmarks, QuaternionFeedbackWie2002Form) {
  const Mat3 J = Vec3(21400, 20100, 5000).asDiagonal();
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Vec3(1, 2, -0.5).normalized()));
  const Vec3 w(0.01, -0.02, 0.005);
  QuaternionFeedbackOptions o;
  o.omega_n = 3;
  o.zeta = 0.9;
  const Vec3 wwa = QuaternionFeedback(J, o).Torque(q, w, I, Vec3::Zero());
  o.form = FeedbackForm::kWie2002;
  EXPECT_NEAR((QuaternionFeedback(J, o).Torque(q, w, I, Vec3::Zero()) - wwa).norm(), 0,
              1e-9 * wwa.norm());
  // Limits, at rest: every axis saturated (the unsaturated rates (2k/c)|e_i| ≈ 0.25–0.5 rad/s
  // exceed both limits).
  o.integral_time = 10;
  o.slew_rate_limit = 0.1;
  o.axis_accel = Vec3(0.0187, 0.0199, 0.08);
  const QuaternionFeedback lim(J, o);
  const double c = 2 * 0.9 * 3 + 0.1;
  const Vec3 e = AttitudeErrorVector(q, I);
  const Vec3 tau = lim.Torque(q, Vec3::Zero(), I, Vec3::Zero());
  for (int i = 0; i < 3; ++i) {
    const double rate = std::min(std::sqrt(4 * o.axis_accel[i] * std::abs(e[i])), 0.1);
    EXPECT_NEAR(tau[i], -J(i, i) * c * rate * (e[i] > 0 ? 1 : -1), 1e-9 * J(i, i)) << "axis " << i;
  }
  // A small error with a large integral: the saturation bounds e + ∫e/T, not e alone.
  const Eigen::Quaterniond small(Eigen::AngleAxisd(1e-4, Vec3::UnitX()));
  const Vec3 big_integral(20, 0, 0);
  const Vec3 t_int = lim.Torque(small, Vec3::Zero(), I, big_integral);
  const double e0 = AttitudeErrorVector(small, I)[0];
  EXPECT_NEAR(t_int[0], -J(0, 0) * c * std::sqrt(4 * 0.0187 * e0), 1e-9 * J(0, 0));
  o.form = FeedbackForm::kWWA1989;  // the limiter's accelerations need the wie2002 form
  EXPECT_THROW(QuaternionFeedback(J, o), std::invalid_argument);
  EXPECT_THROW(FeedbackFormFromString("wie2001"), std::invalid_argument);
}

// WBH 2001 with the published gains (experiments/steering_benchmarks.toml, wie2001-case1/-case2:
// the values below are that file's): GSR leaves the elliptic start (90°, 0, −90°, 0) of case 2
// and completes the roll within the 12 s, as published; pinv cannot start there. In case 1 (from
// γ = 0) pinv stalls at an elliptic state and GSR completes the roll.
bench::CaseSpec Wie2001Case(const Eigen::Vector4d& g0_deg, double dt) {
  bench::CaseSpec c = RollCase(g0_deg);
  c.dt = dt;
  c.duration = 12.0;
  QuaternionFeedbackOptions& q = c.attitude.control;
  q.form = FeedbackForm::kWie2002;
  q.omega_n = 3;
  q.zeta = 0.9;
  q.integral_time = 10;
  q.slew_rate_limit = 10 * kDeg;
  q.integral_reset_error = 0.01;
  q.axis_accel = Vec3(400.0 / 21400, 400.0 / 20100, 400.0 / 5000);
  return c;
}

TEST(SteeringBenchmarks, Wie2001PublishedCases) {
  for (const Eigen::Vector4d& g0 : {Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d(90, 0, -90, 0)}) {
    const bench::CaseSpec c = Wie2001Case(g0, 0.001);
    const bench::ScoreRow gsr = RunScored(c, "gsr");
    EXPECT_GE(gsr.settling_time, 0) << "case from " << g0.transpose();
    EXPECT_LT(gsr.final_attitude_error_deg, 0.1) << "case from " << g0.transpose();
    EXPECT_EQ(gsr.first_singular_type, "elliptic");
    EXPECT_GE(gsr.escape_time, 0);
    const bench::ScoreRow pinv = RunScored(c, "pinv");
    EXPECT_LT(pinv.settling_time, 0) << "case from " << g0.transpose();
    EXPECT_GT(pinv.final_attitude_error_deg, 5.0) << "case from " << g0.transpose();
  }
}

// The recreation of WBH 2001's simulation, run in GNU Octave (tests/reference/wie2001/README.md):
// its GSR runs of both cases every 0.1 s against cmglab's at its Δt = 1e-4 s. The recreation
// integrates by explicit Euler and applies step k's rates at step k + 1; cmglab by RK4 with the
// rates held over the step. Measured differences: attitude error 0.0054° (case 1) and 0.0019°
// (case 2), gimbal angles 4.3e-3 and 8.2e-4 rad; the bounds are twice those. ζ = 0.88 instead of
// 0.9 already fails both cases (0.014° and 0.015 rad in case 1).
TEST(SteeringBenchmarks, Wie2001MatchesTheRecreation) {
  const std::filesystem::path dir =
      std::filesystem::path(CMGLAB_TEST_SOURCE_DIR) / "tests" / "reference" / "wie2001";
  const struct {
    const char* file;
    Eigen::Vector4d g0;
    double att_bound, gamma_bound;
  } cases[] = {{"gsr_case1.csv", Eigen::Vector4d(0, 0, 0, 0), 0.011, 8.6e-3},
               {"gsr_case2.csv", Eigen::Vector4d(90, 0, -90, 0), 0.004, 1.7e-3}};
  for (const auto& k : cases) {
    const Csv ref = ReadCsv(dir / k.file);
    ASSERT_EQ(ref.rows.size(), 121u) << k.file;
    bench::Trace tr;
    RunScored(Wie2001Case(k.g0, 1e-4), "gsr", &tr);
    double att = 0, gamma = 0;
    for (size_t r = 0; r < ref.rows.size(); ++r) {
      // The last row is t = 12 s, after the last step: the series' last row is one step before.
      const size_t i = std::min<size_t>(std::lround(ref.Num(r, "t") / 1e-4), tr.series.size() - 1);
      if (i + 1 == tr.series.size()) continue;
      att = std::max(att,
                     std::abs(tr.series.attitude_error_deg[i] - ref.Num(r, "attitude_error_deg")));
      for (int j = 0; j < 4; ++j)
        gamma = std::max(gamma, std::abs(tr.series.gamma[4 * i + j] -
                                         ref.Num(r, "delta" + std::to_string(j + 1))));
    }
    EXPECT_LT(att, k.att_bound) << k.file;
    EXPECT_LT(gamma, k.gamma_bound) << k.file;
    EXPECT_GT(att, 0) << k.file;  // a different integrator: never bit-equal
  }
}

TEST(SteeringBenchmarks, InvalidOptionsAreErrors) {
  QuaternionFeedbackOptions o;
  o.zeta = 0;
  EXPECT_THROW(QuaternionFeedback(Mat3::Identity(), o), std::invalid_argument);
  bench::CaseSpec c = RollCase(Eigen::Vector4d::Zero());
  c.attitude.accel_limit = 1.0;  // needs a servo with dynamics
  EXPECT_THROW(RunScored(c, "pinv"), std::invalid_argument);
}

TEST(SteeringBenchmarks, UnknownKeyIsAConfigError) {
  TempDir dir("bench-error");
  std::string text = ReadFile(ExperimentsDir() / "steering_benchmarks.toml");
  const std::string from = "torque = [1, 0, 0]";
  text.replace(text.find(from), from.size(), "torque = [1, 0, 0]\ntorqe = 1");
  const auto file = dir.path() / "b.toml";
  WriteFile(file, text);
  try {
    RunExperimentFile(file.string(), Quiet(dir.path() / "out", true));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("torqe"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "steering_benchmarks"));
}

}  // namespace
}  // namespace cmglab::test
