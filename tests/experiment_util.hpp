// Helpers for tests that run experiments: temporary output folders and CSV reading.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace cmglab::test {

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("cmglab-test-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A CSV as rows of named cells.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  double Num(size_t row, const std::string& col) const { return std::stod(rows.at(row).at(col)); }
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

inline Csv ReadCsv(const std::filesystem::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
    return v;
  };
  if (!std::getline(in, line)) throw std::runtime_error("empty CSV " + p.string());
  c.header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < c.header.size() && i < cells.size(); ++i) row[c.header[i]] = cells[i];
    c.rows.push_back(row);
  }
  return c;
}

// The repository's experiments/ folder.
inline std::filesystem::path ExperimentsDir() {
  return std::filesystem::path(CMGLAB_TEST_SOURCE_DIR) / "experiments";
}

inline ExperimentContext Quiet(const std::filesystem::path& out, bool quick = false) {
  ExperimentContext ctx;
  ctx.out_dir = out;
  ctx.quick = quick;
  ctx.plots = false;
  return ctx;
}

}  // namespace cmglab::test
