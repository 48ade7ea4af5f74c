#include "evaluation_inputs.hpp"

#include <stdexcept>

#include "config.hpp"

namespace cmglab {

ExperimentSummary::ExperimentSummary(const std::filesystem::path& results,
                                     const std::filesystem::path& experiments,
                                     const std::string& name, const std::string& row_column)
    : name_(name), row_column_(row_column), table_(ReadCsvTable(results / name / "summary.csv")) {
  const std::filesystem::path toml = experiments / (name + ".toml");
  if (!table_.ok || !std::filesystem::exists(toml)) return;
  // Only the case list is read; the runner that wrote the summary validated the whole file.
  const ConfigTable root = Config::Load(toml.string()).Root();
  listed_ = root.Has("cases");
  if (listed_)
    for (const std::string& c : root.Strings("cases", std::nullopt)) cases_.insert(c);
}

EvaluationValue ExperimentSummary::Get(const std::string& row, const std::string& column,
                                       const std::map<std::string, std::string>& key) const {
  if (!table_.ok) return {std::nullopt, "n/a"};
  if (!Configured(row)) return {std::nullopt, "—"};
  std::map<std::string, std::string> k = key;
  k[row_column_] = row;
  std::string what;
  for (const auto& [col, v] : k) what += (what.empty() ? "" : ", ") + col + " = " + v;
  if (!table_.Find(k))
    throw std::runtime_error("evaluation: " + table_.source + " has no row with " + what +
                             (listed_
                                  ? ", although experiments/" + name_ + ".toml lists '" + row + "'"
                                  : std::string()));
  if (table_.Column(column) < 0)
    throw std::runtime_error("evaluation: " + table_.source + " has no column '" + column + "'");
  const std::optional<double> v = table_.Number(k, column);
  if (!v)
    throw std::runtime_error("evaluation: " + table_.source + ": the row with " + what +
                             " has no number in column '" + column + "'");
  return {v, ""};
}

EvaluationValue BenchValue(const BenchmarkPass& bench, const std::string& name) {
  const double ns = bench.Get(name);
  if (ns >= 0) return {ns, ""};
  return {std::nullopt, bench.ns.empty() ? "n/a" : "—"};
}

}  // namespace cmglab
