// Experiment "singular_surfaces": the singular surfaces of CMG arrays in momentum space, coloured
// by type (docs/singularity.md#surfaces): sampled points, envelope radii along x, y, z, the
// elliptic-free sphere and the share of the internal surfaces that is elliptic.
#include <sstream>

#include "cmglab/singularity/surfaces.hpp"
#include "experiment.hpp"
#include "output.hpp"

namespace cmglab {
namespace {

struct SurfacesSettings {
  std::vector<Array> arrays;
  double beta_deg = 0;  // skew angle of every array, as given
  int directions = 2000;
  SingularityOptions options;
};

SurfacesSettings ReadSurfaces(const Config& cfg, const ExperimentContext& ctx) {
  SurfacesSettings s;
  const ConfigTable root = cfg.Root();
  const ConfigTable arr = root.Table("array");
  const std::vector<std::string> names =
      arr.Strings("names", std::vector<std::string>{"pyramid4", "roof4"});
  if (names.empty()) arr.Fail("names", "must name at least one array");
  s.beta_deg =
      arr.Number("beta_deg", kDefaultSkew * 180 / 3.14159265358979323846, Range::Open(0, 90));
  const double beta = s.beta_deg * 3.14159265358979323846 / 180;
  for (const std::string& n : names) {
    try {
      s.arrays.push_back(MakeArray(n, beta));
    } catch (const std::invalid_argument& e) {
      arr.Fail("names", e.what());
    }
    if (s.arrays.back().size() > 8) arr.Fail("names", "at most 8 CMGs (2^(N-1) sign patterns)");
  }
  const ConfigTable smp = root.Table("sampling");
  s.directions = static_cast<int>(smp.Integer("directions", 2000, 10, 200000));
  const int quick = static_cast<int>(smp.Integer("quick_directions", 300, 10, 200000));
  const ConfigTable cls = root.Table("classification");
  s.options.singular_tolerance =
      cls.Number("singular_tolerance", s.options.singular_tolerance, Range::Positive());
  s.options.q_tolerance = cls.Number("q_tolerance", s.options.q_tolerance, Range::Positive());
  cfg.Finish();
  if (ctx.quick) s.directions = std::min(s.directions, quick);
  return s;
}

// Counts of the internal samples (sign patterns with a negative ε) by SingularityType.
struct InternalCounts {
  long internal = 0;
  long by_type[4] = {0, 0, 0, 0};
};

// Appends one points.csv row per sample of array a and counts the internal ones.
InternalCounts WritePoints(const Array& a, const std::vector<SurfacePoint>& pts,
                           CsvWriter* points) {
  InternalCounts c;
  for (const SurfacePoint& p : pts) {
    points->RowMixed({a.name(), std::to_string(p.pattern), std::to_string(p.negatives),
                      FormatNumber(p.u.x()), FormatNumber(p.u.y()), FormatNumber(p.u.z()),
                      FormatNumber(p.momentum.x()), FormatNumber(p.momentum.y()),
                      FormatNumber(p.momentum.z()), ToString(p.type),
                      p.degenerate_hyperbolic ? "1" : "0", FormatNumber(p.q_min),
                      FormatNumber(p.q_max), FormatNumber(p.area_weight)});
    if (p.negatives == 0) continue;
    ++c.internal;
    ++c.by_type[static_cast<int>(p.type)];
  }
  return c;
}

const std::vector<std::string>& SummaryHeader() {
  static const std::vector<std::string> header = {"array",
                                                  "beta_deg",
                                                  "envelope_radius_x",
                                                  "envelope_radius_y",
                                                  "envelope_radius_z",
                                                  "envelope_inradius",
                                                  "elliptic_min_norm",
                                                  "elliptic_free_radius",
                                                  "elliptic_share_area",
                                                  "elliptic_share_samples",
                                                  "internal_points",
                                                  "elliptic_points",
                                                  "hyperbolic_points",
                                                  "degenerate_points"};
  return header;
}

// The summary row of array a: envelope radii, elliptic-free sphere, counts by type.
std::vector<std::string> SummaryCells(const SurfacesSettings& s, const Array& a,
                                      const std::vector<SurfacePoint>& pts,
                                      const InternalCounts& c) {
  const EllipticFreeSphere sphere = ComputeEllipticFreeSphere(a, pts, s.options);
  const double rx = EnvelopeRadius(a, Vec3::UnitX()).radius;
  const double ry = EnvelopeRadius(a, Vec3::UnitY()).radius;
  const double rz = EnvelopeRadius(a, Vec3::UnitZ()).radius;
  return {a.name(),
          FormatNumber(s.beta_deg),
          FormatNumber(rx),
          FormatNumber(ry),
          FormatNumber(rz),
          FormatNumber(sphere.envelope_inradius),
          FormatNumber(sphere.elliptic_min_norm),
          FormatNumber(sphere.radius),
          FormatNumber(sphere.elliptic_share_area),
          FormatNumber(sphere.elliptic_share_solid_angle),
          std::to_string(c.internal),
          std::to_string(c.by_type[static_cast<int>(SingularityType::kElliptic)]),
          std::to_string(c.by_type[static_cast<int>(SingularityType::kHyperbolic)]),
          std::to_string(c.by_type[static_cast<int>(SingularityType::kDegenerate)])};
}

std::string SummaryMarkdown(const SurfacesSettings& s,
                            const std::vector<std::vector<std::string>>& md) {
  std::ostringstream m;
  m << "# Singular surfaces\n\n"
    << s.directions << " singular directions u (Fibonacci lattice) x every sign pattern with "
    << "eps_1 = +1 per array. Momentum in units of the rotor momentum h. Envelope radii by "
       "docs/singularity.md#envelope-radius; `elliptic_free_radius` = min(envelope inradius, "
       "smallest |H| on an internal elliptic surface), refined locally from the samples "
       "(docs/singularity.md#elliptic-free-sphere); `elliptic_share_area` weights each internal "
       "sample by its surface area |det dH/du|, `elliptic_share_samples` counts samples.\n\n"
    << MarkdownTable(SummaryHeader(), md);
  return m.str();
}

}  // namespace

ExperimentReport RunSingularSurfaces(const Config& cfg, const ExperimentContext& ctx) {
  const SurfacesSettings s = ReadSurfaces(cfg, ctx);
  CsvWriter points({"array", "pattern", "negatives", "ux", "uy", "uz", "Hx", "Hy", "Hz", "type",
                    "degenerate_hyperbolic", "q_min", "q_max", "area_weight"});
  CsvWriter summary(SummaryHeader());
  std::vector<std::vector<std::string>> md;
  for (const Array& a : s.arrays) {
    Log(ctx, "singular_surfaces: " + a.name() + ", " + std::to_string(s.directions) +
                 " directions x " + std::to_string(1 << (a.size() - 1)) + " sign patterns");
    const std::vector<SurfacePoint> pts = SampleSingularSurfaces(a, s.directions, s.options);
    const InternalCounts counts = WritePoints(a, pts, &points);
    md.push_back(SummaryCells(s, a, pts, counts));
    summary.RowMixed(md.back());
  }
  StagedDirectory out(ctx.out_dir, "singular_surfaces");
  out.WriteText("points.csv", points.text());
  out.WriteText("summary.csv", summary.text());
  out.WriteText("summary.md", SummaryMarkdown(s, md));
  ExperimentReport rep{"singular_surfaces", out.final_path(), {}, {}};
  if (ctx.plots) {
    const std::string why = RunPlotScript(
        DataDir() / "experiments" / "plots" / "singular_surfaces.py", {out.staging().string()});
    if (!why.empty()) rep.notes.push_back(why);
  }
  out.Commit();
  return rep;
}

}  // namespace cmglab
