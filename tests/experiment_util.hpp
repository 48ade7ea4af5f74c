// Helpers for tests that run experiments: temporary output folders and CSV reading.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmglab/io/csv.hpp"
#include "experiment.hpp"
#include "temp_dir.hpp"  // TempDir, ReadFile, WriteFile

namespace cmglab::test {

// A CSV as rows of named cells, read by the one CSV module (cmglab/io/csv.hpp).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  // The cell as a number (inf, -inf and nan included); throws naming the row and column.
  double Num(size_t row, const std::string& col) const {
    const std::optional<double> v = ParseCsvNumber(rows.at(row).at(col));
    if (!v)
      throw std::runtime_error("row " + std::to_string(row) + ", column " + col + ": '" +
                               rows.at(row).at(col) + "' is not a number");
    return *v;
  }
  std::vector<double> Column(const std::string& col) const {
    std::vector<double> v;
    for (size_t i = 0; i < rows.size(); ++i) v.push_back(Num(i, col));
    return v;
  }
  const std::map<std::string, std::string>& Find(const std::string& col,
                                                 const std::string& value) const {
    for (const auto& r : rows)
      if (r.at(col) == value) return r;
    throw std::runtime_error("no row with " + col + " = " + value);
  }
};

// Throws (CsvError) if the file is malformed, std::runtime_error if it is missing or empty.
inline Csv ReadCsv(const std::filesystem::path& p) {
  const CsvTable t = ReadCsvTable(p);
  if (!t.ok) throw std::runtime_error("missing or empty CSV " + p.string());
  Csv c;
  c.header = t.header;
  for (const auto& cells : t.rows) {
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < c.header.size(); ++i) row[c.header[i]] = cells[i];
    c.rows.push_back(row);
  }
  return c;
}

// The repository's experiments/ folder.
inline std::filesystem::path ExperimentsDir() {
  return std::filesystem::path(CMGLAB_TEST_SOURCE_DIR) / "experiments";
}

// run() must throw a ConfigError with a one-line message that names `file` and contains `expect`
// (a bad experiment file).
template <class Run>
void ExpectConfigError(const Run& run, const std::filesystem::path& file,
                       const std::string& expect) {
  try {
    run();
    ADD_FAILURE() << "expected a ConfigError for " << file;
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << "names the file: " << m;
    EXPECT_NE(m.find(expect), std::string::npos) << "message: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
}

inline ExperimentContext Quiet(const std::filesystem::path& out, bool quick = false) {
  ExperimentContext ctx;
  ctx.out_dir = out;
  ctx.quick = quick;
  ctx.plots = false;
  return ctx;
}

// experiments/spacecraft_control.toml as text.
inline std::string SpacecraftControlToml() {
  return ReadFile(ExperimentsDir() / "spacecraft_control.toml");
}

// S with the first FROM replaced by TO; throws if FROM is not in S.
inline std::string ReplaceInToml(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("'" + from + "' not in the TOML");
  return s.replace(at, from.size(), to);
}

}  // namespace cmglab::test
