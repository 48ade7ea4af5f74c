// StagedDirectory and WriteFileAtomically (experiments/runner/staged_directory.cpp): a result is
// replaced whole, nothing of an earlier result is carried over, and the leftovers of a killed run
// are cleaned up (or, between the two renames of the fallback protocol, restored).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "output.hpp"
#include "temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using cmglab::test::ReadFile;
using cmglab::test::TempDir;

std::string Host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// The pid of a process that has exited.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return pid;
}

std::set<std::string> Names(const fs::path& d) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(d)) s.insert(e.path().filename().string());
  return s;
}

TEST(StagedDirectory, CommitReplacesTheWholeFolderAndCarriesNothingOver) {
  TempDir t("staged");
  {
    cmglab::StagedDirectory d(t.path(), "exp");
    d.WriteText("a.csv", "old\n");
    d.WriteText("fig.png", "old figure");
    d.Commit();
  }
  {
    cmglab::StagedDirectory d(t.path(), "exp");
    d.WriteText("a.csv", "new\n");
    EXPECT_EQ(ReadFile(t.path() / "exp" / "a.csv"), "old\n");  // not visible before Commit()
    d.Commit();
  }
  EXPECT_EQ(Names(t.path() / "exp"), (std::set<std::string>{"a.csv"}));  // no old fig.png
  EXPECT_EQ(ReadFile(t.path() / "exp" / "a.csv"), "new\n");
  EXPECT_EQ(Names(t.path()), (std::set<std::string>{"exp"}));  // no staging or old folder left
}

TEST(StagedDirectory, WithoutCommitNothingChanges) {
  TempDir t("staged");
  {
    cmglab::StagedDirectory d(t.path(), "exp");
    d.WriteText("a.csv", "1\n");
    d.Commit();
  }
  {
    cmglab::StagedDirectory d(t.path(), "exp");
    d.WriteText("a.csv", "2\n");
  }
  EXPECT_EQ(ReadFile(t.path() / "exp" / "a.csv"), "1\n");
  EXPECT_EQ(Names(t.path()), (std::set<std::string>{"exp"}));
}

TEST(StagedDirectory, StaleLeftoversOfDeadProcessesAreRemovedLiveOnesKept) {
  TempDir t("staged");
  const std::string dead = std::to_string(DeadPid()), live = std::to_string(::getppid());
  fs::create_directories(t.path() / "exp");
  for (const std::string& n :
       {".exp.staging-" + Host() + "-" + dead, ".exp.old-" + Host() + "-" + dead,
        ".exp.staging-" + Host() + "-" + live, ".exp.staging-otherhost-" + dead,
        ".expx.staging-" + Host() + "-" + dead})
    fs::create_directories(t.path() / n / "sub");
  cmglab::StagedDirectory d(t.path(), "exp");
  d.Commit();
  EXPECT_EQ(Names(t.path()), (std::set<std::string>{"exp", ".exp.staging-" + Host() + "-" + live,
                                                    ".exp.staging-otherhost-" + dead,
                                                    ".expx.staging-" + Host() + "-" + dead}));
}

TEST(StagedDirectory, InterruptedTwoRenameCommitIsRepaired) {
  // Killed between rename(exp, .exp.old-…) and rename(staging, exp): exp is missing.
  TempDir t("staged");
  const std::string dead = std::to_string(DeadPid());
  fs::create_directories(t.path() / (".exp.old-" + Host() + "-" + dead));
  std::ofstream(t.path() / (".exp.old-" + Host() + "-" + dead) / "a.csv") << "previous\n";
  fs::create_directories(t.path() / (".exp.staging-" + Host() + "-" + dead));
  cmglab::RemoveStaleLeftovers(t.path(), "exp");
  EXPECT_EQ(Names(t.path()), (std::set<std::string>{"exp"}));
  EXPECT_EQ(ReadFile(t.path() / "exp" / "a.csv"), "previous\n");
}

TEST(WriteFileAtomically, ReplacesTheFileAndLeavesNoTemporary) {
  TempDir t("staged");
  std::ofstream(t.path() / "EVALUATION.md") << "old";
  fs::create_directories(t.path() /
                         (".EVALUATION.md.staging-" + Host() + "-" + std::to_string(DeadPid())));
  cmglab::WriteFileAtomically(t.path() / "EVALUATION.md", "new");
  EXPECT_EQ(ReadFile(t.path() / "EVALUATION.md"), "new");
  EXPECT_EQ(Names(t.path()), (std::set<std::string>{"EVALUATION.md"}));
}

}  // namespace
