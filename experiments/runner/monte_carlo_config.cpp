// The "monte_carlo" experiment file → Settings (monte_carlo_internal.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "cmglab/sim/torque_batch.hpp"
#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab::mc::internal {

namespace {

Interval ReadRange(const ConfigTable& t, const std::string& key, Interval def, double min,
                   double max) {
  const auto v = t.Numbers(key, std::vector<double>{def.lo, def.hi}, 2);
  if (!(v[0] <= v[1]))
    t.Fail(key, "must be [lo, hi] with lo <= hi (got [" + FormatNumber(v[0]) + ", " +
                    FormatNumber(v[1]) + "])");
  if (v[0] < min || v[1] > max)
    t.Fail(key, "must lie within [" + FormatNumber(min) + ", " + FormatNumber(max) + "] (got [" +
                    FormatNumber(v[0]) + ", " + FormatNumber(v[1]) + "])");
  return {v[0], v[1]};
}

// [monte_carlo] batch = "auto" | 1 | 4 (default "auto": 4 where the CPU has AVX2, else 1).
int ReadBatch(const ConfigTable& mc) {
  const char* expected = "expected \"auto\", 1 or 4";
  if (!mc.Has("batch") || mc.IsString("batch")) {
    const std::string v = mc.String("batch", "auto");
    if (v != "auto") mc.Fail("batch", std::string(expected) + " (got \"" + v + "\")");
    return torque_batch_detail::HasAvx2() ? kTorqueBatchLanes : 1;
  }
  const long long b = mc.Integer("batch");
  if (b != 1 && b != kTorqueBatchLanes)
    mc.Fail("batch", std::string(expected) + " (got " + std::to_string(b) + ")");
  return static_cast<int>(b);
}

}  // namespace

Settings Read(const Config& cfg, bool quick) {
  constexpr double kDeg = std::numbers::pi / 180;
  Settings s;
  const ConfigTable root = cfg.Root();
  const std::string kind = root.String("experiment");
  if (kind != "monte_carlo")
    root.Fail("experiment", "expected \"monte_carlo\" (got '" + kind + "')");
  s.array = ReadArray(root.Table("array"));
  const int n = s.array.size();
  const LawOptions defaults = ReadLawDefaults(root.Table("law"));
  if (defaults.W.size() > 0 && defaults.W.rows() != n)
    root.Table("law").Fail("W_diag", "expected " + std::to_string(n) + " entries");
  s.cases = ReadCases(root, "cases", defaults, &s.skipped);
  if (s.cases.empty()) root.Fail("cases", "no case can run (their back-ends are not compiled in)");

  const ConfigTable mc = root.Table("monte_carlo", true);
  s.runs = mc.Integer("runs", std::nullopt, 1, 10'000'000);
  s.seed = static_cast<uint64_t>(mc.Integer("seed", std::nullopt, 0));
  const long quick_runs = mc.Integer("quick_runs", 16, 1, 10'000'000);
  s.batch = ReadBatch(mc);
  const double quick_duration = mc.Number("quick_duration", 2.0, Range::Positive());

  const ConfigTable sim = root.Table("simulation");
  s.sim.dt = sim.Number("dt", 0.001, Range::Positive());
  s.sim.duration = sim.Number("duration", 40.0, Range::Positive());
  s.sim.record = false;
  s.sim.report_index = false;  // runs.csv has no index column
  if (s.sim.duration / s.sim.dt > 1e8) sim.Fail("dt", "gives more than 1e8 steps per run");
  if (std::lround(s.sim.duration / s.sim.dt) < 1) sim.Fail("duration", "gives no step");

  const ConfigTable st = root.Table("start");
  const Interval deg = ReadRange(st, "angle_deg", {-180, 180}, -360, 360);
  s.angle = {deg.lo * kDeg, deg.hi * kDeg};
  s.max_start_condition = st.Number("max_condition_number", 0.0, Range::NonNegative());
  if (s.max_start_condition > 0 && s.max_start_condition < 1)
    st.Fail("max_condition_number", "must be 0 (accept every start) or >= 1 (got " +
                                        FormatNumber(s.max_start_condition) + ")");
  s.max_attempts = st.Integer("max_attempts", 1000, 1, 1'000'000'000);

  const ConfigTable tq = root.Table("torque");
  s.terms = static_cast<int>(tq.Integer("terms", 2, 1, 100));
  s.amplitude = ReadRange(tq, "amplitude", {0.25, 0.75}, 0, 1e6);
  s.frequency = ReadRange(tq, "frequency", {0.5, 2.5}, 0, 1e6);
  const Interval ph = ReadRange(tq, "phase_deg", {-180, 180}, -1e6, 1e6);
  s.phase = {ph.lo * kDeg, ph.hi * kDeg};
  s.feasible_fraction = tq.Number("feasible_fraction", 0.8, Range::Closed(0, 1));
  s.sim.torque_recurrence = tq.Bool("recurrence", false);

  const ConfigTable sum = root.Table("summary");
  s.condition_threshold = sum.Number("condition_threshold", 20.0, Range::Closed(1, 1e308));
  s.bootstrap = static_cast<int>(sum.Integer("bootstrap_resamples", 2000, 1, 1'000'000));
  s.confidence = sum.Number("confidence", 0.95, Range::Open(0, 1));
  s.alpha = sum.Number("alpha", 0.05, Range::Open(0, 1));
  cfg.Finish();

  s.quick = quick;
  if (quick) {
    s.runs = std::min(s.runs, quick_runs);
    s.sim.duration = std::min(s.sim.duration, quick_duration);
  }
  return s;
}

MonteCarloDrawOptions DrawOptions(const Settings& s) {
  MonteCarloDrawOptions o;
  o.angle = {s.angle.lo, s.angle.hi};
  o.max_start_condition = s.max_start_condition;
  o.max_attempts = s.max_attempts;
  o.terms = s.terms;
  o.amplitude = {s.amplitude.lo, s.amplitude.hi};
  o.frequency = {s.frequency.lo, s.frequency.hi};
  o.phase = {s.phase.lo, s.phase.hi};
  o.feasible_fraction = s.feasible_fraction;
  o.dt = s.sim.dt;
  o.duration = s.sim.duration;
  return o;
}

}  // namespace cmglab::mc::internal
