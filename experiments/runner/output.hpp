// Result files: numbers at full precision, and output directories that appear whole or not at all.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace cmglab {

// Shortest decimal that round-trips the double ("inf", "-inf", "nan" for non-finite values).
std::string FormatNumber(double x);

// Writes DIR/<name>/ atomically: files go to a hidden staging folder beside it, and Commit()
// replaces DIR/<name> by it in one rename. Destroyed without Commit(), it removes the staging
// folder, so a failed run leaves no partial or corrupt result.
class StagedDirectory {
 public:
  StagedDirectory(const std::filesystem::path& parent, const std::string& name);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  // Path of a file inside the staging folder.
  std::filesystem::path File(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void WriteText(const std::string& name, const std::string& text) const;
  void Commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

// Row-by-row CSV writer (buffered; numbers via FormatNumber).
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header);
  void Row(std::span<const double> values);
  void RowMixed(const std::vector<std::string>& cells);
  const std::string& text() const { return text_; }
  size_t columns() const { return columns_; }

 private:
  std::string text_;
  size_t columns_;
};

// A Markdown table from a header and rows of cells.
std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);

// Runs a plotting script with Debian's python3 (/usr/bin/python3) if matplotlib is importable.
// Returns an empty string on success, else a one-line reason (the caller reports it; the CSVs
// stay). Arguments are passed as separate argv entries.
std::string RunPlotScript(const std::filesystem::path& script,
                          const std::vector<std::string>& args);

// The repository root (for experiments/*.toml and plotting scripts): CMGLAB_SOURCE_DIR at build
// time.
std::filesystem::path SourceDir();

}  // namespace cmglab
