// The cmglab subcommands. Each registers its options on the CLI11 app and returns the action
// to run when it was chosen (exit status: 0 ok, 1 a run failed, 2 bad input).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace cmglab::cli {

using Action = std::function<int()>;

Action AddEval(CLI::App& app);         // eval.cpp: one index at one configuration, JSON
Action AddSteer(CLI::App& app);        // steer.cpp: one steering-law step, JSON
Action AddRun(CLI::App& app);          // run.cpp: run one experiment TOML
Action AddReproduce(CLI::App& app);    // run.cpp: every experiment under experiments/
Action AddSweep(CLI::App& app);        // sweep.cpp: a Monte Carlo experiment, or one shard
Action AddMerge(CLI::App& app);        // sweep.cpp: merge Monte Carlo shards
Action AddSlurmSubmit(CLI::App& app);  // slurm_submit.cpp: array job + merge job on Slurm
Action AddSingular(CLI::App& app);     // singular.cpp: classify a (near-)singular state, JSON
Action AddEnvelope(CLI::App& app);     // envelope.cpp: envelope radius along a direction, JSON

// program.cpp: parses argv and runs the chosen command's action, with the error contract of
// docs/cli.md (bad input: one line "cmglab: error: …" on stderr, exit status 2). Returns the exit
// status.
int RunProgram(CLI::App& app, const std::vector<Action>& actions, int argc, char** argv);

}  // namespace cmglab::cli
