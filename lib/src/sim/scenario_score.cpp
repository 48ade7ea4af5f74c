// The scorecard of a scenario run (cmglab/sim/scenario_score.hpp).
#include "cmglab/sim/scenario_score.hpp"

#include <algorithm>

#include "cmglab/singularity/classify.hpp"

namespace cmglab {

std::string NearestSingularType(const Array& array, const Eigen::VectorXd& gamma) {
  SingularityOptions o;
  // Classify the nearest singular state whatever the condition number: the caller has already
  // decided that γ is a singular encounter (σ3 below the scoring threshold).
  o.near_singular_condition = 1.0;
  const SingularityType t = ClassifySingularity(array, gamma, o).type;
  return t == SingularityType::kNonsingular ? "" : ToString(t);
}

ScenarioScore ScoreScenario(const Array& array, const ScenarioResult& run, double dt_default,
                            const ScoringOptions& sc) {
  const ScenarioSeries& tr = run.series;
  ScenarioScore r;
  r.horizon = run.summary.horizon;
  r.max_torque_error = run.summary.max_torque_error;
  r.rms_torque_error = run.summary.rms_torque_error;
  r.fallback_steps = run.summary.fallback_steps;
  r.final_gamma = run.summary.final_gamma;
  r.seconds = run.summary.seconds;
  const size_t rows = tr.t.size();
  const double dt = rows > 1 ? tr.t[1] - tr.t[0] : dt_default;
  // Trapped: the longest run of steps where the torque is not produced.
  long span = 0, longest = 0, limited = 0;
  r.min_sigma3 = rows ? tr.sigma3[0] : 0;
  size_t first = rows, min_at = rows;
  for (size_t k = 0; k < rows; ++k) {
    const bool judged = tr.u_norm[k] > sc.u_floor;
    const bool missed = judged && tr.torque_error[k] > sc.trap_fraction * tr.u_norm[k];
    span = missed ? span + 1 : 0;
    longest = std::max(longest, span);
    limited += tr.rate_limited[k];
    r.max_rate = std::max(r.max_rate, tr.max_abs_rate[k]);
    r.min_sigma3 = std::min(r.min_sigma3, tr.sigma3[k]);
    if (first == rows && tr.sigma3[k] < sc.singular_sigma3) first = min_at = k;
    if (first < rows && r.escape_time < 0) {
      if (tr.sigma3[k] >= sc.escape_sigma3)
        r.escape_time = tr.t[k];
      else if (tr.sigma3[k] < tr.sigma3[min_at])
        min_at = k;  // the deepest point of the first encounter is the one classified
    }
  }
  r.trapped_time = longest * dt;
  r.trapped = r.trapped_time > sc.trap_time;
  r.rate_limit_hit = limited > 0;
  r.rate_limited_time = limited * dt;
  if (first < rows) {
    r.first_singular_time = tr.t[first];
    const Eigen::Map<const Eigen::VectorXd> g(&tr.gamma[min_at * tr.n], tr.n);
    r.first_singular_type = NearestSingularType(array, g);
  }
  if (const auto* a = std::get_if<AttitudeRunResult>(&run.detail)) {
    r.settling_time = a->stats.settling_time;
    r.peak_attitude_error_deg = a->stats.peak_attitude_error_deg;
    r.final_attitude_error_deg = tr.attitude_error_deg.empty() ? -1 : tr.attitude_error_deg.back();
    r.momentum_drift = a->stats.momentum_drift;
  }
  return r;
}

}  // namespace cmglab
