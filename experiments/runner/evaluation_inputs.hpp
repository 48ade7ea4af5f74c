// What EVALUATION.md reads: each experiment's summary.csv (through the one CSV module) and the
// experiment file that made it, so that an absent number says why it is absent:
//  - "n/a": the experiment did not run (its summary.csv is missing), or the benchmark pass failed;
//  - "—": the experiment ran, but its TOML does not list the case (a choice of the experiment,
//    e.g. spacecraft_control runs the paper's Hessian mode only), or the benchmark pass does not
//    measure that case;
//  - an error naming the case, the column and the file: the TOML lists the case but the summary
//    has no such row or column (a renamed case or column never turns silently into "n/a").
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "benchmark_pass.hpp"
#include "cmglab/io/csv.hpp"

namespace cmglab {

// A number of EVALUATION.md, or why there is none ("n/a" or "—", above).
struct EvaluationValue {
  std::optional<double> value;
  std::string absent = "n/a";
};

class ExperimentSummary {
 public:
  // RESULTS/NAME/summary.csv, whose rows are named in column ROW_COLUMN, and the names listed
  // under `cases` in EXPERIMENTS/NAME.toml. An experiment without such a list (index_comparison:
  // one row per registered index) must have a row for every name asked for.
  ExperimentSummary(const std::filesystem::path& results, const std::filesystem::path& experiments,
                    const std::string& name, const std::string& row_column = "case");
  bool ran() const { return table_.ok; }
  bool Configured(const std::string& row) const { return !listed_ || cases_.count(row) > 0; }
  // COLUMN of the row named ROW (whose other KEY columns match too). Throws std::runtime_error
  // naming what is missing if the experiment ran and its TOML lists ROW (rules above).
  EvaluationValue Get(const std::string& row, const std::string& column,
                      const std::map<std::string, std::string>& key = {}) const;

 private:
  std::string name_, row_column_;
  CsvTable table_;
  bool listed_ = false;  // the TOML has a `cases` list
  std::set<std::string> cases_;
};

// The benchmark pass's median for NAME: "n/a" if the pass measured nothing, "—" if not NAME.
EvaluationValue BenchValue(const BenchmarkPass& bench, const std::string& name);

}  // namespace cmglab
