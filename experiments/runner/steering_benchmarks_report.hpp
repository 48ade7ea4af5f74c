// Output files of the steering benchmark suite (docs/benchmarks.md#scorecard), filled one
// (case, law) at a time by RunSteeringBenchmarks (steering_benchmarks.cpp): scorecard.csv,
// scorecard.md, cases.csv, verdicts.txt and the series_<case>_<law>.csv of the figure laws.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cmglab/io/csv.hpp"
#include "output.hpp"
#include "steering_benchmarks.hpp"

namespace cmglab::bench {

class Scorecard {
 public:
  // The CSV headers and the introduction of scorecard.md (thresholds of `scoring`). The cases of
  // `trap_cases` get the trap table (EndSuite).
  Scorecard(const Scoring& scoring, std::vector<std::string> trap_cases);
  // The row of (c, law) in scorecard.csv and in the markdown table of case c.
  void AddRow(const CaseSpec& c, const std::string& law, const ScoreRow& r);
  // Ends case c: its cases.csv row, its scorecard.md section (verdict and table).
  void EndCase(const CaseSpec& c, const std::string& verdict);
  // The closing parts of scorecard.md: the trap table (docs/benchmarks.md#traps), skipped laws,
  // horizon caps per back-end.
  void EndSuite(const std::vector<std::string>& skipped,
                const std::map<std::string, double>& backend_duration);
  // Writes scorecard.csv, scorecard.md, cases.csv and verdicts.txt.
  void Write(const StagedDirectory& out) const;

 private:
  struct TrapRow {
    std::string law;
    ScoreRow score;
    double dt;
  };
  void WriteTrapTable();

  std::vector<std::string> trap_cases_;
  Scoring scoring_;
  std::map<std::string, std::vector<TrapRow>> trap_rows_;  // by case
  CsvWriter csv_, cases_csv_;
  std::ostringstream md_;
  std::vector<std::vector<std::string>> md_rows_;  // of the current case
  std::vector<std::string> verdicts_;
};

// series_<case>_<law>.csv: t, sigma3, torque error, |u|, max |rate|, attitude error, gamma_i of
// every step of `trace` spaced by `sample_every` seconds (at least every step).
std::string SeriesCsv(const CaseSpec& c, const Trace& trace, double sample_every);

}  // namespace cmglab::bench
