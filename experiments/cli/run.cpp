// cmglab run FILE --out DIR [--quick] [--no-plots] [--threads T]
// cmglab reproduce --out DIR [--quick] [--no-plots] [--jobs J]  — every experiments/*.toml, each
// in its own `cmglab run` process, J at a time (experiments/runner/reproduce.hpp)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "../runner/benchmark_pass.hpp"
#include "../runner/evaluation.hpp"
#include "../runner/experiment.hpp"
#include "../runner/output.hpp"
#include "../runner/reproduce.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cmglab::cli {

namespace {
struct RunArgs {
  std::string file, out;
  bool quick = false, no_plots = false, evaluation_only = false;
  int threads = 0, jobs = 0;
};

// --out (required), --quick, --no-plots, and the count option `count` (>= 0): run and reproduce.
void AddOutputOptions(CLI::App* cmd, RunArgs* a, const std::string& out_help,
                      const std::string& quick_help, const std::string& count, int* count_value,
                      const std::string& count_help) {
  cmd->add_option("--out", a->out, out_help)->required();
  cmd->add_flag("--quick", a->quick, quick_help);
  cmd->add_flag("--no-plots", a->no_plots, "skip the figures");
  cmd->add_option(count, *count_value, count_help)->check(CLI::NonNegativeNumber);
}
}  // namespace

Action AddRun(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one experiment file");
  cmd->add_option("file", a->file, "experiment TOML file")->required();
  AddOutputOptions(cmd, a.get(), "output directory (DIR/<experiment>/ is written)",
                   "reduced horizon (smoke test)", "--threads", &a->threads,
                   "threads for the cases of an experiment that runs them concurrently "
                   "(0: one per hardware thread; results do not depend on it)");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    ExperimentContext ctx{a->out, a->quick, !a->no_plots, &std::cerr, a->threads};
    PrintReport(RunExperimentFile(a->file, ctx));
    return 0;
  };
}

namespace {
// Progress on stderr: a bar on a terminal, plain lines otherwise.
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(::isatty(2)) {}
  void Step(const std::string& what) {
    ++done_;
    if (tty_) {
      const int width = 30, filled = width * (done_ - 1) / total_;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                << done_ << "/" << total_ << " " << what << "\033[K" << std::flush;
    } else {
      std::cerr << "cmglab: [" << done_ << "/" << total_ << "] " << what << std::endl;
    }
  }
  void Line(const std::string& s) {
    if (tty_) std::cerr << "\r\033[K";
    std::cerr << s << std::endl;
  }
  // The experiments' processes (reproduce): a line for each one that exits; on a terminal also
  // one updating line (done, running, elapsed), otherwise a plain status line every 30 s.
  void Processes(const ProcessesStatus& st) {
    std::string running;
    for (const auto& f : st.running) running += (running.empty() ? "" : ", ") + f.stem().string();
    const std::string status = std::to_string(st.done) + "/" + std::to_string(st.total) +
                               " done, running: " + (running.empty() ? "-" : running) + ", " +
                               Clock(st.elapsed_s) + " elapsed";
    if (st.finished) {
      last_plain_ = st.elapsed_s;
      Line("cmglab: " + st.finished->file.filename().string() +
           (st.finished->exit_status == 0 ? " done" : " failed") + " in " +
           Clock(st.finished->seconds) + (tty_ ? "" : "; " + status));
    } else if (!tty_ && st.elapsed_s - last_plain_ < 30) {
      return;
    } else if (!tty_) {
      last_plain_ = st.elapsed_s;
      Line("cmglab: " + status);
      return;
    }
    if (tty_) std::cerr << "\r  " << status << "\033[K" << std::flush;
  }

 private:
  static std::string Clock(double s) {
    const long t = static_cast<long>(s + 0.5);
    const std::string sec = std::to_string(t % 60);
    return std::to_string(t / 60) + ":" + (sec.size() < 2 ? "0" : "") + sec;
  }

  int total_, done_ = 0;
  bool tty_;
  double last_plain_ = 0;
};
// Every experiments/*.toml, sorted.
std::vector<std::filesystem::path> ExperimentFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(DataDir() / "experiments"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// LongestFirstNiceness from the output folder's last timing, unless they run one at a time.
std::vector<int> ReproduceNiceness(const std::vector<std::filesystem::path>& files,
                                   const std::filesystem::path& out, int jobs) {
  if (jobs == 1) return std::vector<int>(files.size(), 0);
  return LongestFirstNiceness(files, out / "reproduce_timing.csv");
}

// The first progress step: how many experiments, how many at once, and which one keeps normal
// priority (the one that took the most CPU time last time; the others yield to it).
std::string ExperimentsStep(const std::vector<std::filesystem::path>& files, int jobs,
                            const std::vector<int>& niceness) {
  std::string step = std::to_string(files.size()) + " experiments, " +
                     (jobs > 0 ? std::to_string(jobs) : std::string("all")) + " at a time";
  if (files.size() < 2 || std::count(niceness.begin(), niceness.end(), 0) != 1) return step;
  const auto i = std::find(niceness.begin(), niceness.end(), 0) - niceness.begin();
  return step + "; " + files[i].filename().string() +
         " at normal priority, the others at niceness " + std::to_string(kBackgroundNiceness) +
         " (most CPU time in the last reproduce)";
}
}  // namespace

Action AddReproduce(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run every experiment under experiments/, a benchmark pass, and write EVALUATION.md");
  AddOutputOptions(cmd, a.get(), "output directory, e.g. results",
                   "reduced horizons and benchmark times (smoke test)", "--jobs", &a->jobs,
                   "experiments run at once, each in its own process (0: all of them; 1: one "
                   "after another); the results do not depend on it");
  cmd->add_flag("--evaluation-only", a->evaluation_only,
                "run no experiment: rebuild EVALUATION.md from the results already in --out and a "
                "new benchmark pass");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const std::vector<std::filesystem::path> files =
        a->evaluation_only ? std::vector<std::filesystem::path>{} : ExperimentFiles();
    Progress progress(3);
    ExperimentContext ctx{a->out, a->quick, !a->no_plots, nullptr};
    int failed = 0;
    const std::vector<int> niceness = ReproduceNiceness(files, a->out, a->jobs);
    progress.Step(ExperimentsStep(files, a->jobs, niceness));
    // Each experiment is `cmglab run FILE` in a child process: concurrent, and bit for bit what a
    // serial run writes. The benchmark pass runs afterwards, alone, so its timings are undisturbed.
    ReproduceTiming timing;
    double load[1] = {-1};
    if (::getloadavg(load, 1) == 1) timing.load_at_start = load[0];
    const auto t0 = std::chrono::steady_clock::now();
    const auto results = RunExperimentProcesses(
        std::filesystem::read_symlink("/proc/self/exe"), files, ctx, a->jobs,
        [&progress](const ProcessesStatus& st) { progress.Processes(st); }, niceness);
    timing.experiments = results;
    for (const ExperimentProcess& r : results) {
      std::istringstream log(r.log);
      for (std::string line; std::getline(log, line);) progress.Line(line);
      if (r.exit_status != 0) {
        ++failed;
        progress.Line("cmglab: error: " + r.file.filename().string() + ": `cmglab run` exited " +
                      std::to_string(r.exit_status));
      }
    }
    progress.Step("benchmark pass");
    const auto bench_start = std::chrono::steady_clock::now();
    BenchmarkPass bench;
    try {
      bench = RunBenchmarkPass(a->quick);
    } catch (const std::exception& e) {
      ++failed;
      progress.Line(std::string("cmglab: error: benchmark pass: ") + e.what());
    }
    const auto t1 = std::chrono::steady_clock::now();
    timing.benchmark_pass_s = std::chrono::duration<double>(t1 - bench_start).count();
    timing.total_s = std::chrono::duration<double>(t1 - t0).count();
    if (!a->evaluation_only) {
      try {
        WriteReproduceTiming(a->out, timing);
      } catch (const std::exception& e) {
        ++failed;
        progress.Line(std::string("cmglab: error: reproduce_timing.csv: ") + e.what());
      }
    }
    progress.Step("EVALUATION.md");
    try {
      WriteEvaluation(a->out, bench);
      progress.Line("cmglab: wrote " + (std::filesystem::path(a->out) / "EVALUATION.md").string());
    } catch (const std::exception& e) {
      ++failed;
      progress.Line(std::string("cmglab: error: evaluation: ") + e.what());
    }
    if (!a->evaluation_only) {
      std::istringstream table(timing.Table());
      for (std::string line; std::getline(table, line);) progress.Line(line);
    }
    progress.Line("cmglab: reproduce: " + std::to_string(files.size() + 2 - failed) + " of " +
                  std::to_string(files.size() + 2) + " steps succeeded (" +
                  std::to_string(files.size()) + " experiments, benchmark pass, EVALUATION.md)");
    return failed ? 1 : 0;
  };
}

}  // namespace cmglab::cli
