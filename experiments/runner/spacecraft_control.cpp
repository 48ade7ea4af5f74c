// Experiment "spacecraft_control" (paper §4.3, Figs. 5–6): angular-rate tracking with the
// controller of eq. (25), each case's steering law, the dynamics of eqs. (4)–(5), RK4 at Δt = 0.1
// s, from each initial gimbal configuration (I1, I2). The paper tuned ρ of eq. (7) without giving
// it: a ρ sweep per lee index picks ρ by the criterion of [rho_sweep] first, and the main cases use
// it.
//
// Writes DIR/spacecraft_control/: series_<initial>_<case>.csv, summary.csv, summary.md,
// rho_sweep.csv, and (with matplotlib) fig5_<I1>.png, fig6_<I2>.png, fig_all_<initial>.png,
// fig_tracking_<initial>.png, rho_sweep.png.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "case_name.hpp"
#include "cmglab/util.hpp"
#include "spacecraft_control_internal.hpp"

namespace cmglab {

namespace spacecraft_control {

namespace {

struct SweepOutcome {
  std::vector<SweepRow> rows;
  std::map<IndexId, double> chosen_rho;
};

// The ρ sweep (cmglab/sim/rho_sweep.hpp) for every index of [rho_sweep].
SweepOutcome RunSweep(const Settings& s, const ExperimentContext& ctx) {
  SweepOutcome res;
  std::vector<SweepRow>& sweep = res.rows;
  std::map<IndexId, double>& chosen_rho = res.chosen_rho;
  if (!s.sweep) return res;
  std::vector<Eigen::VectorXd> starts;
  for (const auto& ic : s.initials) starts.push_back(ic.gamma);
  for (IndexId id : s.sweep_indices) {
    const RhoSweepResult r =
        SweepRho(Case(s), ParseCaseName("lee-" + ToString(id), s.defaults), starts, s.rho);
    for (const RhoSweepRow& row : r.rows) {
      sweep.emplace_back();
      static_cast<RhoSweepRow&>(sweep.back()) = row;
      sweep.back().index = id;
    }
    chosen_rho[id] = r.rho();
    std::ostringstream line;
    line << "spacecraft_control: rho sweep " << ToString(id) << ": chose rho = " << r.rho()
         << (r.any_feasible ? "" : " (no rho met the rate bound)");
    Log(ctx, line.str());
  }
  return res;
}

std::vector<std::string> SeriesHeader(int n) {
  std::vector<std::string> series_header = {"t",        "omega1",   "omega2",  "omega3",
                                            "omega_e1", "omega_e2", "omega_e3"};
  for (int i = 1; i <= n; ++i) series_header.push_back("gamma" + std::to_string(i));
  for (int i = 1; i <= n; ++i) series_header.push_back("rate" + std::to_string(i));
  for (const char* h :
       {"condition_number", "rate_norm", "tracking_error", "torque_error", "momentum_norm"})
    series_header.push_back(h);
  return series_header;
}

// series_<initial>_<case>.csv: every sample_stride-th row of the run's series.
std::string SeriesCsv(const Settings& s, const SpacecraftSeries& ser) {
  const int n = s.array.size();
  CsvWriter csv(SeriesHeader(s.array.size()));
  std::vector<double> row;
  for (size_t k = 0; k < ser.size(); k += s.sample_stride) {
    row.assign(1, ser.t[k]);
    for (int i = 0; i < 3; ++i) row.push_back(ser.omega[3 * k + i]);
    for (int i = 0; i < 3; ++i) row.push_back(ser.omega_e[3 * k + i]);
    for (int i = 0; i < n; ++i) row.push_back(ser.gamma[n * k + i]);
    for (int i = 0; i < n; ++i) row.push_back(ser.rates[n * k + i]);
    for (double v : {ser.condition_number[k], ser.rate_norm[k], ser.tracking_error[k],
                     ser.torque_error[k], ser.momentum_norm[k]})
      row.push_back(v);
    csv.Row(row);
  }
  return csv.text();
}

// Every main case from every initial condition (lee cases with the swept ρ); writes the series.
std::vector<Ran> RunCases(const Settings& s, const ExperimentContext& ctx,
                          const std::map<IndexId, double>& chosen_rho, StagedDirectory& out) {
  std::vector<Ran> ran;
  for (const auto& ic : s.initials) {
    for (const auto& [name, base] : s.cases) {
      LawOptions o = base;
      if (o.law == "lee" && chosen_rho.count(o.index)) o.rho = chosen_rho.at(o.index);
      const SpacecraftRunResult r = RunRateControlCase(Case(s), o, ic.gamma, true);
      const SpacecraftSeries& ser = r.series;
      out.WriteText("series_" + ic.name + "_" + name + ".csv", SeriesCsv(s, r.series));
      ran.push_back(
          {ic.name, name, o, r.stats, ser.t, ser.omega, ser.condition_number, ser.rate_norm});
      std::ostringstream line;
      line << "spacecraft_control: " << ic.name << " " << name << ": max condition number "
           << r.stats.max_condition_number << ", max |rate| " << r.stats.max_rate_norm
           << " rad/s, rms tracking error " << r.stats.rms_tracking_error << " rad/s, "
           << std::lround(1e3 * r.stats.seconds * 1e3) / 1e3 << " ms";
      Log(ctx, line.str());
    }
  }
  return ran;
}

}  // namespace

Deviations ComputeDeviations(const Settings& s, const std::vector<Ran>& ran) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Deviations deviation;
  for (const auto& r : ran) {
    double dref = nan, dideal = nan;
    if (const Ran* ref = Find(ran, r.initial, s.reference_case);
        ref && ref->t.size() == r.t.size()) {
      dref = 0;
      for (size_t k = 0; k < r.t.size(); ++k)
        for (int i = 0; i < 3; ++i)
          dref = std::max(dref, std::abs(r.omega[3 * k + i] - ref->omega[3 * k + i]));
    }
    if (s.tau_e.IsZero()) dideal = MaxIdealDeviation(s.run.control, s.omega0, r.t, r.omega);
    deviation[{r.initial, r.name}] = {dref, dideal};
  }
  return deviation;
}

}  // namespace spacecraft_control

ExperimentReport RunSpacecraftControl(const Config& cfg, const ExperimentContext& ctx) {
  using namespace spacecraft_control;
  const Settings s = Read(cfg, ctx);
  StagedDirectory out(ctx.out_dir, s.folder);
  const SweepOutcome sweep = RunSweep(s, ctx);
  const std::vector<Ran> ran = RunCases(s, ctx, sweep.chosen_rho, out);
  const Deviations dev = ComputeDeviations(s, ran);
  const auto md = WriteSummaryCsv(s, ran, dev, out);
  const auto sweep_md = WriteSweepCsv(s, sweep.rows, out);
  out.WriteText("summary.md", SummaryMarkdown(s, md, sweep_md, sweep.rows, ran, dev));

  ExperimentReport rep{s.folder, out.final_path(), {}, AccuracyWarnings(s, ran)};
  for (const auto& k : s.skipped) rep.notes.push_back("skipped case " + k);
  if (ctx.plots) {
    std::vector<std::string> names, figure, initials;
    for (const auto& [name, o] : s.cases) names.push_back(name);
    for (const auto& f : s.figure_cases)
      if (std::find(names.begin(), names.end(), f) != names.end()) figure.push_back(f);
    for (const auto& ic : s.initials) initials.push_back(ic.name);
    const std::string why =
        RunPlotScript(DataDir() / "experiments" / "plots" / "spacecraft_control.py",
                      {out.staging().string(), s.fig5_initial, s.fig6_initial, Join(figure),
                       Join(names), Join(initials)});
    if (!why.empty()) rep.notes.push_back(why);
  }
  out.Commit();
  return rep;
}

}  // namespace cmglab
