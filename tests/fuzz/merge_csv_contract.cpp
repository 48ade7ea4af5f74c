// MergeCsvContract (contracts.hpp): the CSV readers of `cmglab merge` — a shard's runs.csv checked
// against the experiment it was run from, as MergeMonteCarloShards reads it (mc::CheckShardRuns),
// and the CSV reader underneath it (cmglab/io/csv.hpp) on the same text.
#include "cmglab/io/csv.hpp"
#include "contracts.hpp"
#include "fuzz_check.hpp"
#include "monte_carlo.hpp"

namespace cmglab::fuzz {

// A small sweep; the seeds in corpus/merge_csv are its runs.csv files (tests/fuzz/README.md).
const char* const kMergeExperiment = R"(experiment = "monte_carlo"
cases = ["pinv", "lee-V3"]
[monte_carlo]
runs = 6
seed = 7
quick_runs = 3
quick_duration = 0.01
[simulation]
duration = 0.01
)";

std::string MergeCsvContract(const std::string& input, bool* accepted) {
  if (accepted) *accepted = false;
  if (input.empty()) return "";
  const unsigned char b = static_cast<unsigned char>(input[0]);
  const int count = 1 + b % 3;
  const mc::ShardSpec shard{1 + (b / 3) % count, count};
  const bool quick = (b & 0x80) != 0;
  const std::string text = input.substr(1);
  try {
    // The CSV reader accepts a rectangular table or throws one CsvError naming the line;
    // look-ups of missing rows or columns give nullopt.
    const CsvTable t = ParseCsvTable(text, "runs.csv");
    for (const auto& r : t.rows)
      if (r.size() != t.header.size()) return "ParseCsvTable accepted a ragged row";
    if (t.ok && !t.header.empty()) {
      (void)t.Number({{"case", "pinv"}, {t.header.front(), "0"}}, t.header.back());
      (void)t.Number({{t.header.back(), "inf"}}, t.header.front());
    }
  } catch (const CsvError& e) {
    const std::string m = e.what();
    if (m.rfind("runs.csv:", 0) != 0) return "CSV error does not name runs.csv: " + m;
    if (!OneLine(m)) return "CSV error is not one line: " + m;
  } catch (const std::exception& e) {
    return std::string("ParseCsvTable threw something other than CsvError: ") + e.what();
  }
  return OneLineErrorNaming<std::invalid_argument>(
      [&] { mc::CheckShardRuns(kMergeExperiment, text, shard, quick); },
      "runs.csv:", "an invalid_argument", accepted);
}

}  // namespace cmglab::fuzz
