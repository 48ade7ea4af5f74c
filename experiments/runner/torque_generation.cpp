// Experiment "torque_generation" (paper §4.2, Figs. 3–4): track u^c(t) from γ(0) with each case's
// steering law, explicit Euler (eq. 24), and record torque error and condition number.
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "case_name.hpp"
#include "case_pool.hpp"
#include "cmglab/sim/scenario.hpp"
#include "cmglab/util.hpp"
#include "experiment.hpp"
#include "output.hpp"

namespace cmglab {

namespace {
struct TorqueSettings {
  Array array = MakePyramid(4, kDefaultSkew);
  TorqueRunOptions run;
  Eigen::VectorXd gamma0;
  TorqueProfile torque = TorqueProfile::Paper();
  std::vector<std::pair<std::string, LawOptions>> cases;
  std::vector<std::string> skipped;
  std::vector<std::string> fig3, fig4;
  // [backends] duration = { ipopt = 10.0, … }: horizon of the cases of a solver back-end
  // (absent: the [simulation] duration).
  std::map<std::string, double> backend_duration;
};

TorqueSettings ReadTorque(const Config& cfg, const ExperimentContext& ctx) {
  TorqueSettings s;
  const ConfigTable root = cfg.Root();
  s.array = ReadArray(root.Table("array"));
  const int n = s.array.size();
  const ConfigTable sim = root.Table("simulation");
  s.run.duration = sim.Number("duration", 40.0, Range::Positive());
  s.run.dt = sim.Number("dt", 0.001, Range::Positive());
  const double sample = sim.Number("sample_every", 0.01, Range::Positive());
  s.run.sample_stride = std::max(1L, std::lround(sample / s.run.dt));
  if (s.run.duration / s.run.dt > 1e8) sim.Fail("dt", "gives more than 1e8 steps");
  const auto g0 = sim.Numbers("gamma0_deg", std::vector<double>(n, 0.0), n);
  s.gamma0.resize(n);
  for (int i = 0; i < n; ++i) s.gamma0[i] = g0[i] * std::numbers::pi / 180;
  const ConfigTable tq = root.Table("torque");
  const Vec3 amplitude = ToVec3(tq.Numbers("amplitude", std::vector<double>{1, 1, 1}, 3));
  const auto f2 = tq.Numbers("frequency_squared", std::vector<double>{1, 5, 3}, 3);
  for (double f : f2)
    if (f < 0) tq.Fail("frequency_squared", "entries must be >= 0");
  const Vec3 frequency(std::sqrt(f2[0]), std::sqrt(f2[1]), std::sqrt(f2[2]));
  const Vec3 phase = ToVec3(tq.Numbers("phase", std::vector<double>{1, -1, 0}, 3));
  s.torque = TorqueProfile::Sinusoids(amplitude, frequency, phase);
  const LawOptions defaults = ReadLawDefaults(root.Table("law"));
  if (defaults.W.size() > 0 && defaults.W.rows() != n)
    root.Table("law").Fail("W_diag", "expected " + std::to_string(n) + " entries");
  s.cases = ReadCases(root, "cases", defaults, &s.skipped);
  const ConfigTable figs = root.Table("figures");
  s.fig3 = figs.Strings("fig3", std::vector<std::string>{"pinv", "lee-V1", "lee-V2", "lee-V3"});
  s.fig4 = figs.Strings("fig4", std::vector<std::string>{"lee-V2-th0.1", "lee-V3-th0.1"});
  const ConfigTable sum = root.Table("summary");
  s.run.error_threshold = sum.Number("error_threshold", 0.1, Range::Positive());
  s.run.favourable_condition = sum.Number("condition_threshold", 10.0, Range::Positive());
  s.run.ill_conditioned = sum.Number("ill_conditioned", 20.0, Range::Positive());
  s.run.encounter_condition = sum.Number("encounter_threshold", 20.0, Range::NonNegative());
  const ConfigTable bd = root.Table("backends").Table("duration");
  for (const std::string& b : BackendTokens())
    if (bd.Has(b)) s.backend_duration[b] = bd.Number(b, std::nullopt, Range::Positive());
  cfg.Finish();
  if (ctx.quick) s.run.duration = std::min(s.run.duration, 2.0);
  for (auto& [b, d] : s.backend_duration)
    if (ctx.quick) d = std::min(d, 2.0);
  return s;
}

// The scenario of one case (cmglab/sim/scenario.hpp): the gimbal-kinematics plant, u^c, explicit
// Euler; a solver back-end's cases over its own horizon if the TOML gives one.
Scenario CaseScenario(const TorqueSettings& s, const std::string& name, const LawOptions& o) {
  Scenario sc = TorqueScenario(s.array, s.gamma0, s.torque, o, s.run);
  sc.name = name;
  if (const auto it = s.backend_duration.find(o.backend); it != s.backend_duration.end())
    sc.duration = it->second;
  return sc;
}

// The typed result of the experiment: every case's run, in case order.
struct CaseRun {
  std::string name;
  LawOptions options;
  LawOptions effective;  // the law's own options (a back-end uses the exact Hessian)
  TorqueRunResult result;
};

// Every case, concurrently (a back-end that is not thread-safe, Ipopt, one case at a time;
// case_pool.hpp), into its own slot: the same bits for any thread count.
std::vector<CaseRun> Compute(const TorqueSettings& s, const ExperimentContext& ctx) {
  return RunCasesConcurrently<CaseRun>(
      s.cases.size(), ctx.threads,
      [&](size_t i) { return !SteeringBackendIsThreadSafe(s.cases[i].second.backend); },
      [&](size_t i) {
        const auto& [name, o] = s.cases[i];
        ScenarioResult r = RunScenario(CaseScenario(s, name, o));
        return CaseRun{name, o, r.law, std::get<TorqueRunResult>(std::move(r.detail))};
      });
}

// ---- Writers -------------------------------------------------------------------------------

std::string SeriesCsv(const TorqueRunResult& r, int n) {
  std::vector<std::string> header = {"t"};
  for (int i = 1; i <= n; ++i) header.push_back("gamma" + std::to_string(i));
  for (int i = 1; i <= n; ++i) header.push_back("rate" + std::to_string(i));
  // peak_*: the maxima over the steps a row stands for (t … t + sample_every): the figures plot
  // them, so a plotted peak is the summary's peak.
  for (const char* h : {"uc1", "uc2", "uc3", "torque_error", "condition_number", "index_value",
                        "peak_torque_error", "peak_condition_number"})
    header.push_back(h);
  CsvWriter series(header);
  std::vector<double> row;
  for (const auto& smp : r.samples) {
    row.assign(1, smp.t);
    for (int i = 0; i < n; ++i) row.push_back(smp.gamma[i]);
    for (int i = 0; i < n; ++i) row.push_back(smp.rates[i]);
    for (int i = 0; i < 3; ++i) row.push_back(smp.uc[i]);
    row.push_back(smp.torque_error);
    row.push_back(smp.condition_number);
    row.push_back(smp.index_value);
    row.push_back(smp.peak_torque_error);
    row.push_back(smp.peak_condition_number);
    series.Row(row);
  }
  return series.text();
}

std::vector<std::string> SummaryHeader(int n) {
  std::vector<std::string> h = {"case",
                                "law",
                                "index",
                                "hessian",
                                "backend",
                                "max_torque_error",
                                "rms_torque_error",
                                "max_condition_number",
                                "mean_condition_number",
                                "max_rate_norm",
                                "min_sigma3",
                                "max_index_value"};
  for (int i = 1; i <= n; ++i) h.push_back("final_gamma" + std::to_string(i));
  for (const char* c : {"b_indefinite_steps", "b_modified_steps", "limited_steps", "fallback_steps",
                        "infinite_steps", "steps", "excess_error_steps", "excess_error_episodes",
                        "excess_error_ill_conditioned_steps", "fraction_favourable", "ns_per_step",
                        "mean_solve_us", "max_rate_deviation", "singular_encounters",
                        "elliptic_encounters", "hyperbolic_encounters", "degenerate_encounters"})
    h.push_back(c);
  return h;
}

double NsPerStep(const TorqueRunStats& st) { return st.steps ? 1e9 * st.seconds / st.steps : 0; }
double MeanSolveUs(const TorqueRunStats& st) {
  return st.solver_steps ? st.solver_time_us / st.solver_steps : 0;
}

std::vector<std::string> SummaryCells(const CaseRun& c, int n) {
  const LawOptions& o = c.options;
  const TorqueRunStats& st = c.result.stats;
  std::vector<std::string> cells = {c.name,
                                    o.law,
                                    o.law == "lee" ? ToString(o.index) : "",
                                    o.law == "lee" ? ToString(c.effective.hessian) : "",
                                    o.backend,
                                    FormatNumber(st.max_torque_error),
                                    FormatNumber(st.rms_torque_error),
                                    FormatNumber(st.max_condition_number),
                                    FormatNumber(st.mean_condition_number),
                                    FormatNumber(st.max_rate_norm),
                                    FormatNumber(st.min_sigma3),
                                    FormatNumber(st.max_index_value)};
  for (int i = 0; i < n; ++i) cells.push_back(FormatNumber(st.final_gamma[i]));
  for (long v : {st.b_indefinite_steps, st.b_modified_steps, st.limited_steps, st.fallback_steps,
                 st.nonfinite_steps, st.steps})
    cells.push_back(std::to_string(v));
  for (long v :
       {st.excess_error_steps, st.excess_error_episodes, st.excess_error_ill_conditioned_steps})
    cells.push_back(std::to_string(v));
  cells.push_back(FormatNumber(st.fraction_favourable));
  cells.push_back(FormatNumber(std::round(NsPerStep(st))));
  cells.push_back(FormatNumber(std::round(100 * MeanSolveUs(st)) / 100));
  cells.push_back(FormatNumber(st.max_solver_deviation));
  for (long v :
       {st.encounters, st.elliptic_encounters, st.hyperbolic_encounters, st.degenerate_encounters})
    cells.push_back(std::to_string(v));
  return cells;
}

void LogCase(const ExperimentContext& ctx, const CaseRun& c) {
  const TorqueRunStats& st = c.result.stats;
  std::ostringstream line;
  line << "torque_generation: " << c.name << ": max torque error " << st.max_torque_error
       << ", max condition number " << st.max_condition_number << ", " << std::lround(NsPerStep(st))
       << " ns/step";
  if (st.solver_steps > 0)
    line << ", " << st.solver_fallback_steps << " solver fallbacks in " << st.steps << " steps, "
         << MeanSolveUs(st) << " us/solve";
  Log(ctx, line.str());
}

std::string SummaryMarkdown(const TorqueSettings& s, const std::vector<std::string>& header,
                            const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream mdt;
  mdt << "# Torque generation (paper §4.2, Figs. 3–4)\n\n"
      << "Array " << s.array.name() << ", explicit Euler dt = " << s.run.dt << " over "
      << s.run.duration
      << " s, u^c = a sin(w t + phi). Torque error e_k = |F(gamma_{k+1}) "
         "rate_k - u^c(t_k)|; statistics over every step. Case names: "
         "law[-index][-exact][-th<Th>][-floor][-rl<rate>][-<backend>]; lee cases without -exact "
         "use the paper's Hessian approximation; solver back-end cases (-ceres, -ipopt, -nlopt: "
         "eq. (8) solved numerically every step, problem 'full') always use the exact one, and "
         "count in fallback_steps the steps where a solve failed and eq. (7) was used instead; "
         "max_rate_deviation: their largest |rate - eq. (7) rate| at the same state (0 for the "
         "analytic laws). "
         "excess_error_*: steps (and episodes of consecutive "
         "steps) with torque error > "
      << s.run.error_threshold << ", and of those the steps with condition number > "
      << s.run.ill_conditioned << "; fraction_favourable: steps with condition number < "
      << s.run.favourable_condition
      << ". ns_per_step and mean_solve_us (the back-end's solve alone) are wall times on the "
         "machine that ran it (not reproducible bit for bit; everything else is).\n";
  for (const auto& [b, d] : s.backend_duration)
    mdt << "\nCases of back-end " << b << " run for " << d << " s (steps column).\n";
  mdt << "\n" << MarkdownTable(header, rows);
  if (!s.skipped.empty()) {
    mdt << "\nSkipped cases:\n";
    for (const auto& k : s.skipped) mdt << "- " << k << "\n";
  }
  return mdt.str();
}

// The figures (plots/torque_generation.py) of the cases that ran; a note if they are not drawn.
void DrawFigures(const TorqueSettings& s, const std::vector<std::string>& ran,
                 const StagedDirectory& out, ExperimentReport* rep) {
  auto present = [&](const std::vector<std::string>& want) {
    std::vector<std::string> v;
    for (const auto& w : want)
      if (std::find(ran.begin(), ran.end(), w) != ran.end()) v.push_back(w);
    return v;
  };
  const std::string why = RunPlotScript(
      DataDir() / "experiments" / "plots" / "torque_generation.py",
      {out.staging().string(), Join(present(s.fig3)), Join(present(s.fig4)), Join(ran)});
  if (!why.empty()) rep->notes.push_back(why);
}

}  // namespace

ExperimentReport RunTorqueGenerationExperiment(const Config& cfg, const ExperimentContext& ctx) {
  const TorqueSettings s = ReadTorque(cfg, ctx);
  const int n = s.array.size();
  StagedDirectory out(ctx.out_dir, "torque_generation");
  const std::vector<CaseRun> runs = Compute(s, ctx);
  const std::vector<std::string> header = SummaryHeader(n);
  CsvWriter summary(header);
  std::vector<std::vector<std::string>> md;
  std::vector<std::string> ran;
  for (const CaseRun& c : runs) {
    out.WriteText("series_" + c.name + ".csv", SeriesCsv(c.result, n));
    md.push_back(SummaryCells(c, n));
    summary.RowMixed(md.back());
    ran.push_back(c.name);
    LogCase(ctx, c);
  }
  out.WriteText("summary.csv", summary.text());
  out.WriteText("summary.md", SummaryMarkdown(s, header, md));
  ExperimentReport rep{"torque_generation", out.final_path(), {}, {}};
  for (const auto& k : s.skipped) rep.notes.push_back("skipped case " + k);
  if (ctx.plots) DrawFigures(s, ran, out, &rep);
  out.Commit();
  return rep;
}

}  // namespace cmglab
