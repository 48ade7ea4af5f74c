// The scorecard of one scenario run (docs/benchmarks.md#scorecard): whether the law got trapped
// (the commanded torque not produced for longer than a span while the commanded momentum lies
// inside the envelope), how long the torque was lost to saturation instead, when it first met a
// singular state and of which type, whether it left it, and the run's torque, rate and attitude
// figures. Computed from the run's ScenarioResult alone (its series must be recorded), for any
// plant.
//
// Saturation (docs/benchmarks.md#saturation): the commanded momentum after row k is
//   H_c,k = H(γ_0) + Σ_{i≤k} u_i Δt      (the integral of the commands, by the rows' rectangle
//   rule)
// and row k is saturated when |H_c,k| ≥ r(Ĥ_c,k), the envelope radius along its direction
// (cmglab/singularity/surfaces.hpp): no law can deliver such a torque. Only the kinematics plant,
// whose command is a fixed function of time, is judged so; the feedback plants (attitude, rate
// loop) ask a law that falls behind for ever more, so the integral of their commands is no
// momentum a law could have reached: their saturation figures read −1 and every loss counts.
//
//   cmglab::ScenarioResult r = cmglab::RunScenario(s);
//   cmglab::ScenarioScore sc = cmglab::ScoreScenario(s.array, r, s.dt, {});
//   if (sc.trapped) …
#pragma once

#include <string>
#include <vector>

#include "cmglab/sim/scenario.hpp"

namespace cmglab {

struct ScoringOptions {
  double trap_fraction = 0.5;     // "not produced": torque error > this × |u|
  double trap_time = 0.5;         // s: trapped if that lasts longer than this
  double u_floor = 1e-3;          // |u| below this (units of h/s) is not judged
  double singular_sigma3 = 0.05;  // a singular encounter: σ3(F) below this
  double escape_sigma3 = 0.15;    // escaped: σ3 back above this after the first encounter
  // The "inside" figures stop where |H_c| first reaches this fraction of the envelope radius.
  double envelope_fraction = 0.9;
};

struct ScenarioScore {
  bool trapped = false;
  // Longest span with the torque not produced and the commanded momentum inside the envelope (s).
  double trapped_time = 0;
  // All rows with the torque not produced, inside the envelope (s): the torque lost to the law.
  double lost_time = 0;
  // Rows with the torque not produced and the commanded momentum on or beyond the envelope (s):
  // the torque lost to saturation. −1: a feedback plant (attitude, rate loop).
  double saturated_time = -1;
  // First time the commanded momentum reaches the envelope, and envelope_fraction of it (−1:
  // never, or no command recorded).
  double saturation_onset = -1, near_envelope_time = -1;
  // Over the rows before near_envelope_time (all rows if it is never reached; −1: no command
  // recorded): the largest torque error, its rms and the smallest σ3 (docs/benchmarks.md#traps).
  double max_torque_error_inside = -1, rms_torque_error_inside = -1, min_sigma3_inside = -1;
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
  // ScenarioSummary's solve figures: solves, median and largest µs and iterations per solve.
  long solves = 0, relaxed_solves = 0;
  double solve_us_median = -1, solve_us_max = -1, iterations_median = -1, iterations_max = -1;
  Eigen::VectorXd final_gamma;
  double seconds = 0;  // wall time (not bit-reproducible)
};

// Scores `run` (a run of a scenario on `array`); dt: the row spacing when the series has fewer
// than two rows.
ScenarioScore ScoreScenario(const Array& array, const ScenarioResult& run, double dt,
                            const ScoringOptions& options);

// Per series row, |H_c,k| / r(Ĥ_c,k) (0 where H_c,k = 0), as defined above; empty for a plant
// with a feedback command (attitude, rate loop) or an empty series. dt: the row spacing when the
// series has fewer than two rows.
std::vector<double> CommandedMomentumRatio(const Array& array, const ScenarioResult& run,
                                           double dt);

// The type of the singular configuration nearest to γ along its smallest singular direction
// ("elliptic", "hyperbolic", "degenerate"; ClassifySingularity whatever the condition number), or
// "" if γ is not near one.
std::string NearestSingularType(const Array& array, const Eigen::VectorXd& gamma);

}  // namespace cmglab
