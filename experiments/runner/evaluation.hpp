// EVALUATION.md and evaluation.csv: the quantitative indicators the paper's conclusion asks for
// (computation time, code length, correlation between indices, torque error, scenarios), built
// from the experiment outputs in DIR and a benchmark pass. Every number is read or measured; a
// missing input (a failed experiment) shows as "n/a".
#pragma once

#include <filesystem>

#include "benchmark_pass.hpp"

namespace cmglab {

// Writes DIR/EVALUATION.md and DIR/evaluation.csv (each replaced atomically).
void WriteEvaluation(const std::filesystem::path& dir, const BenchmarkPass& bench);

// Lines of code: non-blank lines that are not only a comment.
int CountCodeLines(const std::filesystem::path& file);
// The same for the body of the first function whose definition line contains `signature`
// (from that line to its matching closing brace); 0 if not found.
int CountFunctionLines(const std::filesystem::path& file, const std::string& signature);

}  // namespace cmglab
