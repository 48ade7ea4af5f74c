// The paper's claims about §4.3 (Figs. 5–6), each stated as a measurable criterion and checked on
// the output of experiments/spacecraft_control.toml (recomputed here from the series files).
// Where a claim does not hold, the test asserts what does hold and says so; measured values are
// printed ("[ measured ]") and recorded as test properties.
//
// Criteria (fixed before the runs; the same numbers are in the TOML's [claims]):
//   1. "From I1, V1 demands a far larger peak |rate| at the start than V2 and V3":
//      max ‖γ̇‖ over t ≤ 10 s of lee-V1 ≥ 3 × that of the larger of lee-V2 and lee-V3.
//   2. "V2 and V3 keep the condition number below the no-null-motion case": for I1 and I2, the
//      time-mean condition number of lee-V2 and lee-V3 below pinv's and their peak not above it.
//   3. "While the torque is realisable the ω tracking is the same for every law": every run whose
//      max ‖Fγ̇ − u‖ I_wh Ω ≤ 1e-6 N m has every ω component within 1e-6 rad/s of the ideal closed
//      loop ω̇ = −K_P (ω − ω^e) at every step (so within 2e-6 of each other).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "cmglab/sim/spacecraft_simulation.hpp"
#include "experiment_util.hpp"
#include "output.hpp"

namespace cmglab::test {
namespace {

void ReportClaims(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::cout << "[ measured ] " << key << " = " << value << std::endl;
}

constexpr double kStartWindow = 10.0, kFarLarger = 3.0, kRealisable = 1e-6, kTracking = 1e-6;

// ω of the ideal closed loop ω̇ = −K_P (ω − ω^e), K_P = 0.2, ω^e = 0.1 sin((0.1, 0.2, 0.3) t),
// ω0 = (1, 5, −1)·1e-2 (the TOML's values), in closed form (the library's IdealClosedLoopRate;
// tested against the ODE itself in ideal_closed_loop_test.cpp).
double Ideal(int axis, double t) {
  RateControlOptions c;  // K_P = 0.2 and the paper's ω^e
  return IdealClosedLoopRate(c, Vec3(0.01, 0.05, -0.01), t)[axis];
}

struct Output {
  TempDir dir;
  Csv summary, sweep;
  std::filesystem::path folder;
  explicit Output(const std::string& tag, const std::string& toml_text) : dir("sc-claims-" + tag) {
    const auto file = dir.path() / "spacecraft_control.toml";
    WriteFile(file, toml_text);
    RunExperimentFile(file.string(), Quiet(dir.path()));
    folder = dir.path() / "spacecraft_control";
    summary = ReadCsv(folder / "summary.csv");
    sweep = ReadCsv(folder / "rho_sweep.csv");
  }
  Csv Series(const std::string& initial, const std::string& c) const {
    return ReadCsv(folder / ("series_" + initial + "_" + c + ".csv"));
  }
  const std::map<std::string, std::string>& Row(const std::string& initial,
                                                const std::string& c) const {
    for (const auto& r : summary.rows)
      if (r.at("initial") == initial && r.at("case") == c) return r;
    throw std::runtime_error("no summary row " + initial + " " + c);
  }
};

class SpacecraftClaims : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { out_ = new Output("default", SpacecraftControlToml()); }
  static void TearDownTestSuite() { delete out_; }
  static Output* out_;
};
Output* SpacecraftClaims::out_ = nullptr;

double PeakRateAtStart(const Csv& series) {
  double peak = 0;
  for (size_t i = 0; i < series.rows.size(); ++i)
    if (series.Num(i, "t") <= kStartWindow + 1e-9)
      peak = std::max(peak, series.Num(i, "rate_norm"));
  return peak;
}

// Claim 1. With ρ chosen by the sweep's criterion (lowest mean condition number subject to
// max ‖γ̇‖ ≤ 1 rad/s), it does NOT hold: V1's ρ is held down by the rate bound, and its initial
// peak is only ~1.6× V2's/V3's. What holds: V1's initial peak is the largest of the three with
// the chosen ρ, and at EQUAL ρ (the sweep) V1's initial peak is ≥ 3× theirs for every ρ ≥ 0.01.
TEST_F(SpacecraftClaims, V1PeakRateAtStartFromI1) {
  const double p1 = PeakRateAtStart(out_->Series("I1", "lee-V1"));
  const double p2 = PeakRateAtStart(out_->Series("I1", "lee-V2"));
  const double p3 = PeakRateAtStart(out_->Series("I1", "lee-V3"));
  const double p0 = PeakRateAtStart(out_->Series("I1", "pinv"));
  ReportClaims("I1_peak_rate_start_pinv", p0);
  ReportClaims("I1_peak_rate_start_V1", p1);
  ReportClaims("I1_peak_rate_start_V2", p2);
  ReportClaims("I1_peak_rate_start_V3", p3);
  const double ratio = p1 / std::max(p2, p3);
  ReportClaims("I1_peak_rate_start_ratio_V1_over_V2V3", ratio);
  EXPECT_NEAR(p1, std::stod(out_->Row("I1", "lee-V1").at("max_rate_norm_start")), 1e-15);
  // The paper's criterion, recorded: it fails with the chosen ρ.
  EXPECT_LT(ratio, kFarLarger) << "claim 1 now holds with the chosen rho: update this test";
  // What holds with the chosen ρ.
  EXPECT_GT(p1, p2);
  EXPECT_GT(p1, p3);
  EXPECT_GT(p1, 2 * p0) << "V1 should still cut the condition number by a rate burst";
  // What holds at equal ρ.
  std::map<double, std::array<double, 3>> at;
  for (const auto& r : out_->sweep.rows) {
    if (r.at("initial") != "I1") continue;
    const std::string idx = r.at("index");
    const int k = idx == "V1" ? 0 : idx == "V2" ? 1 : idx == "V3" ? 2 : -1;
    if (k >= 0) at[std::stod(r.at("rho"))][k] = std::stod(r.at("max_rate_norm_start"));
  }
  ASSERT_GE(at.size(), 5u);
  for (const auto& [rho, q] : at) {
    const double rr = q[0] / std::max(q[1], q[2]);
    ReportClaims("I1_equal_rho_" + FormatNumber(rho) + "_ratio", rr);
    if (rho >= 0.01) {
      EXPECT_GE(rr, kFarLarger) << "at equal rho = " << rho;
    }
  }
}

// Claim 2 holds, from both initial conditions.
TEST_F(SpacecraftClaims, V2AndV3KeepConditionNumberBelowNoNullMotion) {
  for (const char* ic : {"I1", "I2"}) {
    const Csv a = out_->Series(ic, "pinv");
    const std::string name = ic;
    const auto ka = a.Column("condition_number");
    double mean_a = 0, max_a = 0;
    for (double k : ka) mean_a += k / ka.size(), max_a = std::max(max_a, k);
    ReportClaims(name + "_mean_condition_pinv", mean_a);
    ReportClaims(name + "_max_condition_pinv", max_a);
    for (const char* c : {"lee-V2", "lee-V3"}) {
      const auto kv = out_->Series(ic, c).Column("condition_number");
      ASSERT_EQ(kv.size(), ka.size());
      double mean_v = 0, max_v = 0;
      long below = 0;
      for (size_t i = 0; i < kv.size(); ++i)
        mean_v += kv[i] / kv.size(), max_v = std::max(max_v, kv[i]), below += kv[i] <= ka[i];
      ReportClaims(name + "_mean_condition_" + c, mean_v);
      ReportClaims(name + "_max_condition_" + c, max_v);
      ReportClaims(name + "_fraction_not_above_pinv_" + c, double(below) / kv.size());
      EXPECT_LT(mean_v, mean_a) << ic << " " << c;
      EXPECT_LE(max_v, max_a) << ic << " " << c;
    }
  }
}

double MaxIdealDeviation(const Csv& s) {
  double worst = 0;
  for (size_t i = 0; i < s.rows.size(); ++i)
    for (int k = 0; k < 3; ++k)
      worst = std::max(
          worst, std::abs(s.Num(i, "omega" + std::to_string(k + 1)) - Ideal(k, s.Num(i, "t"))));
  return worst;
}

// Claim 3 with the default τ_i = "previous" (the controller's τ_i uses the previous stage's
// rates): it does NOT hold at 1e-6 rad/s for the runs with large or fast-changing rates (pinv
// from I1 and I2, lg from I1 and I2, lee-V4 and lee-V5 from I2), whose τ_i estimate lags. What
// holds: every torque-exact run is within 1e-4 rad/s (0.1 % of the 0.1 rad/s reference amplitude)
// of the ideal closed loop, and every one whose max ‖γ̇‖ stays ≤ 1 rad/s within 2e-6; runs
// whose torque is not met (sr, gsr, sda, rate-limited) are 1e-4 or more away. The next test shows
// the claim holding once τ_i is resolved by iteration.
TEST_F(SpacecraftClaims, TrackingIsLawIndependentWhileTorqueIsMet) {
  double worst = 0, worst_slow = 0, closest_unmet = 1e9;
  int exact = 0, unmet = 0;
  for (const auto& r : out_->summary.rows) {
    const Csv s = out_->Series(r.at("initial"), r.at("case"));
    const double d = MaxIdealDeviation(s);
    EXPECT_NEAR(d, std::stod(r.at("omega_deviation_ideal")), 1e-15) << r.at("case");
    const std::string id = r.at("initial") + "_" + r.at("case");
    if (std::stod(r.at("max_torque_error")) <= kRealisable) {
      ++exact;
      worst = std::max(worst, d);
      if (std::stod(r.at("max_rate_norm")) <= 1.0) worst_slow = std::max(worst_slow, d);
    } else {
      ++unmet;
      closest_unmet = std::min(closest_unmet, d);
      ReportClaims("unmet_torque_deviation_" + id, d);
    }
  }
  ReportClaims("torque_exact_runs", exact);
  ReportClaims("largest_deviation_torque_exact", worst);
  ReportClaims("largest_deviation_torque_exact_max_rate_le_1", worst_slow);
  ReportClaims("smallest_deviation_torque_unmet", closest_unmet);
  EXPECT_GE(exact, 15);
  EXPECT_GE(unmet, 6);
  EXPECT_GT(worst, kTracking) << "claim 3 now holds with tau_i = previous: update this test";
  EXPECT_LE(worst, 1e-4);
  EXPECT_LE(worst_slow, 2 * kTracking);
  EXPECT_GE(closest_unmet, 1e-4) << "runs that miss their torque should track differently";
}

// Claim 3 with τ_i resolved by fixed-point iteration (3 law evaluations per stage): holds.
TEST(SpacecraftClaimsFixedPoint, TrackingIsLawIndependentWhileTorqueIsMet) {
  const Output out("fixed-point", ReplaceInToml(SpacecraftControlToml(), "tau_i = \"previous\"",
                                                "tau_i = \"fixed_point\""));
  double worst = 0;
  int exact = 0;
  for (const auto& r : out.summary.rows) {
    if (std::stod(r.at("max_torque_error")) > kRealisable) continue;
    ++exact;
    const double d = MaxIdealDeviation(out.Series(r.at("initial"), r.at("case")));
    worst = std::max(worst, d);
    EXPECT_LE(d, kTracking) << r.at("initial") << " " << r.at("case");
  }
  ReportClaims("fixed_point_torque_exact_runs", exact);
  ReportClaims("fixed_point_largest_deviation_torque_exact", worst);
  EXPECT_GE(exact, 15);
}

// The chosen ρ follow the stated criterion (recomputed from rho_sweep.csv).
TEST_F(SpacecraftClaims, ChosenRhoFollowsTheCriterion) {
  std::map<std::string, std::map<double, std::pair<double, double>>> agg;  // objective, max rate
  std::map<std::string, double> chosen;
  for (const auto& r : out_->sweep.rows) {
    auto& e = agg[r.at("index")][std::stod(r.at("rho"))];
    e.first += std::stod(r.at("mean_condition_number")) / 2;  // two initial conditions
    e.second = std::max(e.second, std::stod(r.at("max_rate_norm")));
    if (r.at("chosen") == "yes") chosen[r.at("index")] = std::stod(r.at("rho"));
  }
  ASSERT_EQ(agg.size(), 7u);
  for (const auto& [index, rows] : agg) {
    double best_rho = -1, best = 1e300, least_rate = 1e300, least_rate_rho = -1;
    for (const auto& [rho, e] : rows) {
      if (e.second <= 1.0 && e.first < best) best = e.first, best_rho = rho;
      if (e.second < least_rate) least_rate = e.second, least_rate_rho = rho;
    }
    const double expect = best_rho >= 0 ? best_rho : least_rate_rho;
    ASSERT_TRUE(chosen.count(index)) << index;
    EXPECT_EQ(chosen[index], expect) << index;
    ReportClaims("chosen_rho_" + index, chosen[index]);
    for (const char* ic : {"I1", "I2"}) {
      const auto& row = out_->Row(ic, "lee-" + index);
      EXPECT_EQ(std::stod(row.at("rho")), chosen[index]) << "main case uses the chosen rho";
    }
  }
}

}  // namespace
}  // namespace cmglab::test
