// `cmglab reproduce`: every experiment file in its own process, several at once.
//
// The experiments are independent, so they run concurrently — each as `PROGRAM run FILE --out DIR`
// in a child process. A process per experiment keeps what is not thread-safe (Ipopt 3.11 and its
// sequential MUMPS) apart, and gives every experiment exactly the code path of `cmglab run`, so
// each result is bit for bit the one a serial run writes (the wall-clock timing columns aside).
// The caller runs the benchmark pass afterwards, alone, so that its timings are not disturbed.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace cmglab {

struct ExperimentProcess {
  std::filesystem::path file;
  int exit_status = -1;  // of `PROGRAM run FILE …`; -1 if it could not start or died of a signal
  std::string log;       // what it wrote on stderr
  double seconds = 0;    // its wall time
  // CPU time (user + system) of the child and of the processes it waited for (its plot scripts),
  // from wait4's resource usage.
  double cpu_seconds = 0;
};

// What RunExperimentProcesses reports while it runs, for a progress display: after every exit,
// and about once a second in between (a tick).
struct ProcessesStatus {
  size_t total = 0, done = 0;
  std::vector<std::filesystem::path> running;   // the files running now, in the order of FILES
  double elapsed_s = 0;                         // since RunExperimentProcesses was called
  const ExperimentProcess* finished = nullptr;  // the one that just exited; nullptr in a tick
};
using ProcessesObserver = std::function<void(const ProcessesStatus&)>;

// Runs `PROGRAM run FILE --out CTX.out_dir [--quick] [--no-plots]` for each of FILES, at most JOBS
// at once (JOBS <= 0: all at once). Returns when every child has exited, in the order of FILES.
// The children are registered with the interrupt handling (interrupt.hpp): an interrupted
// reproduce stops them, and each leaves its previous complete result. OBSERVE, if set, is called
// on the calling thread as ProcessesStatus says.
// NICENESS, if not empty, holds one niceness increment per file for its child (nice(2); the
// plot scripts it starts inherit it).
std::vector<ExperimentProcess> RunExperimentProcesses(
    const std::filesystem::path& program, const std::vector<std::filesystem::path>& files,
    const ExperimentContext& ctx, int jobs, const ProcessesObserver& observe = {},
    const std::vector<int>& niceness = {});

// The niceness increments `cmglab reproduce` gives its children: 0 for the file that took the
// most CPU time in the previous reproduce (PREVIOUS, its reproduce_timing.csv), so that its serial
// part (steering_benchmarks' Ipopt solves, which run one at a time) is not slowed by the others;
// kBackgroundNiceness for the other files. All 0 if PREVIOUS is missing, unreadable or malformed or
// lists none of FILES (by file name). CPU time, unlike wall time, does not depend on the
// priorities, so the choice is stable from one run to the next. Only the timings depend on it.
inline constexpr int kBackgroundNiceness = 19;
std::vector<int> LongestFirstNiceness(const std::vector<std::filesystem::path>& files,
                                      const std::filesystem::path& previous);

// The timing of one reproduce: per experiment process its wall and CPU time, the benchmark pass's
// wall time, the whole wall time and the 1-minute load average when it started. Written as
// DIR/reproduce_timing.csv (experiment, wall_s, cpu_s; then the rows "benchmark pass", "total"
// and "load_at_start") for EVALUATION.md's timing section, and printed as a table at the end.
struct ReproduceTiming {
  std::vector<ExperimentProcess> experiments;
  double benchmark_pass_s = 0, total_s = 0, load_at_start = -1;
  std::string Table() const;  // the Markdown table of the section
};
void WriteReproduceTiming(const std::filesystem::path& dir, const ReproduceTiming& t);
// The "Timing" section of EVALUATION.md from DIR/reproduce_timing.csv; a line saying there is none
// if the file is missing (reproduce --evaluation-only keeps the last full run's file).
std::string ReproduceTimingSection(const std::filesystem::path& dir);

}  // namespace cmglab
