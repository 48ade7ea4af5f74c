// Experiment "spacecraft_control" (paper §4.3), shared by its three files:
// spacecraft_control_config.cpp (the TOML), spacecraft_control.cpp (the runs) and
// spacecraft_control_report.cpp (summary.csv, rho_sweep.csv, summary.md). Runner-private.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/sim/rho_sweep.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"
#include "experiment.hpp"
#include "output.hpp"

namespace cmglab::spacecraft_control {

struct Initial {
  std::string name;
  Eigen::VectorXd gamma;  // rad
};

struct Settings {
  std::string folder = "spacecraft_control";  // DIR/<folder>/ (root key `output`)
  Array array = MakePyramid(4, kDefaultSkew);
  SpacecraftParameters params;
  TorqueProfile tau_e;
  Vec3 omega0{0.01, 0.05, -0.01};
  SpacecraftRunOptions run;
  double sample_every = 0.1;
  long sample_stride = 1;
  std::vector<Initial> initials;
  LawOptions defaults;
  std::vector<std::pair<std::string, LawOptions>> cases;
  std::vector<std::string> skipped;
  // ρ sweep.
  bool sweep = true;
  std::vector<IndexId> sweep_indices;
  RhoSweepOptions rho;  // grid, criterion, rate bound
  // Claims.
  std::string reference_case = "pinv";
  double far_larger_factor = 3.0;
  double realisable_torque = 1e-6;   // N m
  double tracking_tolerance = 1e-6;  // rad/s
  // Figures.
  std::string fig5_initial = "I1", fig6_initial = "I2";
  std::vector<std::string> figure_cases;
};

// The whole TOML, validated (Config::Finish called).
Settings Read(const Config& cfg, const ExperimentContext& ctx);

inline RateControlCase Case(const Settings& s) {
  return {s.array, s.params, s.tau_e, s.omega0, s.run};
}

struct SweepRow : RhoSweepRow {
  IndexId index;
};

// One main case from one initial condition: its statistics and the per-step series the claims
// need.
struct Ran {
  std::string initial, name;
  LawOptions options;
  SpacecraftRunStats stats;
  std::vector<double> t, omega, condition_number, rate_norm;  // every step
};

// One line per run whose substep error control stayed above its tolerance (unresolved_substeps
// > 0): the case, the initial condition, the count and the setting that avoids it. Empty when
// every substep met the tolerance (or without error control).
std::vector<std::string> AccuracyWarnings(const Settings& s, const std::vector<Ran>& ran);

// The (initial, case) run, or nullptr.
const Ran* Find(const std::vector<Ran>& ran, const std::string& initial, const std::string& name);

// ω deviations of a run, max over steps and axes: from the reference case (nan without one of the
// same length) and from the ideal closed loop (nan with an external torque).
using Deviations = std::map<std::pair<std::string, std::string>, std::pair<double, double>>;
Deviations ComputeDeviations(const Settings& s, const std::vector<Ran>& ran);

// summary.csv (written to out) and the rows of its Markdown table; the table's header.
std::vector<std::string> SummaryHeader(const Settings& s);
std::vector<std::vector<std::string>> WriteSummaryCsv(const Settings& s,
                                                      const std::vector<Ran>& ran,
                                                      const Deviations& dev, StagedDirectory& out);
// rho_sweep.csv (written to out when the sweep ran) and the rows of its Markdown table.
std::vector<std::vector<std::string>> WriteSweepCsv(const Settings& s,
                                                    const std::vector<SweepRow>& sweep,
                                                    StagedDirectory& out);
// summary.md.
std::string SummaryMarkdown(const Settings& s, const std::vector<std::vector<std::string>>& md,
                            const std::vector<std::vector<std::string>>& sweep_md,
                            const std::vector<SweepRow>& sweep, const std::vector<Ran>& ran,
                            const Deviations& dev);

// The "The paper's claims, measured" section of summary.md (spacecraft_control_claims.cpp).
std::string ClaimsSection(const Settings& s, const std::vector<SweepRow>& sweep,
                          const std::vector<Ran>& ran, const Deviations& dev);

}  // namespace cmglab::spacecraft_control
