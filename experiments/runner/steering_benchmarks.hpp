// Experiment "steering_benchmarks": the standard hard cases of CMG steering, scored for every law
// and back-end (docs/benchmarks.md). Internal to the runner: settings, the scenario of each
// (case, law) pair (run by the library's engine, cmglab/sim/scenario.hpp) and its scorecard row
// (the library's ScoreScenario, cmglab/sim/scenario_score.hpp).
//
//   steering_benchmarks.cpp        reading the TOML, the loop over (case, law)
//   steering_benchmarks_report.cpp the output files: scorecard.csv/.md, cases.csv, verdicts,
//                                  series of the figure laws
//   steering_benchmarks_cases.cpp  the Scenario of one (case, law): constant torque, attitude
//                                  manoeuvre, the paper's §4.2 and §4.3 scenarios
//   steering_benchmarks_score.cpp  scorecard row of a run; verdict of a case
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/sim/scenario.hpp"
#include "cmglab/sim/scenario_score.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {
class CsvWriter;
}

namespace cmglab::bench {

enum class CaseKind { kConstantTorque, kAttitude, kTorqueGeneration, kSpacecraftControl };
std::string ToString(CaseKind k);  // "constant_torque" | "attitude" | "paper_4_2" | "paper_4_3"

struct CaseSpec {
  std::string name, kind_name, source;
  CaseKind kind = CaseKind::kConstantTorque;
  Array array = MakePyramid(4, kDefaultSkew);
  double beta_deg = 0;
  Eigen::VectorXd gamma0;  // rad
  double dt = 0.001, duration = 6.0;
  double rate_limit = 0;  // rad/s, per gimbal; 0 = off
  // constant_torque: u (units of h per second).
  Vec3 torque = Vec3::Zero();
  // attitude.
  AttitudePlant plant;
  AttitudeRunOptions attitude;
  // paper_4_2: u^c = a sin(w t + phi).
  TorqueProfile sinusoid = TorqueProfile::Paper();
  // paper_4_3: Table 1 spacecraft, the rate loop of eq. (25).
  std::string inertia_model = "paper";
};

using Scoring = ScoringOptions;  // cmglab/sim/scenario_score.hpp

// One (case, law) run: the scenario engine's result, every row of the series one step.
using Trace = ScenarioResult;

// A scorecard row: the run's score (cmglab/sim/scenario_score.hpp) and what it is of.
struct ScoreRow : ScenarioScore {
  std::string case_name, law;
};

// The scenario of one (case, law) over `duration` seconds.
Scenario ToScenario(const CaseSpec& c, const LawOptions& law, double duration);
// Runs one (case, law) (max_duration > 0 caps the case's duration); throws
// std::invalid_argument for options the plant rejects.
Trace RunBenchCase(const CaseSpec& c, const LawOptions& law, double max_duration);
ScoreRow Score(const CaseSpec& c, const std::string& law, const Trace& trace, const Scoring& s);
// One line on a case from its rows.
std::string Verdict(const CaseSpec& c, const std::vector<ScoreRow>& rows);

// The "Steering benchmarks" section of EVALUATION.md from DIR/steering_benchmarks/ ("n/a" if the
// experiment did not run); its numbers are also added to *csv (table, row, column, value).
std::string EvaluationSection(const std::filesystem::path& dir, CsvWriter* csv);

}  // namespace cmglab::bench
