// Result files: numbers at full precision, and output directories that appear whole or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cmglab/io/csv.hpp"  // FormatNumber, CsvWriter: the one CSV module
#include "markdown.hpp"       // MarkdownTable for the summaries

namespace cmglab {

// Writes DIR/<name>/ atomically (staged_directory.cpp): files go to a hidden staging folder
// .<name>.staging-<host>-<pid> beside it, and Commit() swaps it with DIR/<name> in one step
// (renameat2 RENAME_EXCHANGE; two renames with recovery where the file system cannot), then
// deletes the previous result. DIR/<name> holds exactly the files of one complete run: nothing
// is carried over from an earlier one. Destroyed without Commit(), it removes the staging folder;
// the leftovers of a killed run (dead pid, this host) are removed by the next one.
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
  std::filesystem::path final_, staging_, old_;
  bool committed_ = false;
};

// Replaces the file PATH by TEXT in one rename (written to .<file>.staging-<host>-<pid> first).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

// Removes the leftovers of killed runs for PARENT/<name> (see staged_directory.cpp).
void RemoveStaleLeftovers(const std::filesystem::path& parent, const std::string& name);

// Runs a plotting script with Debian's python3 (/usr/bin/python3) if matplotlib is importable.
// Returns an empty string on success, else a one-line reason (the caller reports it; the CSVs
// stay). Arguments are passed as separate argv entries.
std::string RunPlotScript(const std::filesystem::path& script,
                          const std::vector<std::string>& args);

// The folder that holds the program's data, laid out as the repository: experiments/ (the
// experiment files, plots/, slurm/) and lib/src/indices/ (the LOC column of EVALUATION.md). The
// first of
//   1. $CMGLAB_DATA_DIR, when set (an error if it has no experiments/ folder);
//   2. <dir of the running program>/../share/cmglab (the installed layout, cmake --install);
//   3. the source tree this program was built from (CMGLAB_SOURCE_DIR at build time)
// that holds experiments/. std::runtime_error naming every place tried when none does.
std::filesystem::path DataDir();

}  // namespace cmglab
