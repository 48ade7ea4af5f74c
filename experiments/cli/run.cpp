// cmglab run FILE --out DIR [--quick] [--no-plots]
// cmglab reproduce --out DIR [--quick] [--no-plots]  — every experiments/*.toml
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "../runner/experiment.hpp"
#include "../runner/output.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cmglab::cli {

namespace {
struct RunArgs {
  std::string file, out;
  bool quick = false, no_plots = false;
};

void PrintReport(const ExperimentReport& rep) {
  std::cerr << "cmglab: " << rep.kind << ": wrote " << rep.dir.string() << std::endl;
  for (const auto& n : rep.notes) std::cerr << "cmglab: " << rep.kind << ": note: " << n << std::endl;
}
}  // namespace

Action AddRun(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one experiment file");
  cmd->add_option("file", a->file, "experiment TOML file")->required();
  cmd->add_option("--out", a->out, "output directory (DIR/<experiment>/ is written)")->required();
  cmd->add_flag("--quick", a->quick, "reduced horizon (smoke test)");
  cmd->add_flag("--no-plots", a->no_plots, "skip the figures");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    ExperimentContext ctx{a->out, a->quick, !a->no_plots, &std::cerr};
    PrintReport(RunExperimentFile(a->file, ctx));
    return 0;
  };
}

Action AddReproduce(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("reproduce", "Run every experiment under experiments/");
  cmd->add_option("--out", a->out, "output directory, e.g. results")->required();
  cmd->add_flag("--quick", a->quick, "reduced horizons (smoke test)");
  cmd->add_flag("--no-plots", a->no_plots, "skip the figures");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(SourceDir() / "experiments"))
      if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ExperimentContext ctx{a->out, a->quick, !a->no_plots, &std::cerr};
    int failed = 0, i = 0;
    for (const auto& f : files) {
      std::cerr << "cmglab: [" << ++i << "/" << files.size() << "] " << f.filename().string() << std::endl;
      try {
        PrintReport(RunExperimentFile(f.string(), ctx));
      } catch (const std::exception& e) {
        ++failed;
        std::cerr << "cmglab: error: " << f.filename().string() << ": " << e.what() << std::endl;
      }
    }
    std::cerr << "cmglab: reproduce: " << (files.size() - failed) << " of " << files.size()
              << " experiments succeeded" << std::endl;
    return failed ? 1 : 0;
  };
}

}  // namespace cmglab::cli
