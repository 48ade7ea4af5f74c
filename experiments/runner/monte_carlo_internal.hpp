// The pieces of the "monte_carlo" experiment (monte_carlo.hpp), shared by its files:
//   monte_carlo_config.cpp    the TOML file → Settings
//   monte_carlo_compute.cpp   the runs, on threads → Table
//   monte_carlo_runs_csv.cpp  runs.csv: write, and read back for a merge
//   monte_carlo_report.cpp    summary.csv, summary.md, pairwise.csv, the figure
//   monte_carlo.cpp           the entry points: sweep, shards, merge
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cmglab/sim/monte_carlo_draws.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "config.hpp"
#include "monte_carlo.hpp"

namespace cmglab::mc::internal {

struct Settings {
  Array array = MakePyramid(4, kDefaultSkew);
  std::vector<std::pair<std::string, LawOptions>> cases;
  std::vector<std::string> skipped;
  long runs = 0;
  uint64_t seed = 0;
  TorqueRunOptions sim;
  Interval angle;                  // radians
  double max_start_condition = 0;  // 0: every start is accepted
  long max_attempts = 1000;
  int terms = 2;
  Interval amplitude, frequency, phase;  // phase in radians
  double feasible_fraction = 0.8;        // torque.feasible_fraction (0: accept every draw)
  double condition_threshold = 20;
  int bootstrap = 2000;
  double confidence = 0.95, alpha = 0.05;
  bool quick = false;
  // [monte_carlo] batch: runs per batched loop (1 = the scalar loop; 4 = RunTorqueGenerationBatch4
  // for the cases that have a batched kernel). "auto" reads as 4 where the CPU has AVX2, else 1.
  int batch = 1;
};

// Reads the experiment file (experiment = "monte_carlo"); --quick caps the runs and the horizon.
Settings Read(const Config& cfg, bool quick);

// A run's start (cmglab/sim/monte_carlo_draws.hpp).
using RunStart = MonteCarloStart;

// The draws' options (cmglab/sim/monte_carlo_draws.hpp) from the settings.
MonteCarloDrawOptions DrawOptions(const Settings& s);

// What runs.csv holds per (case, run).
struct RunRecord {
  double max_torque_error = 0, rms_torque_error = 0, min_sigma3 = 0, max_rate_norm = 0;
  double max_condition_number = 0;  // over the steps where it was finite
  long condition_exceeded = 0;      // 1 if κ > threshold (or +∞) at some step
  long fallback_steps = 0, b_indefinite_steps = 0, infinite_steps = 0;
};

struct Table {
  long runs = 0;
  size_t cases = 0;
  std::vector<RunStart> starts;    // [run]
  std::vector<RunRecord> records;  // [case * runs + run]
  RunRecord& At(size_t c, long r) { return records[c * runs + r]; }
  const RunRecord& At(size_t c, long r) const { return records[c * runs + r]; }
};

inline Table EmptyTable(const Settings& s) {
  Table t;
  t.runs = s.runs;
  t.cases = s.cases.size();
  t.starts.resize(s.runs);
  t.records.resize(t.cases * s.runs);
  return t;
}

// Runs `mine` (ascending run indices) × every case on `threads` workers. Work items are
// (run, case) pairs handed out by an atomic counter; each writes its own slot of the table.
Table Compute(const Settings& s, const std::vector<long>& mine, int threads,
              const ExperimentContext& ctx);

// runs.csv (monte_carlo_runs_csv.cpp): its header, its text for `runs`, and the read-back.
std::vector<std::string> RunsHeader(const Settings& s);
std::string RunsCsv(const Settings& s, const Table& t, const std::vector<long>& runs);
// Reads runs.csv rows into *t: only runs with allowed(run), each (case, run) once (*seen marks
// them). Throws std::invalid_argument (a CsvError) "WHERE:LINE[:COLUMN]: …".
void ParseRuns(const std::string& text, const std::string& where, const Settings& s,
               const std::function<bool(long)>& allowed, Table* t, std::vector<char>* seen);
// Throws std::invalid_argument naming the first (run, case) that is not marked in `seen`.
void CheckComplete(const Settings& s, const std::vector<char>& seen, const std::string& what);

// Writes DIR/monte_carlo/ (runs.csv, summary.csv, summary.md, pairwise.csv, the figure) from the
// complete table (monte_carlo_report.cpp).
ExperimentReport WriteResults(const Settings& s, const Table& t, const ExperimentContext& ctx);

}  // namespace cmglab::mc::internal
