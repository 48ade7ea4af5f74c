// Experiment "index_comparison" (paper §4.1, Fig. 2): every index along the gimbal trajectory
// γ(t) = t·(√d1, …, √dN), default d = (1, 5, 7, 11), 0 ≤ t ≤ 10, step 0.001, β = acos(1/√3).
#include <cmath>
#include <sstream>

#include "cmglab/indices/index.hpp"
#include "cmglab/stats/descriptive.hpp"
#include "experiment.hpp"
#include "output.hpp"

namespace cmglab {

namespace {
struct IndexComparisonSettings {
  Array array = MakePyramid(4, kDefaultSkew);
  std::vector<double> direction;
  double t_start = 0, t_end = 10, dt = 0.001, peak_window = 0.02;
};

IndexComparisonSettings ReadIndexComparison(const Config& cfg, const ExperimentContext& ctx) {
  IndexComparisonSettings s;
  const ConfigTable root = cfg.Root();
  s.array = ReadArray(root.Table("array"));
  const ConfigTable tr = root.Table("trajectory");
  s.direction = tr.Numbers("direction_squared", std::vector<double>{1, 5, 7, 11}, s.array.size());
  for (double d : s.direction)
    if (d < 0) tr.Fail("direction_squared", "entries must be >= 0");
  s.t_start = tr.Number("t_start", 0.0);
  s.t_end = tr.Number("t_end", 10.0);
  s.dt = tr.Number("dt", 0.001, Range::Positive());
  if (!(s.t_end > s.t_start)) tr.Fail("t_end", "must be greater than t_start");
  if ((s.t_end - s.t_start) / s.dt > 1e7) tr.Fail("dt", "gives more than 1e7 points");
  s.peak_window = root.Table("summary").Number("peak_window", 0.02, Range::NonNegative());
  cfg.Finish();
  if (ctx.quick) s.t_end = std::min(s.t_end, s.t_start + 2.0);
  return s;
}

// Finite entries of x paired with y (correlations skip +∞ at exact singularities).
void FinitePairs(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>* a,
                 std::vector<double>* b) {
  a->clear();
  b->clear();
  for (size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) a->push_back(x[i]), b->push_back(y[i]);
}

// The trajectory γ(t) = t·(√d1, …, √dN) at the `points` times t_start + k·dt: series.csv (t, γ,
// σ1..σ3, det, every index) and each index's values.
struct Series {
  CsvWriter csv;
  std::vector<std::vector<double>> values;  // values[j][k]: index j at point k
};

Series SampleTrajectory(const IndexComparisonSettings& s, long points) {
  const int n = s.array.size();
  const ArrayModel<kDynamic> model(s.array);
  Eigen::VectorXd dir(n);
  for (int i = 0; i < n; ++i) dir[i] = std::sqrt(s.direction[i]);
  std::vector<std::string> header = {"t"};
  for (int i = 1; i <= n; ++i) header.push_back("gamma" + std::to_string(i));
  for (const char* h : {"sigma1", "sigma2", "sigma3", "det"}) header.push_back(h);
  for (const auto& info : AllIndices()) header.push_back(info.name);
  Series out{CsvWriter(header), {}};

  const size_t ni = AllIndices().size();
  out.values.resize(ni);
  std::vector<double> row;
  IndexWorkspace<kDynamic> ws;
  IndexResult<kDynamic> r;
  for (long k = 0; k < points; ++k) {
    const double t = s.t_start + k * s.dt;
    const Eigen::VectorXd gamma = t * dir;
    row.assign(1, t);
    for (int i = 0; i < n; ++i) row.push_back(gamma[i]);
    ComputeKinematics(model, gamma, &ws.kin);
    ComputeConditioning(&ws, &r);
    for (int j = 0; j < 3; ++j) row.push_back(r.singular_values[j]);
    row.push_back(r.det);
    for (size_t j = 0; j < ni; ++j) {
      EvaluateIndexOnKinematics<kDynamic>(AllIndices()[j].id, {}, Order::kValue, &ws, &r);
      out.values[j].push_back(r.value);
      row.push_back(r.value);
    }
    out.csv.Row(row);
  }
  return out;
}

// One summary row of index v: range, correlation with V1 and ln V1, V1 peaks it shares (a local
// maximum of v within `window` points of one), points where it is infinite.
std::vector<std::string> SummaryCells(const IndexInfo& info, const std::vector<double>& v,
                                      const std::vector<double>& v1,
                                      const std::vector<double>& ln_v1,
                                      const std::vector<size_t>& v1_peaks, long window) {
  long infinite = 0;
  double mn = INFINITY, mx = -INFINITY;
  for (double x : v) {
    if (!std::isfinite(x)) {
      ++infinite;
      continue;
    }
    mn = std::min(mn, x), mx = std::max(mx, x);
  }
  std::vector<double> a, b;
  FinitePairs(v, v1, &a, &b);
  const double p1 = stats::Pearson(a, b), s1 = stats::Spearman(a, b);
  FinitePairs(v, ln_v1, &a, &b);
  const double pl = stats::Pearson(a, b), sl = stats::Spearman(a, b);
  const auto peaks = stats::LocalMaxima(v);
  long shared = 0;
  for (size_t p : v1_peaks) {
    for (size_t q : peaks) {
      if (std::labs(static_cast<long>(q) - static_cast<long>(p)) <= window) {
        ++shared;
        break;
      }
    }
  }
  return {info.name,
          info.description,
          FormatNumber(mn),
          FormatNumber(mx),
          FormatNumber(p1),
          FormatNumber(s1),
          FormatNumber(pl),
          FormatNumber(sl),
          std::to_string(v1_peaks.size()),
          std::to_string(shared),
          std::to_string(infinite)};
}

// The paper's claims about Fig. 2, as measured quantities (tests check them).
std::string MeasuredClaims(const std::vector<std::vector<double>>& values) {
  const std::vector<double>& v1 = values[0];
  auto frac_below = [&](const std::vector<double>& x, const std::vector<double>& y) {
    long c = 0;
    for (size_t i = 0; i < x.size(); ++i) c += x[i] < y[i];
    return static_cast<double>(c) / x.size();
  };
  std::ostringstream claims;
  claims << "- fraction of points with V2 < V1: " << FormatNumber(frac_below(values[1], v1)) << "\n"
         << "- fraction of points with V3 < V1: " << FormatNumber(frac_below(values[2], v1)) << "\n"
         << "- fraction of points with V3 < V2: " << FormatNumber(frac_below(values[2], values[1]))
         << "\n"
         << "- Pearson(V4, V5): " << FormatNumber(stats::Pearson(values[3], values[4]))
         << ", Spearman(V4, V5): " << FormatNumber(stats::Spearman(values[3], values[4])) << "\n";
  return claims.str();
}

std::string SummaryMarkdown(const IndexComparisonSettings& s, long points,
                            const std::vector<std::vector<std::string>>& md,
                            const std::string& claims) {
  std::ostringstream mdt;
  mdt << "# Index comparison (paper §4.1, Fig. 2)\n\n"
      << "Array " << s.array.name() << ", gamma(t) = t * sqrt(" << s.direction[0];
  for (int i = 1; i < s.array.size(); ++i) mdt << ", " << s.direction[i];
  mdt << "), t in [" << s.t_start << ", " << s.t_end << "], step " << s.dt << " (" << points
      << " points). Correlations over the trajectory; a V1 peak is shared when the index has a "
         "local maximum within "
      << s.peak_window << " s of it.\n\n"
      << MarkdownTable(
             {"index", "description", "min", "max", "pearson_V1", "spearman_V1", "pearson_lnV1",
              "spearman_lnV1", "V1_peaks", "shared_peaks", "infinite_points"},
             md)
      << "\n## The paper's claims, measured\n\n"
      << claims;
  return mdt.str();
}
}  // namespace

ExperimentReport RunIndexComparison(const Config& cfg, const ExperimentContext& ctx) {
  const IndexComparisonSettings s = ReadIndexComparison(cfg, ctx);
  const long points = std::lround((s.t_end - s.t_start) / s.dt) + 1;
  Log(ctx, "index_comparison: " + std::to_string(points) + " configurations on " + s.array.name());
  const Series series = SampleTrajectory(s, points);

  // Summary: range, correlation with V1 and ln V1, shared local maxima.
  const std::vector<double>& v1 = series.values[0];
  std::vector<double> ln_v1(v1.size());
  for (size_t i = 0; i < v1.size(); ++i) ln_v1[i] = std::log(v1[i]);
  const auto v1_peaks = stats::LocalMaxima(v1);
  const long window = std::lround(s.peak_window / s.dt);
  CsvWriter summary({"index", "description", "min", "max", "pearson_V1", "spearman_V1",
                     "pearson_lnV1", "spearman_lnV1", "V1_peaks", "shared_peaks",
                     "infinite_points"});
  std::vector<std::vector<std::string>> md;
  for (size_t j = 0; j < AllIndices().size(); ++j) {
    md.push_back(SummaryCells(AllIndices()[j], series.values[j], v1, ln_v1, v1_peaks, window));
    summary.RowMixed(md.back());
  }

  StagedDirectory out(ctx.out_dir, "index_comparison");
  out.WriteText("series.csv", series.csv.text());
  out.WriteText("summary.csv", summary.text());
  out.WriteText("summary.md", SummaryMarkdown(s, points, md, MeasuredClaims(series.values)));
  ExperimentReport rep{"index_comparison", out.final_path(), {}, {}};
  if (ctx.plots) {
    const std::string why = RunPlotScript(
        DataDir() / "experiments" / "plots" / "index_comparison.py", {out.staging().string()});
    if (!why.empty()) rep.notes.push_back(why);
  }
  out.Commit();
  return rep;
}

}  // namespace cmglab
