// Bad experiment files are one clear error naming file, line and key — and write nothing.
#include <gtest/gtest.h>

#include "experiment_util.hpp"

namespace cmglab::test {
namespace {

struct BadFile {
  std::string name, text, expect_in_message;
};

class BadExperimentFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadExperimentFile, IsAConfigErrorAndWritesNothing) {
  const BadFile& b = GetParam();
  TempDir tmp("badcfg-" + b.name);
  const auto file = tmp.path() / (b.name + ".toml");
  WriteFile(file, b.text);
  const auto out = tmp.path() / "out";
  ExpectConfigError([&] { RunExperimentFile(file.string(), Quiet(out, true)); }, file,
                    b.expect_in_message);
  EXPECT_FALSE(std::filesystem::exists(out / "index_comparison"));
  EXPECT_FALSE(std::filesystem::exists(out / "torque_generation"));
}

const std::string kTorque = "experiment = \"torque_generation\"\ncases = [\"pinv\"]\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadExperimentFile,
    ::testing::Values(
        BadFile{"syntax", "experiment = \"index_comparison\"\n[trajectory\nt_end = 1\n", ":2:"},
        BadFile{"unknown_key", "experiment = \"index_comparison\"\n\n[trajectory]\nt_ned = 1.0\n",
                ":4:1: unknown key 'trajectory.t_ned'"},
        BadFile{"unknown_top_key", kTorque + "colour = 3\n", ":3:"},
        BadFile{"range", "experiment = \"index_comparison\"\n[trajectory]\ndt = -0.5\n",
                ":3:6: key 'trajectory.dt': must be > 0"},
        BadFile{"beta", "experiment = \"index_comparison\"\n[array]\nbeta_deg = 90\n",
                "key 'array.beta_deg'"},
        BadFile{"array", "experiment = \"index_comparison\"\n[array]\nname = \"hexagon\"\n",
                "unknown array 'hexagon'"},
        BadFile{"type", "experiment = \"index_comparison\"\n[trajectory]\nt_end = \"ten\"\n",
                "key 'trajectory.t_end': must be a number"},
        BadFile{"experiment", "experiment = \"nope\"\n", "unknown experiment 'nope'"},
        BadFile{"missing_kind", "[trajectory]\n", "key 'experiment': missing"},
        BadFile{"case_law", "experiment = \"torque_generation\"\ncases = [\"warp-V1\"]\n",
                "unknown steering law 'warp'"},
        BadFile{"case_token", "experiment = \"torque_generation\"\ncases = [\"lee-V9\"]\n",
                "unknown token 'V9'"},
        BadFile{"case_twice", "experiment = \"torque_generation\"\ncases = [\"sr\", \"sr\"]\n",
                "listed twice"},
        BadFile{"gamma0_size", kTorque + "[simulation]\ngamma0_deg = [0, 0, 0]\n",
                "expected 4 numbers, got 3"},
        BadFile{"nan", kTorque + "[law]\nc = nan\n", "key 'law.c': must be finite"}),
    [](const auto& p) { return p.param.name; });

TEST(ExperimentFile, MissingFileIsAConfigError) {
  EXPECT_THROW(RunExperimentFile("/nonexistent/dir/x.toml", Quiet("/tmp/never")), ConfigError);
  EXPECT_FALSE(std::filesystem::exists("/tmp/never"));
}

// A failed run leaves an earlier result untouched (outputs are replaced atomically).
TEST(ExperimentFile, FailedRunKeepsPreviousResult) {
  TempDir tmp("keep");
  const auto good = tmp.path() / "good.toml";
  WriteFile(good, "experiment = \"index_comparison\"\n[trajectory]\nt_end = 0.1\n");
  RunExperimentFile(good.string(), Quiet(tmp.path() / "out"));
  const std::string before = ReadFile(tmp.path() / "out" / "index_comparison" / "summary.csv");
  ASSERT_FALSE(before.empty());
  const auto bad = tmp.path() / "bad.toml";
  WriteFile(bad, "experiment = \"index_comparison\"\n[trajectory]\nt_end = 0.1\nbogus = 1\n");
  EXPECT_THROW(RunExperimentFile(bad.string(), Quiet(tmp.path() / "out")), ConfigError);
  EXPECT_EQ(ReadFile(tmp.path() / "out" / "index_comparison" / "summary.csv"), before);
  for (const auto& e : std::filesystem::directory_iterator(tmp.path() / "out"))
    EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace cmglab::test
