// `sweep --shard slurm` (Slurm array variables → shard) and the folders `merge` accepts
// (experiments/runner/shard_sources.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "shard_sources.hpp"
#include "temp_dir.hpp"

namespace {
using cmglab::mc::ShardSpec;
using Env = std::map<std::string, std::string>;

ShardSpec Shard(const Env& env) {
  return cmglab::mc::SlurmArrayShard([&](const char* name) -> std::optional<std::string> {
    auto it = env.find(name);
    if (it == env.end()) return std::nullopt;
    return it->second;
  });
}

std::string Error(const Env& env) {
  try {
    Shard(env);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Env Array(int id, int min, int max, int count, int step = -1) {
  Env e = {{"SLURM_JOB_ID", "77"},
           {"SLURM_ARRAY_TASK_ID", std::to_string(id)},
           {"SLURM_ARRAY_TASK_MIN", std::to_string(min)}};
  if (max >= 0) e["SLURM_ARRAY_TASK_MAX"] = std::to_string(max);
  if (count >= 0) e["SLURM_ARRAY_TASK_COUNT"] = std::to_string(count);
  if (step >= 0) e["SLURM_ARRAY_TASK_STEP"] = std::to_string(step);
  return e;
}

TEST(SlurmShard, OneBasedArrayMapsTaskIdToShard) {
  for (int id = 1; id <= 3; ++id) {
    const ShardSpec s = Shard(Array(id, 1, 3, 3));
    EXPECT_EQ(s.index, id);
    EXPECT_EQ(s.count, 3);
  }
}

TEST(SlurmShard, ZeroBasedArrayAndMissingCountOrMax) {
  EXPECT_EQ(Shard(Array(0, 0, 4, -1)).index, 1);  // --array=0-4, no COUNT (older Slurm)
  EXPECT_EQ(Shard(Array(4, 0, 4, -1)).index, 5);
  EXPECT_EQ(Shard(Array(4, 0, 4, -1)).count, 5);
  EXPECT_EQ(Shard(Array(12, 10, -1, 4)).index, 3);  // COUNT only
  EXPECT_EQ(Shard(Array(12, 10, -1, 4)).count, 4);
}

TEST(SlurmShard, EvenlySpacedStepIsHonoured) {
  // --array=1-9:2 → ids 1, 3, 5, 7, 9: five shards.
  const ShardSpec s = Shard(Array(7, 1, 9, 5, 2));
  EXPECT_EQ(s.index, 4);
  EXPECT_EQ(s.count, 5);
  EXPECT_NE(Error(Array(4, 1, 9, 5, 2)).find("not on the array's step"), std::string::npos);
}

TEST(SlurmShard, IrregularArrayIsRejected) {
  // --array=1,2,5: MIN 1, MAX 5, COUNT 3 (step 1) is no range MIN-MAX.
  EXPECT_NE(Error(Array(2, 1, 5, 3)).find("not an evenly spaced range"), std::string::npos);
}

TEST(SlurmShard, OutsideSlurmOrNotAnArrayJob) {
  EXPECT_NE(Error({}).find("not inside a Slurm array job"), std::string::npos);
  EXPECT_NE(Error({{"SLURM_JOB_ID", "42"}}).find("Slurm job 42 is not an array job"),
            std::string::npos);
}

TEST(SlurmShard, MalformedOrInconsistentVariablesNameTheVariable) {
  Env e = Array(1, 1, 3, 3);
  e["SLURM_ARRAY_TASK_ID"] = "1x";
  EXPECT_NE(Error(e).find("SLURM_ARRAY_TASK_ID='1x'"), std::string::npos);
  e = Array(1, 1, 3, 3);
  e.erase("SLURM_ARRAY_TASK_MIN");
  EXPECT_NE(Error(e).find("SLURM_ARRAY_TASK_MIN is not set"), std::string::npos);
  EXPECT_NE(Error(Array(1, 1, -1, -1)).find("neither SLURM_ARRAY_TASK_MAX"), std::string::npos);
  EXPECT_NE(Error(Array(5, 1, 3, 3)).find("outside [MIN, MAX]"), std::string::npos);
  EXPECT_NE(Error(Array(2, 3, 1, 3)).find("MAX is below MIN"), std::string::npos);
  EXPECT_NE(Error(Array(1, 1, 3, 0)).find("shard count must be in"), std::string::npos);
  EXPECT_NE(Error(Array(1, 1, 3, 3, 0)).find("must be at least 1"), std::string::npos);
  EXPECT_EQ(Error(Array(5, 1, 3, 3)).rfind("--shard slurm: ", 0), 0u);  // one prefixed line
}

namespace fs = std::filesystem;
using cmglab::test::TempDir;

void MakeShard(const fs::path& d) {
  fs::create_directories(d);
  std::ofstream(d / "shard.toml") << "shard = 1\n";
}

TEST(MergeFolders, AcceptsShardFoldersAndSweepOutFolders) {
  TempDir t("shard-dirs");
  MakeShard(t.path() / "a" / "monte_carlo_shard_2_of_3");
  MakeShard(t.path() / "a" / "monte_carlo_shard_1_of_3");
  fs::create_directories(t.path() / "a" / ".monte_carlo_shard_3_of_3.staging-h-1");  // not a shard
  MakeShard(t.path() / "b" / "monte_carlo_shard_3_of_3");
  const auto got =
      cmglab::mc::ExpandShardFolders({t.path() / "a", t.path() / "b" / "monte_carlo_shard_3_of_3"});
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], t.path() / "a" / "monte_carlo_shard_1_of_3");
  EXPECT_EQ(got[1], t.path() / "a" / "monte_carlo_shard_2_of_3");
  EXPECT_EQ(got[2], t.path() / "b" / "monte_carlo_shard_3_of_3");
}

TEST(MergeFolders, RejectsAFolderWithoutShards) {
  TempDir t("shard-dirs");
  fs::create_directories(t.path() / "empty");
  try {
    cmglab::mc::ExpandShardFolders({t.path() / "empty"});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neither a shard folder"), std::string::npos);
  }
  EXPECT_THROW(cmglab::mc::ExpandShardFolders({t.path() / "missing"}), std::invalid_argument);
}

}  // namespace
