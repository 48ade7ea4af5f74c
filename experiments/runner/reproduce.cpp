#include "reproduce.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "interrupt.hpp"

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
            const ExperimentContext& ctx, const std::filesystem::path& log) {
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
    const ExperimentContext& ctx, int jobs, const ProcessesObserver& observe) {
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
      const pid_t pid = Start(program, files[next], ctx, log);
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
    // Polled, so that the observer gets its ticks while the children run.
    const pid_t exited = ::waitpid(-1, &status, observe ? WNOHANG : 0);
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
      throw std::runtime_error("reproduce: waitpid failed");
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
