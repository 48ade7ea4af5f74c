// EVALUATION.md and evaluation.csv: the quantitative indicators the paper's conclusion asks for
// (computation time, code length, correlation between indices, torque error, scenarios), built
// from the experiment outputs in DIR and a benchmark pass. Every number is read (through the one
// CSV module, from the summaries the experiments wrote; `reproduce` runs each in its own process)
// or measured. An absent number says why (evaluation_inputs.hpp): "n/a" for an experiment that did
// not run, "—" for a case its TOML does not list; a case that the TOML lists but the summary lacks
// is an error naming it.
#pragma once

#include <filesystem>

#include "benchmark_pass.hpp"

namespace cmglab {

// Writes DIR/EVALUATION.md and DIR/evaluation.csv (each replaced atomically); the case lists are
// read from EXPERIMENTS/<name>.toml (default: the source tree's experiments/). Nothing is written
// if a listed case is missing (std::runtime_error naming it).
void WriteEvaluation(const std::filesystem::path& dir, const BenchmarkPass& bench);
void WriteEvaluation(const std::filesystem::path& dir, const std::filesystem::path& experiments,
                     const BenchmarkPass& bench);

// Lines of code: non-blank lines that are not only a comment.
int CountCodeLines(const std::filesystem::path& file);
// The same for the body of the first function whose definition line contains `signature`
// (from that line to its matching closing brace); 0 if not found.
int CountFunctionLines(const std::filesystem::path& file, const std::string& signature);

}  // namespace cmglab
