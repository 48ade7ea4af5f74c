// Experiments: a TOML file names one experiment kind; its runner reads and validates the whole
// file (unknown keys are errors) before it computes anything, then writes DIR/<kind>/ atomically.
//
// Adding an experiment: one file experiments/runner/<kind>.cpp with a Run function, and one row
// in the registry in experiment.cpp.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/steering/law.hpp"
#include "config.hpp"

namespace cmglab {

struct ExperimentContext {
  std::filesystem::path out_dir;
  bool quick = false;           // reduced horizon for smoke tests
  bool plots = true;            // run the plotting scripts
  std::ostream* log = nullptr;  // progress lines (stderr in the CLI)
  int threads = 0;  // cases run concurrently where an experiment can (0: one per hardware thread)
};

struct ExperimentReport {
  std::string kind;
  std::filesystem::path dir;
  std::vector<std::string> notes;  // e.g. "matplotlib is missing: figures not drawn"
  // Results the run wrote but whose accuracy it could not vouch for (e.g. a servo run whose error
  // control stayed above its tolerance); the CLI prints each as "warning:" on stderr, and the
  // experiment repeats them in its summary.md.
  std::vector<std::string> warnings;
};

using ExperimentFn = ExperimentReport (*)(const Config&, const ExperimentContext&);

// Loads FILE and runs it. ConfigError for bad input (the CLI exits 2); std::runtime_error for
// failures while running.
ExperimentReport RunExperimentFile(const std::string& file, const ExperimentContext& ctx);
// Loads FILE (or parses TEXT under the file name NAME) and validates it exactly as `run` does —
// its kind's runner reads and checks every key — but stops at Config::Finish(): nothing is
// computed or written. Returns the kind; ConfigError (or std::invalid_argument) for bad input.
std::string ValidateExperimentFile(const std::string& file);
std::string ValidateExperimentText(const std::string& text, const std::string& name);
std::vector<std::string> ExperimentKinds();

// Shared readers for the common tables.
// [array] name = "pyramid4", beta_deg = 54.7356…
Array ReadArray(const ConfigTable& t);
// [law] c, rho, W_diag, b_floor, lambda0, mu, dither_amplitude, dither_frequency, dither_phase,
// lg_gain, rate_limit; [law.<law>] the parameters a law declares (e.g. [law.dsea] d0 = 3)
LawOptions ReadLawDefaults(const ConfigTable& t);
// Cases by the naming rule (case_name.hpp); each name is validated against the registry now.
std::vector<std::pair<std::string, LawOptions>> ReadCases(const ConfigTable& root,
                                                          const std::string& key,
                                                          const LawOptions& defaults,
                                                          std::vector<std::string>* skipped);

// The experiments implemented (one file each).
ExperimentReport RunIndexComparison(const Config&, const ExperimentContext&);
ExperimentReport RunTorqueGenerationExperiment(const Config&, const ExperimentContext&);
ExperimentReport RunMonteCarloExperiment(const Config&, const ExperimentContext&);
ExperimentReport RunSpacecraftControl(const Config&, const ExperimentContext&);
ExperimentReport RunSteeringBenchmarks(const Config&, const ExperimentContext&);
ExperimentReport RunSingularSurfaces(const Config&, const ExperimentContext&);

void Log(const ExperimentContext& ctx, const std::string& line);

}  // namespace cmglab
