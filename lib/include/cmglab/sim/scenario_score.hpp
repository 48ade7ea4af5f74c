// The scorecard of one scenario run (docs/benchmarks.md#scorecard): whether the law got trapped
// (the commanded torque not produced for longer than a span), when it first met a singular state
// and of which type, whether it left it, and the run's torque, rate and attitude figures. Computed
// from the run's ScenarioResult alone (its series must be recorded), for any plant.
//
//   cmglab::ScenarioResult r = cmglab::RunScenario(s);
//   cmglab::ScenarioScore sc = cmglab::ScoreScenario(s.array, r, s.dt, {});
//   if (sc.trapped) …
#pragma once

#include <string>

#include "cmglab/sim/scenario.hpp"

namespace cmglab {

struct ScoringOptions {
  double trap_fraction = 0.5;     // "not produced": torque error > this × |u|
  double trap_time = 0.5;         // s: trapped if that lasts longer than this
  double u_floor = 1e-3;          // |u| below this (units of h/s) is not judged
  double singular_sigma3 = 0.05;  // a singular encounter: σ3(F) below this
  double escape_sigma3 = 0.15;    // escaped: σ3 back above this after the first encounter
};

struct ScenarioScore {
  bool trapped = false;
  double trapped_time = 0;          // longest span with the torque not produced (s)
  double first_singular_time = -1;  // −1: none
  // Type of the deepest state of the first encounter (NearestSingularType); "" without one.
  std::string first_singular_type;
  double escape_time = -1;                            // −1: none
  double max_torque_error = 0, rms_torque_error = 0;  // ScenarioSummary's
  double max_rate = 0, min_sigma3 = 0;                // over the series rows
  bool rate_limit_hit = false;
  double rate_limited_time = 0;  // rows with the rate limit acting × row spacing (s)
  // Attitude plant only (−1 otherwise): settling time (−1: never), peak and final error, and the
  // plant's momentum drift.
  double settling_time = -1, peak_attitude_error_deg = -1, final_attitude_error_deg = -1;
  double momentum_drift = -1;
  double horizon = 0;
  long fallback_steps = 0;
  Eigen::VectorXd final_gamma;
  double seconds = 0;  // wall time (not bit-reproducible)
};

// Scores `run` (a run of a scenario on `array`); dt: the row spacing when the series has fewer
// than two rows.
ScenarioScore ScoreScenario(const Array& array, const ScenarioResult& run, double dt,
                            const ScoringOptions& options);

// The type of the singular configuration nearest to γ along its smallest singular direction
// ("elliptic", "hyperbolic", "degenerate"; ClassifySingularity whatever the condition number), or
// "" if γ is not near one.
std::string NearestSingularType(const Array& array, const Eigen::VectorXd& gamma);

}  // namespace cmglab
