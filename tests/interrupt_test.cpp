// Results survive interruption (docs/cli.md, "Interrupted runs"): `cmglab run` and `cmglab sweep`
// are killed at random moments (seeded) with SIGINT, SIGTERM and SIGKILL while they replace a
// result; after each kill the output folder must hold exactly the previous complete result or the
// new one (same file list, same bytes), SIGINT/SIGTERM must exit 130/143 leaving no staging folder,
// and the leftovers of SIGKILLed runs must be gone after the next complete run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

namespace {
namespace fs = std::filesystem;
using Snapshot = std::map<std::string, std::string>;  // relative path → bytes

// Two small Monte Carlo experiments that differ only in the seed: every file differs.
std::string Toml(int seed) {
  return "experiment = \"monte_carlo\"\ncases = [\"pinv\", \"lee-V3-th0.1\", \"sr\", \"lg\"]\n"
         "[monte_carlo]\nruns = 60\nseed = " +
         std::to_string(seed) +
         "\n[simulation]\ndt = 0.002\nduration = 1.0\n[summary]\nbootstrap_resamples = 300\n";
}

Snapshot Take(const fs::path& dir) {
  Snapshot s;
  if (!fs::exists(dir)) return s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory()) {
      s[rel + "/"] = "";
      continue;
    }
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    s[rel] = ss.str();
  }
  return s;
}

// Starts `cmglab ARGS…` (output to LOG); returns its pid.
pid_t Start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {CMGLAB_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    if (!std::freopen(log.c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout))
      ::_exit(126);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

struct Fixture {
  fs::path root = fs::temp_directory_path() / ("cmglab_interrupt_" + std::to_string(::getpid()));
  fs::path out = root / "out";
  fs::path file[2] = {root / "a.toml", root / "b.toml"};
  Fixture() {
    fs::remove_all(root);
    fs::create_directories(out);
    std::ofstream(file[0]) << Toml(11);
    std::ofstream(file[1]) << Toml(12);
  }
  ~Fixture() { fs::remove_all(root); }
  std::vector<std::string> Args(int which, bool sweep) const {
    // Both commands without figures, so that `run` and `sweep` of one file write the same files.
    if (sweep)
      return {"sweep", file[which].string(), "--out", out.string(), "--threads", "2", "--no-plots"};
    return {"run", file[which].string(), "--out", out.string(), "--no-plots"};
  }
  std::vector<std::string> Leftovers() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(out))
      if (e.path().filename() != "monte_carlo") v.push_back(e.path().filename().string());
    return v;
  }
};

TEST(Interrupt, OutputIsAlwaysThePreviousOrTheNewCompleteResult) {
  Fixture f;
  // The two complete results, and how long one run takes here.
  Snapshot ref[2];
  double seconds = 0;
  for (int k = 0; k < 2; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const int st = Wait(Start(f.Args(k, k == 1), f.root / "ref.log"));
    seconds = std::max(
        seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "reference run " << k;
    ref[k] = Take(f.out / "monte_carlo");
    ASSERT_GE(ref[k].size(), 4u);
  }
  ASSERT_NE(ref[0], ref[1]);
  int current = 1;  // the folder now holds result 1

  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> anywhere(0.0, 1.1), near_end(0.8, 1.05);
  const int signals[3] = {SIGINT, SIGTERM, SIGKILL};
  int kept_old = 0, got_new = 0, clean_stops = 0;
  // Every fifth run is left to finish (so that a loaded machine, where every run is slower than
  // the reference runs, still exercises the replacement); its time raises `seconds`.
  for (int i = 0; i < 30; ++i) {
    const int next = 1 - current;
    const bool sweep = (i / 3) % 2 == 0;
    if (i % 5 == 4) {
      const auto t0 = std::chrono::steady_clock::now();
      const int st = Wait(Start(f.Args(next, sweep), f.root / "run.log"));
      seconds = std::max(
          seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "uninterrupted run " << i;
      ASSERT_TRUE(Take(f.out / "monte_carlo") == ref[next]) << "uninterrupted run " << i;
      ASSERT_TRUE(f.Leftovers().empty()) << "uninterrupted run " << i;
      current = next;
      continue;
    }
    const int sig = signals[i % 3];
    const double at = (i % 2 ? near_end(rng) : anywhere(rng)) * seconds;
    // What earlier SIGKILLed runs left: a run stopped before it reached its output folder (a
    // signal in its first milliseconds, likely on a loaded machine) has not yet removed them.
    const std::vector<std::string> before = f.Leftovers();
    const pid_t pid = Start(f.Args(next, sweep), f.root / "run.log");
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    ::kill(pid, sig);
    const int st = Wait(pid);
    const Snapshot now = Take(f.out / "monte_carlo");
    const std::string what = "kill " + std::to_string(i) + " (signal " + std::to_string(sig) +
                             " after " + std::to_string(at) + " s)";
    ASSERT_TRUE(now == ref[current] || now == ref[next])
        << what << ": the folder holds neither complete result (" << now.size() << " entries)";
    if (WIFEXITED(st)) {
      const int rc = WEXITSTATUS(st);
      ASSERT_TRUE(rc == 0 || rc == 128 + sig) << what << ": exit status " << rc;
      if (rc == 0) {
        ASSERT_TRUE(now == ref[next]) << what << ": finished but the result is old";
      }
      if (rc == 128 + sig) ++clean_stops;
    } else {
      ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << what << ": died of another cause";
      // Only SIGKILL may kill it (or SIGINT/SIGTERM before main() installed the handler).
    }
    if (sig != SIGKILL) {
      // Nothing of its own: its staging folder (named by its pid) is gone, and any leftover is
      // one that was there before it started.
      for (const auto& l : f.Leftovers()) {
        const std::string own = "-" + std::to_string(pid);
        ASSERT_FALSE(l.size() >= own.size() &&
                     l.compare(l.size() - own.size(), own.size(), own) == 0)
            << what << ": left its own " << l;
        ASSERT_NE(std::find(before.begin(), before.end(), l), before.end())
            << what << ": left " << l;
      }
    }
    if (now == ref[next]) {
      ++got_new;
      current = next;
    } else {
      ++kept_old;
    }
  }
  // The kills really interrupted runs, and the handler really stopped some of them. (A killed run
  // that got the new result is possible, not guaranteed: on a loaded machine no run may finish
  // before its signal, so only the uninterrupted runs above are sure to replace the result.)
  EXPECT_GT(kept_old, 0);
  EXPECT_GT(clean_stops, 0);
  // A complete run removes what SIGKILLed runs left behind.
  const int st = Wait(Start(f.Args(1 - current, false), f.root / "final.log"));
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  EXPECT_TRUE(Take(f.out / "monte_carlo") == ref[1 - current]);
  EXPECT_TRUE(f.Leftovers().empty()) << f.Leftovers().front();
  std::cout << "kills: " << kept_old << " kept the previous result, " << got_new
            << " got the new one, " << clean_stops << " stopped by the handler (run: " << seconds
            << " s)" << std::endl;
}

}  // namespace
