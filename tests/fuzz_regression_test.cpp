// The fuzzers' contracts in the normal suite, without libFuzzer: every file of the seed corpora
// (tests/fuzz/corpus/<harness>/) and every finding the fuzzers made (tests/fuzz/regressions/
// <harness>/, each fixed) is run through the entry the harness calls (tests/fuzz/contracts.hpp),
// which must hold: a clean one-line error or success, no crash, no other exception. Seeds whose
// name says what they are must also be accepted or rejected accordingly, so a seed that no longer
// exercises what it was written for is noticed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/contracts.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kFuzzDir = fs::path(CMGLAB_TEST_SOURCE_DIR) / "tests" / "fuzz";

struct Input {
  std::string name;  // corpus/<harness>/<file> or regressions/<harness>/<file>
  std::string bytes;
};

// Every regular file of corpus/<harness>/ and regressions/<harness>/ (either may be absent), by
// name, so failures are reported in a stable order.
std::vector<Input> Inputs(const std::string& harness, const std::string& which) {
  std::vector<Input> v;
  const fs::path dir = kFuzzDir / which / harness;
  if (!fs::is_directory(dir)) return v;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename().string().front() == '.') continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    v.push_back({which + "/" + harness + "/" + e.path().filename().string(), s.str()});
  }
  std::sort(v.begin(), v.end(), [](const Input& a, const Input& b) { return a.name < b.name; });
  return v;
}

// What a harness's test replays: its seed corpus, then its regressions.
std::vector<Input> Replays(const std::string& harness) {
  std::vector<Input> v = Inputs(harness, "corpus");
  const std::vector<Input> found = Inputs(harness, "regressions");
  v.insert(v.end(), found.begin(), found.end());
  return v;
}

// How many of `inputs` are seeds (corpus/…).
std::size_t Seeds(const std::vector<Input>& inputs) {
  return std::count_if(inputs.begin(), inputs.end(),
                       [](const Input& in) { return in.name.rfind("corpus/", 0) == 0; });
}

bool Starts(const std::string& name, const std::string& harness, const std::string& prefix) {
  return name.rfind("corpus/" + harness + "/" + prefix, 0) == 0;
}

TEST(FuzzRegression, TomlInputsKeepTheContract) {
  const std::vector<Input> inputs = Replays("toml");
  ASSERT_GE(Seeds(inputs), 10u) << "seed corpus missing under " << kFuzzDir;
  for (const auto& in : inputs) {
    bool valid = false;
    EXPECT_EQ(cmglab::fuzz::TomlContract(in.bytes, &valid), "") << in.name;
    // real_*: a copy of an experiments/ file; min_*: a minimal file of one kind; bad_*: invalid.
    if (Starts(in.name, "toml", "real_") || Starts(in.name, "toml", "min_")) {
      EXPECT_TRUE(valid) << in.name << " should be a valid experiment file";
    }
    if (Starts(in.name, "toml", "bad_")) {
      EXPECT_FALSE(valid) << in.name << " should be rejected";
    }
  }
}

TEST(FuzzRegression, CliInputsKeepTheContract) {
  const std::vector<Input> inputs = Replays("cli");
  ASSERT_GE(Seeds(inputs), 10u) << "seed corpus missing under " << kFuzzDir;
  for (const auto& in : inputs) {
    int rc = -1;
    EXPECT_EQ(cmglab::fuzz::CliContract(in.bytes, &rc), "") << in.name;
    // Every seed is a call of eval, steer or singular: *_bad must fail with exit 2, the others
    // succeed.
    if (in.name.rfind("corpus/", 0) == 0) {
      const bool bad = in.name.size() >= 4 && in.name.substr(in.name.size() - 4) == "_bad";
      EXPECT_EQ(rc, bad ? 2 : 0) << in.name;
    }
  }
}

TEST(FuzzRegression, MergeCsvInputsKeepTheContract) {
  const std::vector<Input> inputs = Replays("merge_csv");
  ASSERT_GE(Seeds(inputs), 5u) << "seed corpus missing under " << kFuzzDir;
  for (const auto& in : inputs) {
    bool accepted = false;
    EXPECT_EQ(cmglab::fuzz::MergeCsvContract(in.bytes, &accepted), "") << in.name;
    // shard_*: a runs.csv written by `cmglab sweep --shard` for kMergeExperiment, so merge must
    // accept it (if the runs.csv columns change, regenerate them: tests/fuzz/README.md).
    if (Starts(in.name, "merge_csv", "shard_")) {
      EXPECT_TRUE(accepted) << in.name << " should be accepted";
    }
  }
}

// The contracts reject what they must: a check that cannot fail would let the replays above pass
// vacuously.
TEST(FuzzRegression, ContractsRejectBrokenInputsCleanly) {
  bool valid = true;
  EXPECT_EQ(cmglab::fuzz::TomlContract("experiment = [", &valid), "");
  EXPECT_FALSE(valid);
  int rc = -1;
  EXPECT_EQ(cmglab::fuzz::CliContract("eval\n--index\nV3\n--gamma-deg\n1,2,nan,4", &rc), "");
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(cmglab::fuzz::CliContract("run\nx.toml", &rc), "");  // not fuzzed: skipped
  EXPECT_EQ(rc, -1);
  bool accepted = true;
  EXPECT_EQ(cmglab::fuzz::MergeCsvContract(std::string(1, '\0') + "run,case\n0,pinv\n", &accepted),
            "");
  EXPECT_FALSE(accepted);
}

}  // namespace
