// `cmglab reproduce` runs experiments concurrently, each in its own `cmglab run` process
// (experiments/runner/reproduce.hpp). Its results must be bit for bit those of a serial run — the
// wall-clock timing columns aside — including a torque-generation file with Ipopt, Ceres and NLopt
// cases (Ipopt is not thread-safe: it stays in one process), and the progress reports.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "reproduce.hpp"

namespace {
namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every file under DIR by relative path; CSV files with the wall-clock columns removed.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    std::string text = ReadBytes(e.path());
    if (e.path().extension() == ".csv") {
      std::istringstream in(text);
      std::string line, out;
      std::vector<bool> keep;
      while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream ls(line);
        while (std::getline(ls, cell, ',')) cells.push_back(cell);
        if (keep.empty())
          for (const auto& c : cells) keep.push_back(c != "ns_per_step" && c != "mean_solve_us");
        for (size_t i = 0; i < cells.size(); ++i)
          if (i >= keep.size() || keep[i]) out += cells[i] + ",";
        out += "\n";
      }
      text = out;
    } else if (e.path().extension() == ".md" && rel.find("torque_generation") == 0) {
      continue;  // its table shows the timings; summary.csv holds every other number
    }
    s[rel] = text;
  }
  return s;
}

struct Files {
  fs::path root = fs::temp_directory_path() / ("cmglab_reproduce_" + std::to_string(::getpid()));
  std::vector<fs::path> tomls;
  Files() {
    fs::remove_all(root);
    fs::create_directories(root);
    tomls = {root / "tg.toml", root / "mc.toml", root / "sc.toml"};
    std::ofstream(tomls[0])
        << "experiment = \"torque_generation\"\n"
           "cases = [\"pinv\", \"lee-V3\", \"lee-V3-ipopt\", \"lee-V2-ipopt\", \"lee-V3-ceres\", "
           "\"lee-V3-nlopt\", \"sr\"]\n[simulation]\nduration = 0.5\n";
    std::ofstream(tomls[1]) << "experiment = \"monte_carlo\"\ncases = [\"pinv\", \"lee-V3\"]\n"
                               "[monte_carlo]\nruns = 6\nseed = 5\n[simulation]\nduration = 0.5\n"
                               "[summary]\nbootstrap_resamples = 50\n";
    std::ofstream(tomls[2])
        << "experiment = \"spacecraft_control\"\ncases = [\"pinv\", \"lee-V3\"]\n"
           "[simulation]\nduration = 2.0\n[rho_sweep]\nenabled = false\n"
           "[initial]\nnames = [\"I1\"]\nI1 = [0, -85, 0, 95]\n";
  }
  ~Files() { fs::remove_all(root); }
};

TEST(ReproduceProcesses, ConcurrentRunIsBitIdenticalToSerial) {
  Files f;
  cmglab::ExperimentContext serial{f.root / "serial", false, false, nullptr};
  cmglab::ExperimentContext parallel{f.root / "parallel", false, false, nullptr};
  const auto a = cmglab::RunExperimentProcesses(CMGLAB_BINARY, f.tomls, serial, 1);
  const auto b = cmglab::RunExperimentProcesses(CMGLAB_BINARY, f.tomls, parallel, 0);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].exit_status, 0) << a[i].file << ": " << a[i].log;
    ASSERT_EQ(b[i].exit_status, 0) << b[i].file << ": " << b[i].log;
    EXPECT_EQ(a[i].file, f.tomls[i]);
    EXPECT_NE(b[i].log.find("wrote"), std::string::npos) << b[i].log;
  }
  // Each child's CPU time is counted (the torque-generation run with its Ipopt cases takes tens
  // of ms), and the processes running at once do not share a count: the sum of the children's CPU
  // time is at most their summed wall time times the two cores, plus the sampling slack.
  double cpu = 0, wall = 0;
  for (const auto& r : b) {
    EXPECT_GT(r.cpu_seconds, 0.0) << r.file;
    cpu += r.cpu_seconds;
    wall += r.seconds;
  }
  EXPECT_LT(cpu, 2 * wall + 0.1);
  // The timing file round-trips into EVALUATION.md's section.
  cmglab::ReproduceTiming timing;
  timing.experiments = b;
  timing.benchmark_pass_s = 12.5;
  timing.total_s = 40.25;
  timing.load_at_start = 0.5;
  EXPECT_NE(cmglab::ReproduceTimingSection(f.root / "none").find("n/a"), std::string::npos);
  cmglab::WriteReproduceTiming(f.root / "timing", timing);
  const std::string section = cmglab::ReproduceTimingSection(f.root / "timing");
  EXPECT_NE(section.find(timing.Table()), std::string::npos) << section;
  EXPECT_NE(section.find("| tg.toml |"), std::string::npos) << section;
  EXPECT_NE(section.find("| benchmark pass | 12.5 |"), std::string::npos) << section;
  EXPECT_NE(section.find("load average 0.5 at"), std::string::npos) << section;
  const auto sa = Snapshot(serial.out_dir), sb = Snapshot(parallel.out_dir);
  EXPECT_GE(sa.size(), 10u);
  ASSERT_EQ(sa.size(), sb.size());
  for (const auto& [name, text] : sa) {
    ASSERT_TRUE(sb.count(name)) << name;
    EXPECT_TRUE(sb.at(name) == text)
        << name << " differs between the serial and the concurrent run";
  }
}

TEST(ReproduceProcesses, AFailingExperimentIsReportedAndTheOthersStillRun) {
  Files f;
  std::ofstream(f.tomls[1]) << "experiment = \"monte_carlo\"\ncases = [\"pinv\"]\nunknown_key = "
                               "1\n[monte_carlo]\nruns = 2\n";
  cmglab::ExperimentContext ctx{f.root / "out", true, false, nullptr};
  // The progress observer (what `cmglab reproduce` prints): one report per exit, in order of
  // exit, with the count done, the ones still running and the exit status of the one that ended.
  std::vector<size_t> done;
  std::vector<int> statuses;
  std::vector<size_t> running_after;
  const auto r = cmglab::RunExperimentProcesses(
      CMGLAB_BINARY, f.tomls, ctx, 2, [&](const cmglab::ProcessesStatus& st) {
        EXPECT_EQ(st.total, 3u);
        EXPECT_LE(st.running.size(), 2u) << "at most JOBS at once";
        if (!st.finished) return;
        done.push_back(st.done);
        statuses.push_back(st.finished->exit_status);
        running_after.push_back(st.running.size());
        EXPECT_GE(st.finished->seconds, 0.0);
        EXPECT_GE(st.elapsed_s, st.finished->seconds);
      });
  EXPECT_EQ(done, (std::vector<size_t>{1, 2, 3}));
  std::sort(statuses.begin(), statuses.end());
  EXPECT_EQ(statuses, (std::vector<int>{0, 0, 2}));
  ASSERT_EQ(running_after.size(), 3u);
  EXPECT_EQ(running_after.back(), 0u);
  EXPECT_EQ(r[0].exit_status, 0) << r[0].log;
  EXPECT_EQ(r[1].exit_status, 2) << r[1].log;
  EXPECT_NE(r[1].log.find("cmglab: error: " + f.tomls[1].string()), std::string::npos) << r[1].log;
  EXPECT_EQ(r[2].exit_status, 0) << r[2].log;
  EXPECT_FALSE(fs::exists(ctx.out_dir / "monte_carlo"));
}

// The children run at the niceness asked for them: a stand-in program records `nice` (the
// niceness it runs at) in a file named after its experiment.
TEST(ReproduceProcesses, EachChildRunsAtItsNiceness) {
  Files f;
  const fs::path program = f.root / "report_nice.sh";
  std::ofstream(program) << "#!/bin/sh\n# PROGRAM run FILE --out DIR\nmkdir -p \"$4\"\n"
                            "nice > \"$4/$(basename \"$2\").nice\"\n";
  fs::permissions(program, fs::perms::owner_all);
  cmglab::ExperimentContext ctx{f.root / "out", false, false, nullptr};
  const int base = ::getpriority(PRIO_PROCESS, 0);
  const auto r = cmglab::RunExperimentProcesses(program, f.tomls, ctx, 0, {}, {0, 7, 0});
  ASSERT_EQ(r.size(), 3u);
  std::vector<int> seen;
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(r[i].exit_status, 0) << r[i].log;
    seen.push_back(std::stoi(ReadBytes(ctx.out_dir / (f.tomls[i].filename().string() + ".nice"))));
  }
  EXPECT_EQ(seen, (std::vector<int>{base, std::min(base + 7, 19), base}));
  EXPECT_THROW(cmglab::RunExperimentProcesses(program, f.tomls, ctx, 0, {}, {1, 2}),
               std::invalid_argument);
}

// The previous reproduce's CPU times pick the one file at normal priority.
TEST(ReproduceProcesses, TheFileWithTheMostCpuTimeLastTimeKeepsNormalPriority) {
  Files f;
  const std::vector<fs::path> files = {"experiments/a.toml", "experiments/b.toml",
                                       "experiments/c.toml"};
  const int bg = cmglab::kBackgroundNiceness;
  const fs::path csv = f.root / "reproduce_timing.csv";
  EXPECT_EQ(cmglab::LongestFirstNiceness(files, csv), (std::vector<int>{0, 0, 0})) << "no file";
  std::ofstream(csv) << "experiment,wall_s,cpu_s\na.toml,90,5\nb.toml,20,9.5\nc.toml,30,1\n"
                        "benchmark pass,16,\ntotal,120,\nload_at_start,1,\n";
  EXPECT_EQ(cmglab::LongestFirstNiceness(files, csv), (std::vector<int>{bg, 0, bg}))
      << "the most CPU time, not the longest wall time";
  EXPECT_EQ(cmglab::LongestFirstNiceness({"x.toml", "y.toml"}, csv), (std::vector<int>{0, 0}))
      << "none of the files listed";
  std::ofstream(csv) << "experiment,wall_s\nb.toml,20\n";
  EXPECT_EQ(cmglab::LongestFirstNiceness(files, csv), (std::vector<int>{0, 0, 0})) << "no cpu_s";
  std::ofstream(csv) << "experiment,wall_s,cpu_s\nb.toml,\"20\n";
  EXPECT_EQ(cmglab::LongestFirstNiceness(files, csv), (std::vector<int>{0, 0, 0})) << "malformed";
}

}  // namespace
