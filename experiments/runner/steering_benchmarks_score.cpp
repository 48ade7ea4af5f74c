// Scorecard rows (the library's ScoreScenario) and case verdicts of the steering benchmark
// suite (docs/benchmarks.md#scorecard).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "output.hpp"
#include "steering_benchmarks.hpp"

namespace cmglab::bench {

ScoreRow Score(const CaseSpec& c, const std::string& law, const Trace& trace, const Scoring& s) {
  ScoreRow r;
  static_cast<ScenarioScore&>(r) = ScoreScenario(c.array, trace, c.dt, s);
  r.case_name = c.name;
  r.law = law;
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
