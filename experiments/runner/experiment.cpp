#include "experiment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>

#include "case_name.hpp"

namespace cmglab {

namespace {
struct Kind {
  const char* name;
  ExperimentFn run;
};
const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> k = {
      {"index_comparison", &RunIndexComparison},
      {"torque_generation", &RunTorqueGenerationExperiment},
      {"monte_carlo", &RunMonteCarloExperiment},
      {"spacecraft_control", &RunSpacecraftControl},
      {"steering_benchmarks", &RunSteeringBenchmarks},
      {"singular_surfaces", &RunSingularSurfaces},
  };
  return k;
}
}  // namespace

std::vector<std::string> ExperimentKinds() {
  std::vector<std::string> v;
  for (const auto& k : Kinds()) v.push_back(k.name);
  return v;
}

void Log(const ExperimentContext& ctx, const std::string& line) {
  if (ctx.log) *ctx.log << line << std::endl;
}

namespace {
const Kind& FindKind(const ConfigTable& root) {
  const std::string kind = root.String("experiment");
  for (const auto& k : Kinds()) {
    if (kind == k.name) return k;
  }
  std::string known;
  for (const auto& k : Kinds()) known += (known.empty() ? "" : ", ") + std::string(k.name);
  root.Fail("experiment", "unknown experiment '" + kind + "' (known: " + known + ")");
}

std::string Validate(Config cfg) {
  cfg.SetValidateOnly();
  const Kind& k = FindKind(cfg.Root());
  try {
    k.run(cfg, ExperimentContext{"", false, false, nullptr});
  } catch (const ConfigValidated&) {
    return k.name;
  }
  throw std::logic_error(std::string("experiment '") + k.name +
                         "' computed without calling Config::Finish() first");
}
}  // namespace

ExperimentReport RunExperimentFile(const std::string& file, const ExperimentContext& ctx) {
  const Config cfg = Config::Load(file);
  return FindKind(cfg.Root()).run(cfg, ctx);
}

std::string ValidateExperimentFile(const std::string& file) { return Validate(Config::Load(file)); }

std::string ValidateExperimentText(const std::string& text, const std::string& name) {
  return Validate(Config::Parse(text, name));
}

Array ReadArray(const ConfigTable& t) {
  const std::string name = t.String("name", "pyramid4");
  const double beta_deg =
      t.Number("beta_deg", kDefaultSkew * 180 / std::numbers::pi, Range::Open(0, 90));
  try {
    return MakeArray(name, beta_deg * std::numbers::pi / 180);
  } catch (const std::invalid_argument& e) {
    t.Fail("name", e.what());
  }
}

LawOptions ReadLawDefaults(const ConfigTable& t) {
  LawOptions o;
  o.c = t.Number("c", o.c, Range::Positive());
  o.rho = t.Number("rho", o.rho, Range::NonNegative());
  if (t.Has("W_diag")) {
    const auto w = t.Numbers("W_diag", std::nullopt);
    o.W = Eigen::MatrixXd::Zero(w.size(), w.size());
    for (size_t i = 0; i < w.size(); ++i) {
      if (!(w[i] > 0)) t.Fail("W_diag", "entries must be > 0");
      o.W(i, i) = w[i];
    }
  }
  o.b_floor = t.Number("b_floor", o.b_floor, Range::Positive());
  o.lambda0 = t.Number("lambda0", o.lambda0, Range::NonNegative());
  o.mu = t.Number("mu", o.mu, Range::Any());
  o.dither_amplitude = t.Number("dither_amplitude", o.dither_amplitude, Range::NonNegative());
  o.dither_frequency = t.Number("dither_frequency", o.dither_frequency, Range::Any());
  const auto ph =
      t.Numbers("dither_phase",
                std::vector<double>{o.dither_phase[0], o.dither_phase[1], o.dither_phase[2]}, 3);
  o.dither_phase = Eigen::Vector3d(ph[0], ph[1], ph[2]);
  o.lg_gain = t.Number("lg_gain", o.lg_gain, Range::Any());
  o.rate_limit = t.Number("rate_limit", o.rate_limit, Range::NonNegative());
  // [law.<law>]: the parameters a law declares for itself (LawParameter), checked against their
  // declared ranges; an undeclared key is an unknown key.
  for (const std::string& law : SteeringLawNames()) {
    const SteeringLawDefinition* d = FindSteeringLaw(law);
    if (d->parameters.empty() || !t.Has(law)) continue;
    const ConfigTable sub = t.Table(law);
    for (const LawParameter& p : d->parameters)
      if (sub.Has(p.name))
        o.parameters[law + "." + p.name] =
            sub.Number(p.name, std::nullopt, Range::Closed(p.min, p.max));
  }
  return o;
}

std::vector<std::pair<std::string, LawOptions>> ReadCases(const ConfigTable& root,
                                                          const std::string& key,
                                                          const LawOptions& defaults,
                                                          std::vector<std::string>* skipped) {
  const auto names = root.Strings(key, std::nullopt);
  if (names.empty()) root.Fail(key, "needs at least one case");
  const auto backends = SteeringBackendNames();
  std::vector<std::pair<std::string, LawOptions>> cases;
  for (const auto& n : names) {
    for (const auto& c : cases)
      if (c.first == n) root.Fail(key, "case '" + n + "' is listed twice");
    try {
      LawOptions o = ParseCaseName(n, defaults);
      if (std::find(backends.begin(), backends.end(), o.backend) == backends.end()) {
        // A back-end that was not compiled in: skip the case, say so.
        if (skipped) skipped->push_back(n + " (back-end '" + o.backend + "' not compiled in)");
        continue;
      }
      std::string error;
      if (!o.IsValid(&error)) root.Fail(key, "case '" + n + "': " + error);
      cases.emplace_back(n, o);
    } catch (const std::invalid_argument& e) {
      root.Fail(key, e.what());
    }
  }
  return cases;
}

}  // namespace cmglab
