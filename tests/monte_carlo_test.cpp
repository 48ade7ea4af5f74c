// The Monte Carlo benchmark (experiments/runner/monte_carlo.hpp): results that do not depend on
// the thread count or on sharding, and clear errors for bad input. Its statistics and random
// streams (cmglab/stats/) are tested in stats_test.cpp.
#include "monte_carlo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "cmglab/solvers/registry.hpp"
#include "experiment_util.hpp"

namespace cmglab::test {
namespace {

namespace fs = std::filesystem;

// A small sweep: 10 runs × 4 cases × 300 steps (well under a second).
const std::string kSmall = R"(experiment = "monte_carlo"
cases = ["pinv", "lee-V3-th0.1", "sr", "lg"]

[monte_carlo]
runs = 10
seed = 7

[simulation]
dt = 0.002
duration = 0.6

[start]
max_condition_number = 10

[torque]
terms = 2
amplitude = [0.5, 1.5]

[summary]
bootstrap_resamples = 300
)";

const std::vector<std::string> kResultFiles = {"runs.csv", "summary.csv", "summary.md",
                                               "pairwise.csv"};

std::set<std::string> FileNames(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Every result file of a and b is equal byte for byte, and they hold the same files.
void ExpectSameResults(const fs::path& a, const fs::path& b, const std::string& what) {
  ASSERT_TRUE(fs::is_directory(a)) << a;
  ASSERT_TRUE(fs::is_directory(b)) << b;
  EXPECT_EQ(FileNames(a), FileNames(b)) << what;
  for (const auto& f : kResultFiles) {
    const std::string ta = ReadFile(a / f), tb = ReadFile(b / f);
    EXPECT_FALSE(ta.empty()) << f << " is empty (" << what << ")";
    EXPECT_TRUE(ta == tb) << f << " differs (" << what << ")";
  }
}

mc::SweepOptions Threads(int k) {
  mc::SweepOptions o;
  o.threads = k;
  return o;
}

mc::SweepOptions Shard(int i, int n) {
  mc::SweepOptions o;
  o.threads = 2;
  o.shard = mc::ShardSpec{i, n};
  return o;
}

fs::path ShardDir(const fs::path& out, int i, int n) {
  return out / ("monte_carlo_shard_" + std::to_string(i) + "_of_" + std::to_string(n));
}

class MonteCarloSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = tmp_.path() / "small.toml";
    WriteFile(file_, kSmall);
  }
  fs::path Sweep(const std::string& tag, const mc::SweepOptions& o) {
    const fs::path out = tmp_.path() / tag;
    mc::RunMonteCarloSweep(file_.string(), Quiet(out), o);
    return out;
  }
  TempDir tmp_{"monte-carlo"};
  fs::path file_;
};

TEST_F(MonteCarloSweep, WritesOneRowPerRunAndCase) {
  const fs::path dir = Sweep("one", Threads(2)) / "monte_carlo";
  const Csv runs = ReadCsv(dir / "runs.csv");
  ASSERT_EQ(runs.rows.size(), 40u) << "10 runs × 4 cases";
  EXPECT_EQ(runs.rows[0].at("run"), "0");
  EXPECT_EQ(runs.rows[0].at("case"), "pinv");
  EXPECT_EQ(runs.rows[5].at("run"), "1");
  EXPECT_EQ(runs.rows[5].at("case"), "lee-V3-th0.1");
  for (size_t i = 0; i < runs.rows.size(); ++i) {
    EXPECT_LE(runs.Num(i, "start_condition_number"), 10.0) << "row " << i << ": rejection bound";
    EXPECT_GE(runs.Num(i, "min_sigma3"), 0.0) << "row " << i;
    EXPECT_GT(runs.Num(i, "max_rate_norm"), 0.0) << "row " << i;
    for (int g = 1; g <= 4; ++g) {
      const double a = runs.Num(i, "gamma0_" + std::to_string(g));
      EXPECT_TRUE(a >= -M_PI && a <= M_PI) << "row " << i << ": gamma0 " << a;
    }
  }
  const Csv summary = ReadCsv(dir / "summary.csv");
  ASSERT_EQ(summary.rows.size(), 4u);
  // The summary's medians are the medians of runs.csv (type 7: mean of the middle two of 10).
  for (const auto& row : summary.rows) {
    std::vector<double> v;
    for (size_t i = 0; i < runs.rows.size(); ++i)
      if (runs.rows[i].at("case") == row.at("case")) v.push_back(runs.Num(i, "max_torque_error"));
    ASSERT_EQ(v.size(), 10u);
    std::sort(v.begin(), v.end());
    EXPECT_DOUBLE_EQ(std::stod(row.at("max_torque_error_median")), 0.5 * (v[4] + v[5]))
        << row.at("case");
    EXPECT_LE(std::stod(row.at("max_torque_error_ci_lo")),
              std::stod(row.at("max_torque_error_median")));
    EXPECT_GE(std::stod(row.at("max_torque_error_ci_hi")),
              std::stod(row.at("max_torque_error_median")));
  }
  const Csv pairwise = ReadCsv(dir / "pairwise.csv");
  EXPECT_EQ(pairwise.rows.size(), 3u * 6u) << "3 metrics × C(4, 2) pairs";
}

TEST_F(MonteCarloSweep, IdenticalFilesForOneTwoAndThreeThreads) {
  const fs::path one = Sweep("t1", Threads(1)) / "monte_carlo";
  const fs::path two = Sweep("t2", Threads(2)) / "monte_carlo";
  const fs::path three = Sweep("t3", Threads(3)) / "monte_carlo";
  ExpectSameResults(one, two, "1 vs 2 threads");
  ExpectSameResults(one, three, "1 vs 3 threads");
}

// Ipopt keeps process-wide state (MUMPS); its calls take one lock (solvers/ipopt). Without it this
// sweep died on two threads ("Attempt to DEALLOCATE unallocated 'load_flops'", issue 25).
TEST_F(MonteCarloSweep, IpoptCaseGivesTheSameFilesOnOneAndTwoThreads) {
  solvers::RegisterAll();
  const std::vector<std::string> backends = SteeringBackendNames();
  if (std::find(backends.begin(), backends.end(), "ipopt") == backends.end())
    GTEST_SKIP() << "Ipopt not compiled in";
  std::string text = kSmall;
  const std::string cases = R"(cases = ["pinv", "lee-V3-th0.1", "sr", "lg"])";
  text.replace(text.find(cases), cases.size(),
               R"(cases = ["lee-V3-ipopt", "pinv", "lee-V2-ipopt"])");
  text.replace(text.find("runs = 10"), 9, "runs = 6");
  WriteFile(file_, text);
  const fs::path one = Sweep("ipopt1", Threads(1)) / "monte_carlo";
  const fs::path two = Sweep("ipopt2", Threads(2)) / "monte_carlo";
  ExpectSameResults(one, two, "Ipopt cases, 1 vs 2 threads");
  EXPECT_EQ(ReadCsv(two / "runs.csv").rows.size(), 18u) << "6 runs × 3 cases";
}

// [monte_carlo] batch: pinv (the case with a batched kernel) four runs per loop, runs 8 and 9 and
// the other cases one by one; the files are the same bytes as the scalar sweep's, with the libm
// command and with the recurrence.
TEST_F(MonteCarloSweep, BatchedAndScalarSweepsWriteTheSameFiles) {
  for (const char* recurrence : {"false", "true"}) {
    for (const char* batch : {"1", "4", "\"auto\""}) {
      std::string text = kSmall;
      text.replace(text.find("seed = 7"), 8, std::string("seed = 7\nbatch = ") + batch);
      text.replace(text.find("terms = 2"), 9, std::string("terms = 2\nrecurrence = ") + recurrence);
      WriteFile(file_, text);
      Sweep(std::string("batch") + (batch[0] == '"' ? "auto" : batch) + recurrence, Threads(2));
    }
    const std::string r = recurrence;
    const fs::path one = tmp_.path() / ("batch1" + r) / "monte_carlo";
    ExpectSameResults(one, tmp_.path() / ("batch4" + r) / "monte_carlo", "batch 4, " + r);
    ExpectSameResults(one, tmp_.path() / ("batchauto" + r) / "monte_carlo", "batch auto, " + r);
  }
}

TEST_F(MonteCarloSweep, RegistryRunWritesTheSameFiles) {
  const fs::path out = tmp_.path() / "registry";
  const ExperimentReport rep = RunExperimentFile(file_.string(), Quiet(out));
  EXPECT_EQ(rep.kind, "monte_carlo");
  ExpectSameResults(Sweep("sweep", Threads(1)) / "monte_carlo", out / "monte_carlo",
                    "cmglab run vs cmglab sweep");
}

TEST_F(MonteCarloSweep, TheSeedMatters) {
  const fs::path a = Sweep("seed7", Threads(2)) / "monte_carlo";
  std::string text = kSmall;
  text.replace(text.find("seed = 7"), 8, "seed = 8");
  WriteFile(file_, text);
  const fs::path b = Sweep("seed8", Threads(2)) / "monte_carlo";
  EXPECT_NE(ReadFile(a / "runs.csv"), ReadFile(b / "runs.csv"));
}

TEST_F(MonteCarloSweep, MergedShardsEqualOneProcessByteForByte) {
  const fs::path one = Sweep("one", Threads(2)) / "monte_carlo";
  const fs::path parts = tmp_.path() / "parts";
  for (int i = 1; i <= 3; ++i) mc::RunMonteCarloSweep(file_.string(), Quiet(parts), Shard(i, 3));
  // Each shard holds its runs r (r mod 3 + 1 = i), a copy of the TOML and its shard number.
  const Csv s2 = ReadCsv(ShardDir(parts, 2, 3) / "runs.csv");
  ASSERT_EQ(s2.rows.size(), 3u * 4u) << "runs 1, 4, 7 × 4 cases";
  for (size_t i = 0; i < s2.rows.size(); ++i)
    EXPECT_EQ(std::stol(s2.rows[i].at("run")) % 3, 1) << "row " << i;
  EXPECT_EQ(ReadFile(ShardDir(parts, 2, 3) / "experiment.toml"), kSmall);
  // Merge in any order.
  const fs::path merged = tmp_.path() / "merged";
  mc::MergeMonteCarloShards({ShardDir(parts, 3, 3), ShardDir(parts, 1, 3), ShardDir(parts, 2, 3)},
                            Quiet(merged));
  ExpectSameResults(one, merged / "monte_carlo", "merged shards vs one process");
}

TEST_F(MonteCarloSweep, OneShardOfOneEqualsOneProcess) {
  const fs::path parts = tmp_.path() / "parts";
  mc::RunMonteCarloSweep(file_.string(), Quiet(parts), Shard(1, 1));
  const fs::path merged = tmp_.path() / "merged";
  mc::MergeMonteCarloShards({ShardDir(parts, 1, 1)}, Quiet(merged));
  ExpectSameResults(Sweep("one", Threads(1)) / "monte_carlo", merged / "monte_carlo", "1/1");
}

// merge must reject what does not add up to one sweep, with a message that says why.
class MonteCarloMergeErrors : public MonteCarloSweep {
 protected:
  void SetUp() override {
    MonteCarloSweep::SetUp();
    parts_ = tmp_.path() / "parts";
    for (int i = 1; i <= 3; ++i) mc::RunMonteCarloSweep(file_.string(), Quiet(parts_), Shard(i, 3));
  }
  void ExpectMergeError(const std::vector<fs::path>& dirs, const std::string& expect) {
    const fs::path out = tmp_.path() / "merged";
    try {
      mc::MergeMonteCarloShards(dirs, Quiet(out));
      ADD_FAILURE() << "expected a merge error containing '" << expect << "'";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(expect), std::string::npos) << "message: " << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
    }
    EXPECT_FALSE(fs::exists(out / "monte_carlo")) << "a failed merge writes nothing";
  }
  fs::path parts_;
};

TEST_F(MonteCarloMergeErrors, MissingShard) {
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(parts_, 3, 3)}, "missing shard 2/3");
}

TEST_F(MonteCarloMergeErrors, ShardGivenTwice) {
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(parts_, 2, 3), ShardDir(parts_, 2, 3),
                    ShardDir(parts_, 3, 3)},
                   "shard 2/3 is given twice");
}

TEST_F(MonteCarloMergeErrors, DifferentShardCounts) {
  mc::RunMonteCarloSweep(file_.string(), Quiet(parts_), Shard(2, 2));
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(parts_, 2, 2), ShardDir(parts_, 3, 3)},
                   "different shard counts");
}

TEST_F(MonteCarloMergeErrors, ShardsOfDifferentExperimentFiles) {
  std::string text = kSmall;
  text.replace(text.find("seed = 7"), 8, "seed = 9");
  const fs::path other = tmp_.path() / "other.toml";
  WriteFile(other, text);
  const fs::path elsewhere = tmp_.path() / "elsewhere";
  mc::RunMonteCarloSweep(other.string(), Quiet(elsewhere), Shard(2, 3));
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(elsewhere, 2, 3), ShardDir(parts_, 3, 3)},
                   "different experiment files");
}

TEST_F(MonteCarloMergeErrors, NotAShardFolder) {
  ExpectMergeError({tmp_.path()}, "not a Monte Carlo shard folder");
  ExpectMergeError({tmp_.path() / "no-such-folder"}, "not a folder");
}

TEST_F(MonteCarloMergeErrors, RowMissingFromAShard) {
  const fs::path csv = ShardDir(parts_, 2, 3) / "runs.csv";
  std::string text = ReadFile(csv);
  text.erase(text.rfind('\n', text.size() - 2) + 1);  // drop the last row (run 7, case lg)
  WriteFile(csv, text);
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(parts_, 2, 3), ShardDir(parts_, 3, 3)},
                   "run 7 of case 'lg' is missing");
}

TEST_F(MonteCarloMergeErrors, RowInTheWrongShard) {
  // Move a row of shard 1 (run 0) into shard 2.
  const std::string one = ReadFile(ShardDir(parts_, 1, 3) / "runs.csv");
  const size_t b = one.find('\n') + 1, e = one.find('\n', b) + 1;
  const fs::path csv = ShardDir(parts_, 2, 3) / "runs.csv";
  WriteFile(csv, ReadFile(csv) + one.substr(b, e - b));
  ExpectMergeError({ShardDir(parts_, 1, 3), ShardDir(parts_, 2, 3), ShardDir(parts_, 3, 3)},
                   "run 0 does not belong to this shard");
}

TEST(MonteCarloShardSpec, ParsesIOfN) {
  const mc::ShardSpec s = mc::ParseShardSpec("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  // Run r belongs to shard r mod n + 1.
  EXPECT_TRUE(mc::InShard(1, s));
  EXPECT_TRUE(mc::InShard(4, s));
  EXPECT_FALSE(mc::InShard(0, s));
  EXPECT_FALSE(mc::InShard(2, s));
}

TEST(MonteCarloShardSpec, RejectsBadSpecs) {
  for (const std::string bad :
       {"0/3", "4/3", "3", "a/3", "1/b", "1/0", "", "/", "1/3/3", "-1/3", " 1/3", "1.5/3"}) {
    try {
      mc::ParseShardSpec(bad);
      ADD_FAILURE() << "accepted --shard '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--shard '" + bad + "'"), std::string::npos)
          << "names the spec: " << e.what();
    }
  }
}

// Bad experiment files: one ConfigError naming file, line and key; nothing written.
struct BadToml {
  std::string name, text, expect;
};
void PrintTo(const BadToml& b, std::ostream* os) { *os << b.name; }
class MonteCarloBadToml : public ::testing::TestWithParam<BadToml> {};

TEST_P(MonteCarloBadToml, IsAConfigErrorAndWritesNothing) {
  const BadToml& b = GetParam();
  TempDir tmp("monte-carlo-bad-" + b.name);
  const fs::path file = tmp.path() / (b.name + ".toml");
  WriteFile(file, b.text);
  const fs::path out = tmp.path() / "out";
  ExpectConfigError([&] { mc::RunMonteCarloSweep(file.string(), Quiet(out), Threads(1)); }, file,
                    b.expect);
  EXPECT_FALSE(fs::exists(out / "monte_carlo"));
}

const std::string kHead = "experiment = \"monte_carlo\"\ncases = [\"pinv\"]\n";
const std::string kMc = "[monte_carlo]\nruns = 3\nseed = 1\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, MonteCarloBadToml,
    ::testing::Values(
        BadToml{"syntax", kHead + "[monte_carlo\nruns = 3\n", ":3:"},
        BadToml{"unknown_key", kHead + kMc + "[torque]\nterm = 3\n", "unknown key 'torque.term'"},
        BadToml{"unknown_table", kHead + kMc + "[torq]\nterms = 3\n", "unknown key 'torq'"},
        BadToml{"reversed_range", kHead + kMc + "[torque]\namplitude = [0.7, 0.2]\n",
                "key 'torque.amplitude': must be [lo, hi] with lo <= hi"},
        BadToml{"negative_frequency", kHead + kMc + "[torque]\nfrequency = [-1, 2]\n",
                "key 'torque.frequency': must lie within"},
        BadToml{"range_size", kHead + kMc + "[start]\nangle_deg = [-180]\n",
                "expected 2 numbers, got 1"},
        BadToml{"zero_runs", kHead + "[monte_carlo]\nruns = 0\nseed = 1\n",
                "key 'monte_carlo.runs': must be in [1,"},
        BadToml{"missing_seed", kHead + "[monte_carlo]\nruns = 3\n",
                "key 'monte_carlo.seed': missing"},
        BadToml{"missing_table", kHead, "key 'monte_carlo': missing"},
        BadToml{"start_bound", kHead + kMc + "[start]\nmax_condition_number = 0.5\n",
                "must be 0 (accept every start) or >= 1"},
        BadToml{"recurrence_not_bool", kHead + kMc + "[torque]\nrecurrence = 1\n",
                "key 'torque.recurrence': must be true or false"},
        BadToml{"batch_two", kHead + kMc + "batch = 2\n",
                "key 'monte_carlo.batch': expected \"auto\", 1 or 4 (got 2)"},
        BadToml{"batch_word", kHead + kMc + "batch = \"fast\"\n",
                "key 'monte_carlo.batch': expected \"auto\", 1 or 4 (got \"fast\")"},
        BadToml{"batch_bool", kHead + kMc + "batch = true\n", "key 'monte_carlo.batch'"},
        BadToml{"confidence", kHead + kMc + "[summary]\nconfidence = 1\n",
                "key 'summary.confidence': must be (0, 1)"},
        BadToml{"unknown_case", "experiment = \"monte_carlo\"\ncases = [\"pinv\", \"foo\"]\n" + kMc,
                "unknown steering law 'foo'"},
        BadToml{"other_kind", "experiment = \"torque_generation\"\ncases = [\"pinv\"]\n",
                "expected \"monte_carlo\""}),
    [](const ::testing::TestParamInfo<BadToml>& i) { return i.param.name; });

TEST(MonteCarloRepositoryFile, RunsQuick) {
  TempDir tmp("monte-carlo-repo");
  ExperimentContext ctx = Quiet(tmp.path(), /*quick=*/true);
  const ExperimentReport rep =
      RunExperimentFile((ExperimentsDir() / "monte_carlo.toml").string(), ctx);
  const Csv runs = ReadCsv(rep.dir / "runs.csv");
  const Csv summary = ReadCsv(rep.dir / "summary.csv");
  ASSERT_FALSE(summary.rows.empty());
  EXPECT_EQ(runs.rows.size(), summary.rows.size() * 16) << "quick_runs = 16 per case";
}

}  // namespace
}  // namespace cmglab::test
