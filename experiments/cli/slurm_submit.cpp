// cmglab slurm-submit FILE --shards K --out DIR [--quick] [--no-plots] [--cpus-per-task T]
//                     [--sbatch-arg ARG]...
// Submits a Monte Carlo sweep to Slurm: an array job of K tasks (experiments/slurm/
// monte_carlo.sbatch, one `sweep --shard slurm` each, into DIR/shards/) and a merge job
// (experiments/slurm/merge.sbatch, into DIR/monte_carlo/) that runs after it
// (--dependency=afterok, --kill-on-invalid-dep=yes: a failed shard cancels the merge).
// Prints {"array_job", "merge_job", "shards", "shard_dir", "result"} on stdout.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>

#include "../runner/config.hpp"
#include "../runner/interrupt.hpp"
#include "../runner/output.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cmglab::cli {

namespace {
namespace fs = std::filesystem;

struct SubmitArgs {
  std::string file, out;
  int shards = 0, cpus = 1;
  bool quick = false, no_plots = false;
  std::vector<std::string> sbatch_args;
};

// Runs `sbatch --parsable ARGS…` with CMGLAB=exe in its environment; returns the job id.
std::string Sbatch(const std::vector<std::string>& args, const std::string& exe) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  int out[2];
  if (::pipe(out) != 0) throw std::runtime_error("slurm-submit: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("slurm-submit: fork failed");
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::close(out[1]);
    ::setenv("CMGLAB", exe.c_str(), 1);
    UnblockInterruptSignals();
    ::execvp("sbatch", a.data());
    ::_exit(127);
  }
  ::close(out[1]);
  std::string text;
  std::array<char, 256> buf;
  for (ssize_t n; (n = ::read(out[0], buf.data(), buf.size())) > 0;) text.append(buf.data(), n);
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (rc == 127) throw UsageError("slurm-submit: sbatch not found on PATH (is Slurm installed?)");
  if (rc != 0)
    throw std::runtime_error("slurm-submit: sbatch failed (exit " + std::to_string(rc) +
                             "; its message is above)");
  std::smatch m;  // --parsable prints "jobid" or "jobid;cluster"
  if (!std::regex_search(text, m, std::regex(R"(^([0-9]+))")))
    throw std::runtime_error("slurm-submit: sbatch printed no job id: '" + text + "'");
  return m[1].str();
}

// Refuses DIR/shards if it already holds shards of another count (the merge would mix them).
void CheckShardDir(const fs::path& dir, int k) {
  if (!fs::is_directory(dir)) return;
  const std::regex shard(R"(monte_carlo_shard_[0-9]+_of_([0-9]+))");
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, shard) && m[1].str() != std::to_string(k))
      throw UsageError("slurm-submit: " + dir.string() + " already holds " + name +
                       " (another shard count); remove it or choose another --out");
  }
}
}  // namespace

Action AddSlurmSubmit(CLI::App& app) {
  auto a = std::make_shared<SubmitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "slurm-submit", "Submit a Monte Carlo sweep to Slurm: an array job and a merge job after it");
  cmd->add_option("file", a->file, "experiment TOML file (experiment = \"monte_carlo\")")
      ->required();
  cmd->add_option("--shards", a->shards, "number of array tasks K")
      ->required()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--out", a->out, "DIR: shards go to DIR/shards/, the result to DIR/monte_carlo/")
      ->required();
  cmd->add_option("--cpus-per-task", a->cpus, "CPUs (= worker threads) per shard")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--sbatch-arg", a->sbatch_args,
                  "extra sbatch option for both jobs, e.g. --sbatch-arg=--partition=short");
  cmd->add_flag("--quick", a->quick, "reduced number of runs and horizon (smoke test)");
  cmd->add_flag("--no-plots", a->no_plots, "skip the figure");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    const Config cfg = Config::Load(a->file);  // ConfigError: exit 2 before anything is submitted
    if (cfg.Root().String("experiment") != "monte_carlo")
      throw UsageError("slurm-submit: " + a->file + ": experiment is not \"monte_carlo\"");
    const fs::path file = fs::absolute(a->file), out = fs::absolute(a->out);
    const fs::path shards = out / "shards", logs = out / "logs";
    const fs::path scripts = DataDir() / "experiments" / "slurm";
    CheckShardDir(shards, a->shards);
    const std::string exe = fs::read_symlink("/proc/self/exe").string();
    fs::create_directories(logs);
    std::vector<std::string> sweep = {"--array=1-" + std::to_string(a->shards),
                                      "--cpus-per-task=" + std::to_string(a->cpus),
                                      "--output=" + (logs / "sweep_%A_%a.out").string()};
    sweep.insert(sweep.end(), a->sbatch_args.begin(), a->sbatch_args.end());
    sweep.insert(sweep.end(), {(scripts / "monte_carlo.sbatch").string(), file.string(),
                               shards.string(), "--no-plots"});
    if (a->quick) sweep.push_back("--quick");
    const std::string array_job = Sbatch(sweep, exe);
    std::vector<std::string> merge = {"--dependency=afterok:" + array_job,
                                      "--kill-on-invalid-dep=yes",
                                      "--output=" + (logs / "merge_%j.out").string()};
    merge.insert(merge.end(), a->sbatch_args.begin(), a->sbatch_args.end());
    merge.insert(merge.end(), {(scripts / "merge.sbatch").string(), shards.string(), out.string()});
    if (a->no_plots) merge.push_back("--no-plots");
    const std::string merge_job = Sbatch(merge, exe);
    nlohmann::ordered_json j = {{"array_job", array_job},
                                {"merge_job", merge_job},
                                {"shards", a->shards},
                                {"shard_dir", shards.string()},
                                {"result", (out / "monte_carlo").string()}};
    std::cout << j.dump() << std::endl;
    return 0;
  };
}

}  // namespace cmglab::cli
