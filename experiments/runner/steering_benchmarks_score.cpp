// Scorecard rows and case verdicts of the steering benchmark suite (docs/benchmarks.md#scorecard).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "cmglab/singularity/classify.hpp"
#include "output.hpp"
#include "steering_benchmarks.hpp"

namespace cmglab::bench {

std::string SingularType(const Array& array, const Eigen::VectorXd& gamma) {
  SingularityOptions o;
  // Classify the nearest singular state whatever the condition number: the caller has already
  // decided that γ is a singular encounter (σ3 below the scoring threshold).
  o.near_singular_condition = 1.0;
  const SingularityType t = ClassifySingularity(array, gamma, o).type;
  return t == SingularityType::kNonsingular ? "" : ToString(t);
}

ScoreRow Score(const CaseSpec& c, const std::string& law, const Trace& result, const Scoring& sc) {
  const ScenarioSeries& tr = result.series;
  ScoreRow r;
  r.case_name = c.name;
  r.law = law;
  r.horizon = result.summary.horizon;
  r.max_torque_error = result.summary.max_torque_error;
  r.rms_torque_error = result.summary.rms_torque_error;
  r.fallback_steps = result.summary.fallback_steps;
  r.final_gamma = result.summary.final_gamma;
  r.seconds = result.summary.seconds;
  const size_t rows = tr.t.size();
  const double dt = rows > 1 ? tr.t[1] - tr.t[0] : c.dt;
  // Trapped: the longest run of steps where the torque is not produced.
  long run = 0, longest = 0, limited = 0;
  r.min_sigma3 = rows ? tr.sigma3[0] : 0;
  size_t first = rows, min_at = rows;
  for (size_t k = 0; k < rows; ++k) {
    const bool judged = tr.u_norm[k] > sc.u_floor;
    const bool missed = judged && tr.torque_error[k] > sc.trap_fraction * tr.u_norm[k];
    run = missed ? run + 1 : 0;
    longest = std::max(longest, run);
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
    r.first_singular_type = SingularType(c.array, g);
  }
  if (const auto* a = std::get_if<AttitudeRunResult>(&result.detail)) {
    r.settling_time = a->stats.settling_time;
    r.peak_attitude_error_deg = a->stats.peak_attitude_error_deg;
    r.final_attitude_error_deg = tr.attitude_error_deg.empty() ? -1 : tr.attitude_error_deg.back();
    r.momentum_drift = a->stats.momentum_drift;
  }
  return r;
}

namespace {
std::string List(const std::vector<std::string>& v, size_t max_items = 6) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < max_items; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > max_items) s += ", … (" + std::to_string(v.size()) + ")";
  return s;
}
}  // namespace

std::string Verdict(const CaseSpec& c, const std::vector<ScoreRow>& rows) {
  std::vector<std::string> trapped, escaped, never, unsettled;
  const ScoreRow* best = nullptr;
  const ScoreRow* fastest = nullptr;
  for (const auto& r : rows) {
    if (r.trapped) trapped.push_back(r.law);
    if (r.first_singular_time < 0) never.push_back(r.law);
    if (r.first_singular_time >= 0 && r.escape_time >= 0) escaped.push_back(r.law);
    if (!best || r.max_torque_error < best->max_torque_error) best = &r;
    if (c.kind == CaseKind::kAttitude) {
      if (r.settling_time < 0)
        unsettled.push_back(r.law);
      else if (!fastest || r.settling_time < fastest->settling_time)
        fastest = &r;
    }
  }
  std::ostringstream v;
  const size_t m = rows.size();
  v << trapped.size() << "/" << m << " laws trapped";
  if (!trapped.empty()) v << " (" << List(trapped) << ")";
  v << "; " << m - never.size() << "/" << m << " meet a singularity (σ3 below threshold)";
  if (!escaped.empty()) v << ", of which " << escaped.size() << " leave it again";
  if (best)
    v << "; smallest max torque error: " << best->law << " ("
      << FormatNumber(std::round(best->max_torque_error * 1e4) / 1e4) << ")";
  if (c.kind == CaseKind::kAttitude) {
    v << "; " << m - unsettled.size() << "/" << m << " settle within 0.1°";
    if (fastest)
      v << " (fastest " << fastest->law << " at "
        << FormatNumber(std::round(fastest->settling_time * 100) / 100) << " s)";
    if (!unsettled.empty()) v << "; not settled: " << List(unsettled);
  }
  return v.str();
}

}  // namespace cmglab::bench
