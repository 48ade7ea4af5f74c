// The contracts the libFuzzer harnesses check, one function per harness, shared by the harnesses
// (*_fuzzer.cpp, which abort on a broken contract so libFuzzer saves the input) and by
// tests/fuzz_regression_test.cpp (the normal suite, which replays the seed corpora and every saved
// finding under tests/fuzz/regressions/<harness>/ without libFuzzer).
// Each returns "" when the input was handled as docs/cli.md promises, else what went wrong.
#pragma once

#include <string>

namespace cmglab::fuzz {

// toml: the experiment TOML reader and every kind's validation (ValidateExperimentText, the entry
// `cmglab run` loads a file with, stopped at Config::Finish()). Holds if the text is valid, or is
// rejected by one ConfigError of one line naming the file ("fuzz.toml:LINE:COL: …" or
// "fuzz.toml: …"). *valid (if given) tells which.
std::string TomlContract(const std::string& text, bool* valid = nullptr);

// cli: `cmglab eval|steer|singular` with the argv tokens of `input` (separated by '\n'), run in
// process through the program's main() with std::cout / std::cerr captured. Inputs that are not
// such a call (first token not eval/steer/singular, another subcommand name among the tokens,
// more than 40 tokens) are skipped (""). Holds on exit 0 with one line of JSON on stdout holding
// no null (how a NaN would be written), on exit 2 with nothing on stdout and exactly one line
// "cmglab: error: …" on stderr, or on a help request. *rc (if given) gets the exit status, or -1
// for a skipped input.
std::string CliContract(const std::string& input, int* rc = nullptr);

// merge_csv: byte 0 picks the shard (n = 1 + b % 3, i = 1 + (b / 3) % n) and --quick (bit 7); the
// rest is a runs.csv read as `cmglab merge` reads it (mc::CheckShardRuns) against the fixed small
// experiment kMergeExperiment, and by the CSV reader (ParseCsvTable, cmglab/io/csv.hpp). Holds if
// the file is accepted, or rejected by one std::invalid_argument of one line
// "runs.csv:LINE[:COLUMN]: …" (the reader's CsvError is one).
// *accepted (if given) tells which.
std::string MergeCsvContract(const std::string& input, bool* accepted = nullptr);

// The experiment the merge_csv seeds were written by (`cmglab sweep --shard i/n [--quick]`).
extern const char* const kMergeExperiment;

}  // namespace cmglab::fuzz
