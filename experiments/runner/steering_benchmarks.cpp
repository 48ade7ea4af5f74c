// Experiment "steering_benchmarks" (docs/benchmarks.md): every law of `laws` on every case of
// `case_names` (constant torque into the pyramid's singular states, rest-to-rest roll manoeuvres,
// the paper's §4.2 and §4.3 scenarios), scored into DIR/steering_benchmarks/scorecard.csv/.md,
// cases.csv, series_<case>_<law>.csv for the figure laws (steering_benchmarks_report.cpp), and
// steering_benchmarks.png.
#include "steering_benchmarks.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "case_name.hpp"
#include "cmglab/util.hpp"
#include "experiment.hpp"
#include "output.hpp"
#include "steering_benchmarks_report.hpp"

namespace cmglab {

namespace {
using bench::CaseKind;
using bench::CaseSpec;
using bench::ScoreRow;

constexpr double kDeg = std::numbers::pi / 180;

struct BenchSettings {
  std::vector<CaseSpec> cases;
  std::vector<std::pair<std::string, LawOptions>> laws;
  std::vector<std::string> skipped;
  std::map<std::string, double> backend_duration;  // horizon cap per back-end (s)
  bench::Scoring scoring;
  std::vector<std::string> trap_cases;  // [scoring] trap_cases: the trap table's cases
  double quick_duration = 2.0;
  double sample_every = 0.01;
  std::vector<std::string> figure_laws;
};

Eigen::VectorXd Degrees(const ConfigTable& t, const std::string& key, int n) {
  const auto g = t.Numbers(key, std::vector<double>(n, 0.0), n);
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) r[i] = g[i] * kDeg;
  return r;
}

// q = [x, y, z, w] (scalar last, as WBH 2001 write q = (q1, q2, q3, q4)), unit within 1e-6.
Eigen::Quaterniond ReadQuaternion(const ConfigTable& t, const std::string& key,
                                  const std::vector<double>& def) {
  const auto v = t.Numbers(key, def, 4);
  const Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
  if (!(std::abs(q.norm() - 1) < 1e-6)) t.Fail(key, "must be a unit quaternion [x, y, z, w]");
  return q.normalized();
}

void ReadAttitude(const ConfigTable& t, CaseSpec* c) {
  const auto J = t.Numbers("J_diag", std::vector<double>{21400, 20100, 5000}, 3);
  for (double v : J)
    if (!(v > 0)) t.Fail("J_diag", "entries must be > 0");
  c->plant.J = Vec3(J[0], J[1], J[2]).asDiagonal();
  c->plant.h0 = t.Number("h0", 1000.0, Range::Positive());
  c->plant.I_cg = t.Number("I_cg", 0.0, Range::NonNegative());
  c->plant.I_ch = t.Number("I_ch", 0.0, Range::NonNegative());
  c->plant.I_cf = t.Number("I_cf", 0.0, Range::NonNegative());
  try {
    c->plant.servo.mode = GimbalServoModeFromString(t.String("servo", "ideal"));
    c->attitude.rate_limit_mode = RateLimitModeFromString(t.String("rate_limit_mode", "scale"));
  } catch (const std::invalid_argument& e) {
    t.Fail(t.Has("servo") ? "servo" : "rate_limit_mode", e.what());
  }
  c->plant.servo.time_constant = t.Number("servo_time_constant", 0.005, Range::Positive());
  c->plant.servo.step_tolerance = t.Number("servo_step_tolerance", 1e-12, Range::Closed(0, 1e-3));
  std::string error;
  if (!c->plant.IsValid(&error)) t.Fail("servo", error);
  AttitudeRunOptions& o = c->attitude;
  o.q0 = ReadQuaternion(t, "q0", {0, 0, 0, 1});
  o.q_target = ReadQuaternion(t, "q_target", {0.4, 0, 0, std::sqrt(0.84)});
  o.omega0 = ToVec3(t.Numbers("omega0", std::vector<double>{0, 0, 0}, 3));
  o.accel_limit = t.Number("accel_limit", 0.0, Range::NonNegative());
  if (o.accel_limit > 0 && c->plant.servo.mode == GimbalServoMode::kIdeal)
    t.Fail("accel_limit", "needs servo = \"first_order\" or \"pi\"");
  o.settle_deg = t.Number("settle_deg", 0.1, Range::Positive());
  QuaternionFeedbackOptions& q = o.control;
  q.omega_n = t.Number("omega_n", q.omega_n, Range::Positive());
  q.zeta = t.Number("zeta", q.zeta, Range::Positive());
  q.integral_time = t.Number("integral_time", 0.0, Range::NonNegative());
  q.slew_rate_limit = t.Number("slew_rate_limit", 0.0, Range::NonNegative());
  q.cancel_gyroscopic = t.Bool("cancel_gyroscopic", false);
  try {
    q.form = FeedbackFormFromString(t.String("feedback", "wwa1989"));
  } catch (const std::invalid_argument& e) {
    t.Fail("feedback", e.what());
  }
  q.axis_accel = ToVec3(t.Numbers("axis_accel", std::vector<double>{0, 0, 0}, 3));
  q.integral_reset_error = t.Number("integral_reset_error", 0.0, Range::NonNegative());
  if (!q.IsValid(&error)) t.Fail(t.Has("axis_accel") ? "axis_accel" : "feedback", error);
}

CaseSpec ReadCase(const ConfigTable& t, const std::string& name) {
  CaseSpec c;
  c.name = name;
  c.kind_name = t.String("kind");
  c.source = t.String("source", "");
  const std::map<std::string, CaseKind> kinds = {{"constant_torque", CaseKind::kConstantTorque},
                                                 {"attitude", CaseKind::kAttitude},
                                                 {"paper_4_2", CaseKind::kTorqueGeneration},
                                                 {"paper_4_3", CaseKind::kSpacecraftControl}};
  const auto it = kinds.find(c.kind_name);
  if (it == kinds.end())
    t.Fail("kind", "unknown kind '" + c.kind_name +
                       "' (known: constant_torque, attitude, paper_4_2, paper_4_3)");
  c.kind = it->second;
  const bool paper =
      c.kind == CaseKind::kTorqueGeneration || c.kind == CaseKind::kSpacecraftControl;
  // Valk et al. 2018 and WBH 2001 use β = acos(0.6) = 53.13°; the paper (§4.2, §4.3) 54.74°.
  const double beta_def = paper ? kDefaultSkew / kDeg : std::acos(0.6) / kDeg;
  const double beta = t.Number("beta_deg", beta_def, Range::Open(0, 90));
  c.beta_deg = beta;
  try {
    c.array = MakeArray(t.String("array", "pyramid4"), beta * kDeg);
  } catch (const std::invalid_argument& e) {
    t.Fail("array", e.what());
  }
  const int n = c.array.size();
  c.gamma0 = Degrees(t, "gamma0_deg", n);
  const double dt_def = c.kind == CaseKind::kAttitude            ? 0.01
                        : c.kind == CaseKind::kSpacecraftControl ? 0.1
                                                                 : 0.001;
  c.dt = t.Number("dt", dt_def, Range::Positive());
  const double dur_def = c.kind == CaseKind::kConstantTorque     ? 6.0
                         : c.kind == CaseKind::kAttitude         ? 20.0
                         : c.kind == CaseKind::kTorqueGeneration ? 40.0
                                                                 : 200.0;
  c.duration = t.Number("duration", dur_def, Range::Positive());
  if (c.duration / c.dt > 1e7) t.Fail("dt", "gives more than 1e7 steps");
  if (!paper) c.rate_limit = t.Number("rate_limit", 2.0, Range::NonNegative());
  switch (c.kind) {
    case CaseKind::kConstantTorque:
      c.torque = ToVec3(t.Numbers("torque", std::nullopt, 3));
      break;
    case CaseKind::kAttitude:
      ReadAttitude(t, &c);
      break;
    case CaseKind::kTorqueGeneration: {
      const Vec3 a = ToVec3(t.Numbers("amplitude", std::vector<double>{1, 1, 1}, 3));
      const auto f2 = t.Numbers("frequency_squared", std::vector<double>{1, 5, 3}, 3);
      for (double f : f2)
        if (f < 0) t.Fail("frequency_squared", "entries must be >= 0");
      const Vec3 w(std::sqrt(f2[0]), std::sqrt(f2[1]), std::sqrt(f2[2]));
      c.sinusoid = TorqueProfile::Sinusoids(
          a, w, ToVec3(t.Numbers("phase", std::vector<double>{1, -1, 0}, 3)));
      break;
    }
    case CaseKind::kSpacecraftControl:
      c.inertia_model = t.String("inertia_model", "paper");
      try {
        InertiaModelFromString(c.inertia_model);
      } catch (const std::invalid_argument& e) {
        t.Fail("inertia_model", e.what());
      }
      break;
  }
  return c;
}

BenchSettings ReadBench(const Config& cfg, const ExperimentContext& ctx) {
  BenchSettings s;
  const ConfigTable root = cfg.Root();
  const ConfigTable cases = root.Table("case", true);
  const auto names = root.Strings("case_names", std::nullopt);
  if (names.empty()) root.Fail("case_names", "needs at least one case");
  for (const auto& name : names) {
    for (const auto& c : s.cases)
      if (c.name == name) root.Fail("case_names", "case '" + name + "' is listed twice");
    if (!cases.Has(name))
      root.Fail("case_names", "case '" + name + "' has no [case.\"" + name + "\"] table");
    s.cases.push_back(ReadCase(cases.Table(name), name));
  }
  const LawOptions defaults = ReadLawDefaults(root.Table("law"));
  s.laws = ReadCases(root, "laws", defaults, &s.skipped);
  const ConfigTable bd = root.Table("backends").Table("max_duration");
  for (const std::string& b : BackendTokens())
    if (bd.Has(b)) s.backend_duration[b] = bd.Number(b, std::nullopt, Range::Positive());
  // A law's name caps that law's cases whatever their back-end (e.g. mpc, which solves an NLP
  // over its horizon every h seconds).
  for (const std::string& l : SteeringLawNames())
    if (bd.Has(l)) s.backend_duration[l] = bd.Number(l, std::nullopt, Range::Positive());
  const ConfigTable sc = root.Table("scoring");
  bench::Scoring& k = s.scoring;
  k.trap_fraction = sc.Number("trap_fraction", k.trap_fraction, Range::Open(0, 1e308));
  k.trap_time = sc.Number("trap_time", k.trap_time, Range::NonNegative());
  k.u_floor = sc.Number("u_floor", k.u_floor, Range::NonNegative());
  k.singular_sigma3 = sc.Number("singular_sigma3", k.singular_sigma3, Range::Positive());
  k.escape_sigma3 = sc.Number("escape_sigma3", k.escape_sigma3, Range::Positive());
  if (k.escape_sigma3 < k.singular_sigma3) sc.Fail("escape_sigma3", "must be >= singular_sigma3");
  k.envelope_fraction =
      sc.Number("envelope_fraction", k.envelope_fraction, Range{0, 1, true, false});
  s.trap_cases = sc.Strings("trap_cases", std::vector<std::string>{});
  for (const auto& name : s.trap_cases)
    if (std::none_of(s.cases.begin(), s.cases.end(),
                     [&](const CaseSpec& c) { return c.name == name; }))
      sc.Fail("trap_cases", "case '" + name + "' is not in case_names");
  const ConfigTable sim = root.Table("simulation");
  s.quick_duration = sim.Number("quick_duration", 2.0, Range::Positive());
  s.sample_every = sim.Number("sample_every", 0.01, Range::Positive());
  s.figure_laws = root.Table("figures").Strings(
      "laws", std::vector<std::string>{"pinv", "sr", "gsr", "lee-V3", "lee-V3-th0.1"});
  cfg.Finish();
  if (ctx.quick)
    for (auto& c : s.cases) c.duration = std::min(c.duration, s.quick_duration);
  return s;
}

// One (case, law) run, capped at the law's back-end's max_duration.
bench::Trace RunCase(const BenchSettings& s, const CaseSpec& c, const std::string& law_name,
                     const LawOptions& lo) {
  double cap = 0;  // the smaller of the law's and the back-end's cap (0: none)
  for (const std::string& key : {lo.law, lo.backend}) {
    const auto it = s.backend_duration.find(key);
    if (it != s.backend_duration.end()) cap = cap > 0 ? std::min(cap, it->second) : it->second;
  }
  try {
    return bench::RunBenchCase(c, lo, cap);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("steering_benchmarks: case " + c.name + ", law " + law_name + ": " +
                             e.what());
  }
}

bool IsFigureLaw(const BenchSettings& s, const std::string& law_name) {
  return std::find(s.figure_laws.begin(), s.figure_laws.end(), law_name) != s.figure_laws.end();
}

// steering_benchmarks.png from the staged files; a note when the plot script cannot run.
void RunFigures(const BenchSettings& s, const StagedDirectory& out, ExperimentReport* rep) {
  std::string cases, laws;
  for (const auto& c : s.cases) cases += (cases.empty() ? "" : ",") + c.name;
  for (const auto& l : s.figure_laws) laws += (laws.empty() ? "" : ",") + l;
  const std::string why =
      RunPlotScript(DataDir() / "experiments" / "plots" / "steering_benchmarks.py",
                    {out.staging().string(), cases, laws});
  if (!why.empty()) rep->notes.push_back(why);
}

}  // namespace

ExperimentReport RunSteeringBenchmarks(const Config& cfg, const ExperimentContext& ctx) {
  const BenchSettings s = ReadBench(cfg, ctx);
  StagedDirectory out(ctx.out_dir, "steering_benchmarks");
  bench::Scorecard card(s.scoring, s.trap_cases);
  for (const CaseSpec& c : s.cases) {
    std::vector<ScoreRow> rows;
    for (const auto& [law_name, lo] : s.laws) {
      const bench::Trace tr = RunCase(s, c, law_name, lo);
      rows.push_back(bench::Score(c, law_name, tr, s.scoring));
      card.AddRow(c, law_name, rows.back());
      if (IsFigureLaw(s, law_name))
        out.WriteText("series_" + c.name + "_" + law_name + ".csv",
                      bench::SeriesCsv(c, tr, s.sample_every));
    }
    const std::string v = bench::Verdict(c, rows);
    Log(ctx, "steering_benchmarks: " + c.name + ": " + v);
    card.EndCase(c, v);
  }
  card.EndSuite(s.skipped, s.backend_duration);
  card.Write(out);
  ExperimentReport rep{"steering_benchmarks", out.final_path(), {}, {}};
  for (const auto& k : s.skipped) rep.notes.push_back("skipped law " + k);
  if (ctx.plots) RunFigures(s, out, &rep);
  out.Commit();
  return rep;
}

}  // namespace cmglab
