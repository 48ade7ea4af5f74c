// Output files of the steering benchmark suite (steering_benchmarks_report.hpp).
#include "steering_benchmarks_report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "markdown.hpp"

namespace cmglab::bench {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

std::string Num(double x, bool empty_if_negative = false) {
  if (empty_if_negative && x < 0) return "";
  return FormatNumber(x);
}

// CsvWriter does not quote: a free-text cell keeps its commas as semicolons.
std::string NoCommas(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  return s;
}

std::string Round(double x, double digits) {
  const double f = std::pow(10.0, digits);
  return FormatNumber(std::round(x * f) / f);
}

std::vector<std::string> ScorecardHeader() {
  return {"case",
          "law",
          "trapped",
          "first_singular_time",
          "first_singular_type",
          "escape_time",
          "max_torque_error",
          "rms_torque_error",
          "max_rate",
          "rate_limit_hit",
          "settling_time",
          "peak_attitude_error_deg",
          "horizon",
          "trapped_time",
          "min_sigma3",
          "rate_limited_time",
          "final_attitude_error_deg",
          "momentum_drift",
          "fallback_steps",
          "lost_time",
          "saturated_time",
          "saturation_onset",
          "near_envelope_time",
          "max_torque_error_inside",
          "rms_torque_error_inside",
          "min_sigma3_inside",
          "solves",
          "relaxed_solves",
          "iterations_median",
          "iterations_max",
          "final_gamma_deg",
          "wall_ms",
          "solve_us_median",
          "solve_us_max"};
}

// Final gimbal angles in degrees, 3 decimals, separated by ';'.
std::string FinalGamma(const ScoreRow& r) {
  std::string fg;
  for (int i = 0; i < r.final_gamma.size(); ++i)
    fg += (i ? ";" : "") + Round(r.final_gamma[i] / kDeg, 3);
  return fg;
}

// What a law did about the singular states met before the commanded momentum reached the
// envelope (docs/benchmarks.md#traps). The envelope is itself singular: meeting it is not counted.
std::string TrapOutcome(const ScoreRow& r) {
  const double sat = r.saturation_onset;
  const bool met = r.first_singular_time >= 0 && (sat < 0 || r.first_singular_time < sat);
  if (!met) return "avoids";
  const bool left = r.escape_time >= 0 && (sat < 0 || r.escape_time < sat);
  if (left) return r.trapped ? "trapped, then escapes" : "escapes";
  return r.trapped ? "trapped" : "singular, torque kept";
}

// Times to the ms, other figures to 4 decimals; negative (not known) as empty.
std::string Seconds(double t) { return t < 0 ? "" : Round(t, 3); }
std::string Figure(double x) { return x < 0 ? "" : Round(x, 4); }
// "median / max ms (median / max iterations)" of a row's solves; "" for a law that solves nothing.
std::string SolveFigures(const ScoreRow& r) {
  if (r.solves == 0) return "";
  return Round(r.solve_us_median / 1e3, 2) + " / " + Round(r.solve_us_max / 1e3, 2) + " (" +
         Num(r.iterations_median) + " / " + Num(r.iterations_max) + ")";
}

}  // namespace

Scorecard::Scorecard(const Scoring& scoring, std::vector<std::string> trap_cases)
    : trap_cases_(std::move(trap_cases)),
      scoring_(scoring),
      csv_(ScorecardHeader()),
      cases_csv_({"case", "kind", "array", "beta_deg", "duration", "dt", "rate_limit", "source"}) {
  md_ << "# Steering benchmark suite\n\n"
      << "One row per (case, law). trapped: the torque is not produced (error > "
      << scoring.trap_fraction << " |u|, |u| > " << scoring.u_floor << ") for longer than "
      << scoring.trap_time << " s. A singular encounter: sigma3(F) < " << scoring.singular_sigma3
      << "; its type is that of the nearest singular state at the "
      << "encounter's deepest point; escape: sigma3 back above " << scoring.escape_sigma3
      << ". Torque errors in units of h per second (|F(gamma_k+1) rate_k - u_k|). settling_time: "
      << "the attitude error stays below 0.1 deg after it; empty: never. horizon: seconds "
      << "simulated (a back-end may run a shorter one). Definitions: docs/benchmarks.md.\n";
}

void Scorecard::AddRow(const CaseSpec& c, const std::string& law, const ScoreRow& r) {
  const std::string fg = FinalGamma(r);
  const bool att = c.kind == CaseKind::kAttitude;
  csv_.RowMixed({c.name,
                 law,
                 r.trapped ? "1" : "0",
                 Num(r.first_singular_time, true),
                 r.first_singular_type,
                 Num(r.escape_time, true),
                 Num(r.max_torque_error),
                 Num(r.rms_torque_error),
                 Num(r.max_rate),
                 r.rate_limit_hit ? "1" : "0",
                 att ? Num(r.settling_time, true) : "",
                 att ? Num(r.peak_attitude_error_deg) : "",
                 Num(r.horizon),
                 Num(r.trapped_time),
                 Num(r.min_sigma3),
                 Num(r.rate_limited_time),
                 att ? Num(r.final_attitude_error_deg) : "",
                 att ? Num(r.momentum_drift) : "",
                 std::to_string(r.fallback_steps),
                 Num(r.lost_time),
                 Num(r.saturated_time, true),
                 Num(r.saturation_onset, true),
                 Num(r.near_envelope_time, true),
                 Num(r.max_torque_error_inside, true),
                 Num(r.rms_torque_error_inside, true),
                 Num(r.min_sigma3_inside, true),
                 std::to_string(r.solves),
                 std::to_string(r.relaxed_solves),
                 Num(r.iterations_median, true),
                 Num(r.iterations_max, true),
                 fg,
                 Round(1e3 * r.seconds, 1),
                 r.solves ? Round(r.solve_us_median, 1) : "",
                 r.solves ? Round(r.solve_us_max, 1) : ""});
  md_rows_.push_back({law, r.trapped ? "**1**" : "0",
                      Num(r.first_singular_time, true) == "" ? "" : Round(r.first_singular_time, 3),
                      r.first_singular_type, r.escape_time < 0 ? "" : Round(r.escape_time, 3),
                      Round(r.max_torque_error, 4), Round(r.rms_torque_error, 4),
                      Round(r.max_rate, 3), r.rate_limit_hit ? "1" : "0",
                      att && r.settling_time >= 0 ? Round(r.settling_time, 2) : "",
                      att ? Round(r.peak_attitude_error_deg, 2) : "", Round(r.horizon, 3), fg});
  if (std::find(trap_cases_.begin(), trap_cases_.end(), c.name) != trap_cases_.end())
    trap_rows_[c.name].push_back({law, r, c.dt});
}

void Scorecard::EndCase(const CaseSpec& c, const std::string& verdict) {
  verdicts_.push_back(c.name + ": " + verdict);
  cases_csv_.RowMixed({c.name, c.kind_name, c.array.name(), Num(c.beta_deg), Num(c.duration),
                       Num(c.dt), Num(c.rate_limit), NoCommas(c.source)});
  md_ << "\n## " << c.name << "\n\n"
      << c.kind_name << "; " << c.source << ". Horizon " << c.duration << " s, dt " << c.dt << " s"
      << (c.rate_limit > 0 ? ", gimbal-rate limit " + Num(c.rate_limit) + " rad/s" : "")
      << ".\n\n**Verdict:** " << verdict << "\n\n"
      << MarkdownTable({"law", "trapped", "first singular (s)", "type", "escape (s)",
                        "max torque err", "rms torque err", "max rate", "rate limit hit",
                        "settling (s)", "peak att. err (deg)", "horizon (s)", "final gamma (deg)"},
                       md_rows_);
  md_rows_.clear();
}

void Scorecard::WriteTrapTable() {
  md_ << "\n## Traps\n\nThe constant-torque cases that lead laws into singular states. "
      << "outcome, for the singular states met before the commanded momentum H(gamma_0) + "
      << "integral of u reaches the momentum envelope along its direction: avoids (none met), "
      << "escapes (sigma3 back above " << scoring_.escape_sigma3 << "), trapped (the torque not "
      << "produced for longer than " << scoring_.trap_time << " s inside the envelope). trapped "
      << "(s): the longest such span; lost (s): all torque lost inside the envelope; saturated "
      << "(s): torque lost beyond it, which no law avoids. The last three figures are taken "
      << "until the commanded momentum first reaches " << 100 * scoring_.envelope_fraction
      << " % of the envelope. us/step: wall time per step on the machine that ran it (not "
      << "reproducible); solve: the law's optimisation solves (a solver back-end's every step, "
      << "mpc's every interval), wall time and iterations. Definitions: "
      << "docs/benchmarks.md#traps.\n";
  for (const std::string& name : trap_cases_) {
    const auto it = trap_rows_.find(name);
    if (it == trap_rows_.end() || it->second.empty()) continue;
    const ScoreRow& first = it->second.front().score;
    md_ << "\n### " << name << "\n\nThe commanded momentum reaches "
        << 100 * scoring_.envelope_fraction << " % of the envelope at "
        << (first.near_envelope_time < 0 ? "never" : Round(first.near_envelope_time, 3) + " s")
        << " and the envelope at "
        << (first.saturation_onset < 0 ? "never" : Round(first.saturation_onset, 3) + " s")
        << ".\n\n";
    std::vector<std::vector<std::string>> rows;
    for (const TrapRow& t : it->second) {
      const ScoreRow& r = t.score;
      const double steps = std::max(1.0, std::round(r.horizon / t.dt));
      rows.push_back({t.law, TrapOutcome(r), Seconds(r.first_singular_time), r.first_singular_type,
                      Seconds(r.escape_time), Round(r.trapped_time, 3), Round(r.lost_time, 3),
                      Seconds(r.saturated_time), Figure(r.max_torque_error_inside),
                      Figure(r.rms_torque_error_inside), Figure(r.min_sigma3_inside),
                      Round(1e6 * r.seconds / steps, 2), SolveFigures(r)});
    }
    const std::string pct = FormatNumber(100 * scoring_.envelope_fraction) + " %";
    md_ << MarkdownTable(
        {"law", "outcome", "first singular (s)", "type", "escape (s)", "trapped (s)", "lost (s)",
         "saturated (s)", "max err to " + pct, "rms err to " + pct, "min sigma3 to " + pct,
         "us/step", "solve ms (iterations), median / max"},
        rows);
  }
}

void Scorecard::EndSuite(const std::vector<std::string>& skipped,
                         const std::map<std::string, double>& backend_duration) {
  if (!trap_cases_.empty()) WriteTrapTable();
  if (!skipped.empty()) {
    md_ << "\nSkipped laws:\n";
    for (const auto& k : skipped) md_ << "- " << k << "\n";
  }
  for (const auto& [b, d] : backend_duration)
    md_ << "\nCases of " << b << " (back-end or law) run at most " << d
        << " s of each case (horizon column).\n";
}

void Scorecard::Write(const StagedDirectory& out) const {
  out.WriteText("scorecard.csv", csv_.text());
  out.WriteText("scorecard.md", md_.str());
  out.WriteText("cases.csv", cases_csv_.text());
  std::ostringstream vt;
  for (const auto& v : verdicts_) vt << v << "\n";
  out.WriteText("verdicts.txt", vt.str());
}

std::string SeriesCsv(const CaseSpec& c, const Trace& tr, double sample_every) {
  const bool att = c.kind == CaseKind::kAttitude;
  std::vector<std::string> sh = {"t",      "sigma3",       "torque_error",
                                 "u_norm", "max_abs_rate", "attitude_error_deg"};
  for (int i = 1; i <= tr.series.n; ++i) sh.push_back("gamma" + std::to_string(i));
  CsvWriter series(sh);
  const double dt = tr.series.t.size() > 1 ? tr.series.t[1] - tr.series.t[0] : c.dt;
  const size_t stride = std::max<long>(1, std::lround(sample_every / dt));
  std::vector<double> row;
  for (size_t k = 0; k < tr.series.t.size(); k += stride) {
    row = {tr.series.t[k],
           tr.series.sigma3[k],
           tr.series.torque_error[k],
           tr.series.u_norm[k],
           tr.series.max_abs_rate[k],
           att ? tr.series.attitude_error_deg[k] : 0.0};
    for (int i = 0; i < tr.series.n; ++i) row.push_back(tr.series.gamma[k * tr.series.n + i]);
    series.Row(row);
  }
  return series.text();
}

}  // namespace cmglab::bench
