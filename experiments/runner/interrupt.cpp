#include "interrupt.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string>
#include <system_error>
#include <thread>

namespace cmglab {

namespace {
struct Registry {
  std::mutex mutex;
  std::set<std::filesystem::path> paths;
  std::set<pid_t> children;
};
Registry& Reg() {
  static Registry r;
  return r;
}

sigset_t Signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGHUP);
  return s;
}

[[noreturn]] void CleanUpAndExit(int sig) {
  Registry& r = Reg();
  r.mutex.lock();  // never released: the process ends below
  for (pid_t c : r.children) ::kill(c, SIGTERM);
  // A child (a plot script) writes into the folder until it is gone: wait for each, at most 2 s
  // in all (the main thread, which also waits for it, may reap it first: then ECHILD).
  for (pid_t c : r.children)
    for (int attempt = 0; attempt < 400; ++attempt) {
      const pid_t w = ::waitpid(c, nullptr, WNOHANG);
      if (w == c || (w < 0 && errno == ECHILD)) break;
      ::usleep(5000);
    }
  size_t removed = 0;
  for (const auto& p : r.paths) {
    // A worker thread may still be writing into the folder (remove_all then fails on a file it
    // has just created): retry until it is gone, giving the writer 5 ms between attempts (at most
    // 2 s; on a loaded machine 20 back-to-back attempts, and once 0.5 s, were too few).
    for (int attempt = 0; attempt < 400; ++attempt) {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
      if (!std::filesystem::exists(p, ec)) break;
      ::usleep(5000);
    }
    ++removed;
  }
  const std::string line = std::string("cmglab: interrupted by ") + ::sigabbrev_np(sig) +
                           ": stopped; removed " + std::to_string(removed) +
                           " unfinished output(s), earlier results are unchanged\n";
  [[maybe_unused]] ssize_t n = ::write(2, line.data(), line.size());
  ::_exit(128 + sig);
}
}  // namespace

void InstallInterruptHandling() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t s = Signals();
    pthread_sigmask(SIG_BLOCK, &s, nullptr);
    std::thread([s] {
      int sig = 0;
      while (sigwait(&s, &sig) != 0) {
      }
      CleanUpAndExit(sig);
    }).detach();
  });
}

void UnblockInterruptSignals() {
  const sigset_t s = Signals();
  sigprocmask(SIG_UNBLOCK, &s, nullptr);
}

std::unique_lock<std::mutex> LockCleanup() { return std::unique_lock<std::mutex>(Reg().mutex); }

void RegisterCleanup(const std::filesystem::path& p) { Reg().paths.insert(p); }
void UnregisterCleanup(const std::filesystem::path& p) { Reg().paths.erase(p); }

void RegisterChild(pid_t pid) {
  auto lock = LockCleanup();
  Reg().children.insert(pid);
}
void UnregisterChild(pid_t pid) {
  auto lock = LockCleanup();
  Reg().children.erase(pid);
}

}  // namespace cmglab
