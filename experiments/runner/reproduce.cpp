#include "reproduce.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "interrupt.hpp"
#include "output.hpp"

namespace cmglab {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  size_t index = 0;
  std::filesystem::path log;
  Clock::time_point start;
};

double Seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

ProcessesStatus Status(const std::vector<ExperimentProcess>& out, size_t done,
                       const std::map<pid_t, Child>& running, Clock::time_point start) {
  ProcessesStatus st;
  st.total = out.size();
  st.done = done;
  std::vector<size_t> idx;
  for (const auto& [pid, c] : running) idx.push_back(c.index);
  std::sort(idx.begin(), idx.end());
  for (size_t i : idx) st.running.push_back(out[i].file);
  st.elapsed_s = Seconds(start, Clock::now());
  return st;
}

std::filesystem::path LogPath(size_t i) {
  return std::filesystem::temp_directory_path() /
         ("cmglab-reproduce-" + std::to_string(::getpid()) + "-" + std::to_string(i) + ".log");
}

// Starts one child; returns its pid, or -1.
pid_t Start(const std::filesystem::path& program, const std::filesystem::path& file,
            const ExperimentContext& ctx, const std::filesystem::path& log, int niceness) {
  std::vector<std::string> argv = {program.string(), "run", file.string(), "--out",
                                   ctx.out_dir.string()};
  if (ctx.quick) argv.push_back("--quick");
  if (!ctx.plots) argv.push_back("--no-plots");
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // Child: stderr to the log, nothing on stdout.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int null = ::open("/dev/null", O_WRONLY);
  if (fd < 0 || null < 0 || ::dup2(fd, 2) < 0 || ::dup2(null, 1) < 0) ::_exit(126);
  // Raising the niceness cannot fail for lack of privilege; if it fails anyway, only the timing
  // suffers.
  if (niceness != 0 && ::nice(niceness) == -1) errno = 0;
  UnblockInterruptSignals();
  ::execv(a[0], a.data());
  ::_exit(127);
}

std::string ReadAndRemove(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::error_code ec;
  std::filesystem::remove(p, ec);
  return ss.str();
}

}  // namespace

std::vector<ExperimentProcess> RunExperimentProcesses(
    const std::filesystem::path& program, const std::vector<std::filesystem::path>& files,
    const ExperimentContext& ctx, int jobs, const ProcessesObserver& observe,
    const std::vector<int>& niceness) {
  if (!niceness.empty() && niceness.size() != files.size())
    throw std::invalid_argument("reproduce: one niceness per experiment file expected");
  std::vector<ExperimentProcess> out(files.size());
  for (size_t i = 0; i < files.size(); ++i) out[i].file = files[i];
  const size_t limit = jobs > 0 ? static_cast<size_t>(jobs) : files.size();
  std::map<pid_t, Child> running;
  size_t next = 0, done = 0;
  const Clock::time_point start = Clock::now();
  Clock::time_point last_report = start;
  while (next < files.size() || !running.empty()) {
    while (next < files.size() && running.size() < limit) {
      const std::filesystem::path log = LogPath(next);
      {
        auto lock = LockCleanup();  // RegisterCleanup wants it held; RegisterChild takes it
        RegisterCleanup(log);
      }
      const pid_t pid =
          Start(program, files[next], ctx, log, niceness.empty() ? 0 : niceness[next]);
      if (pid > 0) RegisterChild(pid);
      if (pid < 0) {
        out[next].log = "could not start " + program.string() + ": fork failed";
        ++done;
      } else {
        running[pid] = Child{next, log, Clock::now()};
      }
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    struct rusage usage {};
    // Polled, so that the observer gets its ticks while the children run.
    const pid_t exited = ::wait4(-1, &status, observe ? WNOHANG : 0, &usage);
    if (exited == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (Seconds(last_report, Clock::now()) >= 1.0) {
        last_report = Clock::now();
        observe(Status(out, done, running, start));
      }
      continue;
    }
    if (exited < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("reproduce: wait4 failed");
    }
    const auto it = running.find(exited);
    if (it == running.end()) continue;  // not one of ours (a plot script is waited for elsewhere)
    const Child c = it->second;
    running.erase(it);
    UnregisterChild(exited);
    {
      auto lock = LockCleanup();
      UnregisterCleanup(c.log);
    }
    ExperimentProcess& r = out[c.index];
    r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.log = ReadAndRemove(c.log);
    r.seconds = Seconds(c.start, Clock::now());
    r.cpu_seconds = usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec +
                    1e-6 * usage.ru_stime.tv_usec;
    ++done;
    if (observe) {
      ProcessesStatus st = Status(out, done, running, start);
      st.finished = &r;
      observe(st);
      last_report = Clock::now();
    }
  }
  return out;
}

}  // namespace cmglab

namespace cmglab {

std::vector<int> LongestFirstNiceness(const std::vector<std::filesystem::path>& files,
                                      const std::filesystem::path& previous) {
  std::vector<int> niceness(files.size(), 0);
  CsvTable t;
  try {
    t = ReadCsvTable(previous);  // ok = false if missing
  } catch (const CsvError&) {
    return niceness;  // a malformed timing file only costs the schedule
  }
  const int name = t.Column("experiment"), cpu = t.Column("cpu_s");
  if (!t.ok || name < 0 || cpu < 0) return niceness;
  int longest = -1;
  double most = -1;
  for (size_t i = 0; i < files.size(); ++i) {
    for (const auto& row : t.rows) {
      if (row[name] != files[i].filename().string()) continue;
      const double c = ParseCsvNumber(row[cpu]).value_or(-1);
      if (c > most) most = c, longest = static_cast<int>(i);
    }
  }
  if (longest < 0) return niceness;
  for (size_t i = 0; i < files.size(); ++i)
    niceness[i] = static_cast<int>(i) == longest ? 0 : kBackgroundNiceness;
  return niceness;
}

namespace {
std::string OneDecimal(double x) { return FormatNumber(std::round(x * 10) / 10); }
}  // namespace

std::string ReproduceTiming::Table() const {
  std::vector<std::vector<std::string>> rows;
  double cpu = 0;
  for (const ExperimentProcess& e : experiments) {
    rows.push_back({e.file.filename().string(), OneDecimal(e.seconds), OneDecimal(e.cpu_seconds)});
    cpu += e.cpu_seconds;
  }
  rows.push_back({"benchmark pass", OneDecimal(benchmark_pass_s), ""});
  rows.push_back({"total", OneDecimal(total_s), OneDecimal(cpu)});
  return MarkdownTable({"step", "wall (s)", "CPU (s)"}, rows);
}

void WriteReproduceTiming(const std::filesystem::path& dir, const ReproduceTiming& t) {
  CsvWriter csv({"experiment", "wall_s", "cpu_s"});
  for (const ExperimentProcess& e : t.experiments)
    csv.RowMixed(
        {e.file.filename().string(), FormatNumber(e.seconds), FormatNumber(e.cpu_seconds)});
  csv.RowMixed({"benchmark pass", FormatNumber(t.benchmark_pass_s), ""});
  csv.RowMixed({"total", FormatNumber(t.total_s), ""});
  csv.RowMixed({"load_at_start", FormatNumber(t.load_at_start), ""});
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "reproduce_timing.csv", csv.text());
}

std::string ReproduceTimingSection(const std::filesystem::path& dir) {
  const CsvTable t = ReadCsvTable(dir / "reproduce_timing.csv");
  std::ostringstream md;
  md << "## Timing of reproduce\n\n";
  const int name = t.Column("experiment"), wall = t.Column("wall_s"), cpu = t.Column("cpu_s");
  if (!t.ok || name < 0 || wall < 0 || cpu < 0) {
    md << "n/a (reproduce_timing.csv is written by a full `cmglab reproduce`).\n";
    return md.str();
  }
  ReproduceTiming r;
  for (const auto& row : t.rows) {
    const double w = ParseCsvNumber(row[wall]).value_or(0);
    if (row[name] == "benchmark pass") {
      r.benchmark_pass_s = w;
    } else if (row[name] == "total") {
      r.total_s = w;
    } else if (row[name] == "load_at_start") {
      r.load_at_start = w;
    } else {
      ExperimentProcess e;
      e.file = row[name];
      e.seconds = w;
      e.cpu_seconds = ParseCsvNumber(row[cpu]).value_or(0);
      r.experiments.push_back(e);
    }
  }
  md << "Wall and CPU time of each step of the last full `cmglab reproduce` (the experiments run "
        "at once, each in its own process; CPU includes the plot scripts each one ran), on the "
        "machine that ran it, 1-minute load average "
     << FormatNumber(std::round(r.load_at_start * 100) / 100)
     << " at the start. Not reproducible: read as indicative.\n\n"
     << r.Table();
  return md.str();
}

}  // namespace cmglab
