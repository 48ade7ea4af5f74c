// The spacecraft_control experiment (experiments/spacecraft_control.toml): strict TOML, the files
// and columns it writes, --quick, and bit-reproducibility.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "experiment_util.hpp"

namespace cmglab::test {
namespace {

// Runs TOML text in a fresh folder (quick, no plots); returns the folder.
std::filesystem::path RunToml(const TempDir& dir, const std::string& text, bool quick = true) {
  const auto file = dir.path() / "sc.toml";
  WriteFile(file, text);
  RunExperimentFile(file.string(), Quiet(dir.path() / "out", quick));
  return dir.path() / "out" / "spacecraft_control";
}

std::string ErrorOf(const std::string& text) {
  TempDir dir("sc-error");
  try {
    RunToml(dir, text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SpacecraftExperiment, UnknownKeysAndBadValuesAreErrors) {
  const std::string base = SpacecraftControlToml();
  struct Bad {
    std::string from, to, expect;
  };
  const std::vector<Bad> bad = {
      {"K_P = 0.2", "K_P = 0.2\nK_I = 0.1", "controller.K_I"},
      {"[external_torque]", "[external_torque]\nbias = 1", "external_torque.bias"},
      {"inertia_model = \"paper\"", "inertia_model = \"rigid\"", "spacecraft.inertia_model"},
      {"tau_i = \"previous\"", "tau_i = \"implicit\"", "controller.tau_i"},
      {"gamma_ddot = \"previous\"", "gamma_ddot = \"exact\"", "controller.gamma_ddot"},
      {"criterion = \"mean_condition_number\"", "criterion = \"median\"", "rho_sweep.criterion"},
      {"names = [\"I1\", \"I2\"]", "names = [\"I1\", \"I3\"]", "initial.I3"},
      {"names = [\"I1\", \"I2\"]", "names = [\"I1\"]", "'I2'"},  // I2 unread / not listed
      {"I1 = [0, -85, 0, 95]", "I1 = [0, -85, 0]", "initial.I1"},
      {"\"pinv\",\n", "\"pinv\", \"bogus\",\n", "cases"},
      {"J_T_diag = [90, 70, 120]", "J_T_diag = [90, 0, 120]", "spacecraft.J_T_diag"},
      {"fig6_initial = \"I2\"", "fig6_initial = \"I9\"", "figures.fig6_initial"},
      {"tau_i_iterations = 3", "tau_i_iterations = 0", "controller.tau_i_iterations"},
      // gamma_ddot = "previous" diverges at small dt: refused, naming the replacements.
      {"dt = 0.1              #", "dt = 0.01 #",
       "unstable below dt = 0.05 s; use gamma_ddot = \"neglect\""},
      {"inertia_model = \"paper\"", "inertia_model = \"paper\"\nservo_step_tolerance = 1",
       "spacecraft.servo_step_tolerance"},
      {"inertia_model = \"paper\"", "inertia_model = \"paper\"\ncontrol_sampling = \"sampled\"",
       "spacecraft.control_sampling"},
      // The ideal loop (this TOML's default gimbal_servo) has no held command to sample.
      {"inertia_model = \"paper\"",
       "inertia_model = \"paper\"\ncontrol_sampling = \"zero_order_hold\"", "needs a gimbal servo"},
  };
  for (const auto& b : bad) {
    const std::string e = ErrorOf(ReplaceInToml(base, b.from, b.to));
    EXPECT_NE(e.find(b.expect), std::string::npos)
        << "replacing '" << b.from << "' should fail naming '" << b.expect << "', got: " << e;
  }
}

TEST(SpacecraftExperiment, QuickRunWritesTheFilesAndColumns) {
  TempDir dir("sc-quick");
  const auto out = RunToml(dir, SpacecraftControlToml());
  for (const char* f : {"summary.csv", "summary.md", "rho_sweep.csv", "series_I1_pinv.csv",
                        "series_I2_lee-V3.csv", "series_I1_lee-V1-rl0.5.csv"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const Csv summary = ReadCsv(out / "summary.csv");
  for (const char* col :
       {"initial", "case", "rho", "max_condition_number", "mean_condition_number", "max_rate_norm",
        "rms_tracking_error", "final_tracking_error", "momentum_drift"})
    EXPECT_NE(std::find(summary.header.begin(), summary.header.end(), col), summary.header.end())
        << "summary.csv lacks " << col;
  EXPECT_EQ(summary.rows.size(), 2u * 14u) << "2 initial conditions x 14 cases";
  const Csv s = ReadCsv(out / "series_I1_lee-V1.csv");
  const std::vector<std::string> want = {
      "t",        "omega1", "omega2", "omega3",           "omega_e1", "omega_e2",
      "omega_e3", "gamma1", "gamma2", "gamma3",           "gamma4",   "rate1",
      "rate2",    "rate3",  "rate4",  "condition_number", "rate_norm"};
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(s.header.at(i), want[i]);
  ASSERT_EQ(s.rows.size(), 201u) << "--quick: 20 s at dt = 0.1 s, t = 0 and t = 20 included";
  EXPECT_DOUBLE_EQ(s.Num(200, "t"), 20.0);
  // docs/paper.md#cluster-model: I1 starts near-singular.
  EXPECT_NEAR(s.Num(0, "condition_number"), 45.7, 0.05) << "I1 starts near-singular";
  EXPECT_DOUBLE_EQ(s.Num(0, "omega2"), 0.05);
  const std::string md = ReadFile(out / "summary.md");
  for (const char* part : {"## rho sweep", "## The paper's claims, measured", "tau_i in eq. (25)"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
}

TEST(SpacecraftExperiment, ResultsAreBitReproducible) {
  TempDir a("sc-repro-a"), b("sc-repro-b");
  const auto out_a = RunToml(a, SpacecraftControlToml()),
             out_b = RunToml(b, SpacecraftControlToml());
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(out_a))
    names.insert(e.path().filename().string());
  ASSERT_GT(names.size(), 20u);
  for (const auto& n : names)
    EXPECT_EQ(ReadFile(out_a / n), ReadFile(out_b / n)) << n << " differs between two runs";
}

TEST(SpacecraftExperiment, ExternalTorqueAndConsistentModelRun) {
  TempDir dir("sc-torque");
  std::string t =
      ReplaceInToml(SpacecraftControlToml(), "amplitude = [0, 0, 0]", "amplitude = [0.5, 0, 0]");
  t = ReplaceInToml(t, "frequency = [0, 0, 0]", "frequency = [0.05, 0, 0]");
  t = ReplaceInToml(t, "inertia_model = \"paper\"", "inertia_model = \"consistent\"");
  t = ReplaceInToml(t, "enabled = true", "enabled = false");
  const auto out = RunToml(dir, t);
  EXPECT_FALSE(std::filesystem::exists(out / "rho_sweep.csv"));
  const Csv s = ReadCsv(out / "summary.csv");
  const auto& r = s.Find("case", "pinv");
  EXPECT_EQ(r.at("omega_deviation_ideal"), "nan") << "no closed form with an external torque";
  EXPECT_EQ(r.at("inertia_model"), "consistent");
  EXPECT_EQ(s.Find("case", "lee-V2").at("rho"), "1") << "without the sweep, [law] rho";
}

// The finding of a new user: a servo run with a continuous controller whose error control fails
// (unresolved_substeps > 0) printed nothing but the count. Now each such run is a warning in the
// report (the CLI prints it on stderr) and in summary.md, naming the case, the initial condition,
// the count and the setting that avoids it; the servo's default sampling is the held one, which
// conserves and warns of nothing.
std::string ServoToml(const std::string& sampling_line) {
  std::string t = ReplaceInToml(
      SpacecraftControlToml(), "inertia_model = \"paper\"",
      "inertia_model = \"consistent\"\ngimbal_servo = \"first_order\"" + sampling_line);
  t = ReplaceInToml(t, "enabled = true", "enabled = false");
  // The paper's four cases (the others slide longer at I2's singular passes: 20 s of test time).
  for (const char* row : {"\"lee-V4\", \"lee-V5\", \"lee-V6\", \"lee-V7\",",
                          "\"sr\", \"gsr\", \"sda\", \"lg\",", "\"pinv-rl0.5\", \"lee-V1-rl0.5\","})
    t = ReplaceInToml(t, row, "");
  return t;
}

TEST(SpacecraftExperiment, ServoRunWhoseErrorControlFailsWarns) {
  TempDir dir("sc-servo-warn");
  const auto file = dir.path() / "sc.toml";
  WriteFile(file, ServoToml("\ncontrol_sampling = \"continuous\""));
  const ExperimentReport rep = RunExperimentFile(file.string(), Quiet(dir.path() / "out", true));
  const auto out = dir.path() / "out" / "spacecraft_control";
  const Csv csv = ReadCsv(out / "summary.csv");
  const std::string md = ReadFile(out / "summary.md");
  int unresolved_runs = 0;
  for (const auto& row : csv.rows) {
    const std::string n = row.at("unresolved_substeps");
    const std::string named = "case " + row.at("case") + " from " + row.at("initial") + ": " + n;
    const bool warned = std::any_of(rep.warnings.begin(), rep.warnings.end(),
                                    [&](auto& w) { return w.rfind(named + " of ", 0) == 0; });
    EXPECT_EQ(warned, n != "0") << named;
    EXPECT_EQ(md.find("- " + named + " of ") != std::string::npos, n != "0") << named;
    unresolved_runs += n != "0";
  }
  ASSERT_GT(unresolved_runs, 0) << "this setting is the finding: lee-V1 from I2 slides";
  EXPECT_EQ(static_cast<int>(rep.warnings.size()), unresolved_runs);
  EXPECT_NE(md.find("## Warnings"), std::string::npos);
  for (const auto& w : rep.warnings)
    EXPECT_NE(w.find("control_sampling = \"zero_order_hold\""), std::string::npos) << w;
}

TEST(SpacecraftExperiment, ServoDefaultsToTheHeldCommandWhichConserves) {
  TempDir dir("sc-servo-default");
  const auto file = dir.path() / "sc.toml";
  WriteFile(file, ServoToml(""));  // control_sampling left to its default
  const ExperimentReport rep = RunExperimentFile(file.string(), Quiet(dir.path() / "out", true));
  const auto out = dir.path() / "out" / "spacecraft_control";
  EXPECT_TRUE(rep.warnings.empty()) << rep.warnings.front();
  EXPECT_NE(ReadFile(out / "summary.md").find("zero-order hold"), std::string::npos);
  for (const auto& row : ReadCsv(out / "summary.csv").rows) {
    EXPECT_EQ(row.at("unresolved_substeps"), "0") << row.at("case") << " " << row.at("initial");
    EXPECT_EQ(row.at("law_evaluations"), std::to_string(std::stol(row.at("steps")) + 1 + 3))
        << "one law evaluation per row t_k (plus three at t = 0): the held command";
    EXPECT_LT(std::stod(row.at("momentum_drift")), 1e-9)
        << row.at("case") << " " << row.at("initial");
  }
}

}  // namespace
}  // namespace cmglab::test
