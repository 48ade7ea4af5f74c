// The tables and the figure of the "monte_carlo" experiment (monte_carlo_internal.hpp): per-case
// medians with bootstrap intervals (summary.csv, summary.md) and paired Wilcoxon tests with Holm's
// correction (pairwise.csv, the matrices of summary.md), all from the complete table.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "cmglab/util.hpp"
#include "markdown.hpp"
#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab::mc::internal {

namespace {

struct Metric {
  const char* name;   // column prefix
  const char* label;  // for summary.md
  bool larger_is_better;
  double RunRecord::*field;
};
const Metric kMetrics[] = {
    {"max_torque_error", "max torque error", false, &RunRecord::max_torque_error},
    {"min_sigma3", "min σ3", true, &RunRecord::min_sigma3},
    {"max_rate_norm", "max ‖γ̇‖", false, &RunRecord::max_rate_norm},
};

std::string Short(double x) {
  if (!std::isfinite(x)) return FormatNumber(x);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// What summary.md says about the feasibility filter on the draws.
std::string FeasibilityNote(const Settings& s, const Table& t) {
  if (s.feasible_fraction <= 0)
    return "Feasibility filter off (torque.feasible_fraction = 0): every draw is kept, including "
           "commands that ask for momentum at or past the envelope.";
  long rejected = 0, runs_with = 0;
  for (const RunStart& st : t.starts) {
    rejected += st.rejected_draws;
    runs_with += st.rejected_draws > 0;
  }
  return "Feasible draws: a (start, torque) draw is kept only if the commanded momentum "
         "H(gamma0) + integral of u stays within " +
         FormatNumber(s.feasible_fraction) +
         " of the envelope radius along its own direction at every step; " +
         std::to_string(rejected) + " draws were rejected (" + std::to_string(runs_with) + " of " +
         std::to_string(t.runs) + " runs needed a redraw).";
}

std::vector<double> Column(const Table& t, size_t c, double RunRecord::*f) {
  std::vector<double> v(t.runs);
  for (long r = 0; r < t.runs; ++r) v[r] = t.At(c, r).*f;
  return v;
}

// summary.csv and the rows of summary.md's per-case table.
struct PerCase {
  std::string csv;
  std::vector<std::vector<std::string>> md;
};

std::vector<std::string> SummaryHeader() {
  std::vector<std::string> header = {"case", "law", "index", "runs"};
  for (const Metric& mt : kMetrics)
    for (const char* suffix : {"_median", "_ci_lo", "_ci_hi", "_q1", "_q3", "_worst"})
      header.push_back(std::string(mt.name) + suffix);
  for (const char* h : {"condition_exceeded_fraction", "condition_exceeded_ci_lo",
                        "condition_exceeded_ci_hi", "fallback_runs", "fallback_steps",
                        "b_indefinite_runs", "b_indefinite_steps", "infinite_runs"})
    header.push_back(h);
  return header;
}

// One case's summary.csv cells and summary.md row.
void SummarizeCase(const Settings& s, const Table& t, size_t c, std::vector<std::string>* cells,
                   std::vector<std::string>* row) {
  const long m = s.runs;
  const auto& [name, o] = s.cases[c];
  *cells = {name, o.law, o.law == "lee" ? ToString(o.index) : "", std::to_string(m)};
  *row = {name};
  for (const Metric& mt : kMetrics) {
    const std::vector<double> v = Column(t, c, mt.field);
    const double med = stats::Median(v);
    const Interval ci =
        stats::BootstrapInterval(v, stats::Statistic::kMedian, s.bootstrap, s.confidence, s.seed);
    const double worst = mt.larger_is_better ? stats::Quantile(v, 0) : stats::Quantile(v, 1);
    for (double x : {med, ci.lo, ci.hi, stats::Quantile(v, 0.25), stats::Quantile(v, 0.75), worst})
      cells->push_back(FormatNumber(x));
    row->push_back(Short(med) + " [" + Short(ci.lo) + ", " + Short(ci.hi) + "]");
  }
  std::vector<double> exceeded(m);
  long fallback_runs = 0, fallback_steps = 0, indef_runs = 0, indef_steps = 0, inf_runs = 0;
  for (long r = 0; r < m; ++r) {
    const RunRecord& x = t.At(c, r);
    exceeded[r] = static_cast<double>(x.condition_exceeded);
    fallback_runs += x.fallback_steps > 0;
    fallback_steps += x.fallback_steps;
    indef_runs += x.b_indefinite_steps > 0;
    indef_steps += x.b_indefinite_steps;
    inf_runs += x.infinite_steps > 0;
  }
  const double frac = stats::Mean(exceeded);
  const Interval fci = stats::BootstrapInterval(exceeded, stats::Statistic::kMean, s.bootstrap,
                                                s.confidence, s.seed);
  for (double x : {frac, fci.lo, fci.hi}) cells->push_back(FormatNumber(x));
  for (long x : {fallback_runs, fallback_steps, indef_runs, indef_steps, inf_runs})
    cells->push_back(std::to_string(x));
  row->push_back(Short(frac) + " [" + Short(fci.lo) + ", " + Short(fci.hi) + "]");
  row->push_back(std::to_string(fallback_runs));
  row->push_back(std::to_string(indef_runs));
}

PerCase Summarize(const Settings& s, const Table& t) {
  CsvWriter summary(SummaryHeader());
  PerCase out;
  for (size_t c = 0; c < s.cases.size(); ++c) {
    std::vector<std::string> cells, row;
    SummarizeCase(s, t, c, &cells, &row);
    summary.RowMixed(cells);
    out.md.push_back(row);
  }
  out.csv = summary.text();
  return out;
}

// pairwise.csv rows of one metric (every pair (a, b) with a before b in the case list) and its
// verdict matrix for summary.md.
std::string CompareMetric(const Settings& s, const Table& t, const Metric& mt,
                          CsvWriter* pairwise) {
  const size_t nc = s.cases.size();
  const long m = s.runs;
  std::vector<std::vector<double>> cols;
  for (size_t c = 0; c < nc; ++c) cols.push_back(Column(t, c, mt.field));
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<stats::WilcoxonResult> tests;
  std::vector<double> p;
  for (size_t a = 0; a < nc; ++a)
    for (size_t b = a + 1; b < nc; ++b) {
      pairs.emplace_back(a, b);
      tests.push_back(stats::WilcoxonSignedRank(cols[a], cols[b]));
      p.push_back(tests.back().p);
    }
  const std::vector<double> holm = stats::HolmAdjust(p);
  // verdict[a][b]: "better" if a is significantly better than b, "worse", or "·".
  std::vector<std::vector<std::string>> verdict(nc, std::vector<std::string>(nc, "·"));
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    const stats::WilcoxonResult& w = tests[k];
    std::vector<double> d(m);
    for (long r = 0; r < m; ++r) d[r] = cols[a][r] - cols[b][r];
    const bool significant = holm[k] < s.alpha;
    // z > 0: a tends to be larger.
    const bool a_better = mt.larger_is_better ? w.z > 0 : w.z < 0;
    std::string better;
    if (significant) {
      better = a_better ? s.cases[a].first : s.cases[b].first;
      verdict[a][b] = a_better ? "better" : "worse";
      verdict[b][a] = a_better ? "worse" : "better";
    }
    pairwise->RowMixed({mt.name, s.cases[a].first, s.cases[b].first, std::to_string(w.n),
                        std::to_string(w.zeros), std::to_string(w.negative),
                        std::to_string(w.positive), FormatNumber(stats::Median(d)),
                        FormatNumber(w.w_plus), FormatNumber(w.z), FormatNumber(w.p),
                        FormatNumber(holm[k]), significant ? "1" : "0", better});
  }
  std::vector<std::string> mh = {"row vs column"};
  std::vector<std::vector<std::string>> rows;
  for (size_t a = 0; a < nc; ++a) {
    mh.push_back(s.cases[a].first);
    std::vector<std::string> row = {s.cases[a].first};
    for (size_t b = 0; b < nc; ++b) row.push_back(a == b ? "" : verdict[a][b]);
    rows.push_back(row);
  }
  return std::string("\n### ") + mt.label + " (" + (mt.larger_is_better ? "larger" : "smaller") +
         " is better)\n\n" + MarkdownTable(mh, rows);
}

// The text of summary.md above the tables: what was run.
std::string SetupText(const Settings& s, const Table& t) {
  auto deg = [](double rad) { return rad * 180 / std::numbers::pi; };
  std::ostringstream mdt;
  mdt << "# Monte Carlo benchmark: " << s.runs << " random starts × random torque profiles\n\n"
      << "Array " << s.array.name() << "; every case runs every (start, torque profile) pair as in "
      << "paper §4.2: explicit Euler (eq. 24) with dt = " << FormatNumber(s.sim.dt) << " s over "
      << FormatNumber(s.sim.duration) << " s" << (s.quick ? " (--quick)" : "")
      << "; torque error e_k = |F(gamma_{k+1}) rate_k - u^c(t_k)|, statistics over every step. "
      << "Starts: gimbal angles uniform in [" << FormatNumber(deg(s.angle.lo)) << ", "
      << FormatNumber(deg(s.angle.hi)) << "] deg"
      << (s.max_start_condition > 0 ? ", redrawn while the condition number exceeds " +
                                          FormatNumber(s.max_start_condition)
                                    : std::string())
      << ". Torque: u_k(t) = sum of " << s.terms << " terms a sin(w t + phi) per axis, a in ["
      << FormatNumber(s.amplitude.lo) << ", " << FormatNumber(s.amplitude.hi) << "], w in ["
      << FormatNumber(s.frequency.lo) << ", " << FormatNumber(s.frequency.hi) << "] rad/s, phi in ["
      << FormatNumber(deg(s.phase.lo)) << ", " << FormatNumber(deg(s.phase.hi))
      << "] deg, uniform. Seed " << s.seed << " (SplitMix64 streams per run).\n\n"
      << FeasibilityNote(s, t) << "\n\n";
  return mdt.str();
}

std::string SummaryMarkdown(const Settings& s, const Table& t,
                            const std::vector<std::vector<std::string>>& per_case,
                            const std::string& matrices) {
  const size_t nc = s.cases.size();
  const std::string pct = FormatNumber(100 * s.confidence) + " %";
  std::ostringstream mdt;
  mdt << SetupText(s, t) << "## Per case\n\n"
      << "Medians over the runs with " << pct << " percentile-bootstrap confidence intervals ("
      << s.bootstrap << " resamples, type-7 quantiles); 'kappa > "
      << FormatNumber(s.condition_threshold)
      << "' is the fraction of runs whose condition number exceeded "
      << FormatNumber(s.condition_threshold)
      << " at some step (bootstrap CI of the mean); fallback and indefinite-B columns count the "
         "runs with at least one such step. Full numbers (quartiles, worst run, step counts) are "
         "in "
         "summary.csv, every run in runs.csv.\n\n";
  std::vector<std::string> mdh = {"case"};
  for (const Metric& mt : kMetrics) mdh.push_back(mt.label);
  mdh.push_back("kappa > " + FormatNumber(s.condition_threshold));
  mdh.push_back("fallback runs");
  mdh.push_back("indefinite-B runs");
  mdt << MarkdownTable(mdh, per_case) << "\n## Pairwise comparisons\n\n"
      << "Paired two-sided Wilcoxon signed-rank tests (runs are paired across cases: they share "
         "the start and the torque profile), normal approximation with tie correction, no "
         "continuity correction, zero differences dropped; Holm–Bonferroni correction over the "
      << nc * (nc - 1) / 2
      << " pairs of each metric (family-wise error rate alpha = " << FormatNumber(s.alpha)
      << " per metric). 'better': the row's case is significantly better than the column's; "
         "'·': no significant difference. Statistics and p-values in pairwise.csv. The "
         "signed-rank test weighs each paired difference by its size: a few runs in which one "
         "case fails badly can outweigh many runs in which it is slightly worse, so a verdict can "
         "go against the medians above; a_smaller and a_larger in pairwise.csv count the runs "
         "each case of the pair wins.\n"
      << matrices;
  if (!s.skipped.empty()) {
    mdt << "\nSkipped cases:\n";
    for (const auto& k : s.skipped) mdt << "- " << k << "\n";
  }
  return mdt.str();
}

}  // namespace

ExperimentReport WriteResults(const Settings& s, const Table& t, const ExperimentContext& ctx) {
  std::vector<long> all(s.runs);
  for (long r = 0; r < s.runs; ++r) all[r] = r;
  StagedDirectory out(ctx.out_dir, "monte_carlo");
  out.WriteText("runs.csv", RunsCsv(s, t, all));
  const PerCase per_case = Summarize(s, t);
  out.WriteText("summary.csv", per_case.csv);
  CsvWriter pairwise({"metric", "case_a", "case_b", "pairs", "ties", "a_smaller", "a_larger",
                      "median_difference", "w_plus", "z", "p", "p_holm", "significant", "better"});
  std::string matrices;
  for (const Metric& mt : kMetrics) matrices += CompareMetric(s, t, mt, &pairwise);
  out.WriteText("pairwise.csv", pairwise.text());
  out.WriteText("summary.md", SummaryMarkdown(s, t, per_case.md, matrices));

  ExperimentReport rep{"monte_carlo", out.final_path(), {}, {}};
  for (const auto& k : s.skipped) rep.notes.push_back("skipped case " + k);
  if (ctx.plots) {
    std::vector<std::string> names;
    for (const auto& c : s.cases) names.push_back(c.first);
    const std::string why =
        RunPlotScript(DataDir() / "experiments" / "plots" / "monte_carlo.py",
                      {out.staging().string(), Join(names), FormatNumber(s.condition_threshold)});
    if (!why.empty()) rep.notes.push_back(why);
  }
  out.Commit();
  return rep;
}

}  // namespace cmglab::mc::internal
