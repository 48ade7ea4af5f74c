// The tables and the text of experiment "spacecraft_control": summary.csv, rho_sweep.csv and
// summary.md with the paper's §4.3 claims as measured criteria.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cmglab/util.hpp"
#include "markdown.hpp"
#include "spacecraft_control_internal.hpp"

namespace cmglab::spacecraft_control {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string Yes(bool b) { return b ? "yes" : "no"; }

// The servo-mode paragraph of summary.md (empty in the paper's idealised mode).
std::string ServoNote(const Settings& s) {
  const GimbalServoOptions& o = s.run.servo;
  if (o.mode == GimbalServoMode::kIdeal) return "";
  std::ostringstream m;
  m << "**Gimbal servo `" << ToString(o.mode) << "`** (docs/spacecraft.md#gimbal-servo): the "
    << "gimbal rates are plant states driven toward the law's command, time constant "
    << o.time_constant << " s"
    << (o.mode == GimbalServoMode::kPi
            ? ", PI on the rate error with the motor torque as output (integral gain " +
                  FormatNumber(o.EffectiveIntegralGain()) + " 1/s^2)"
            : " (first order: gamma_ddot = (command - rate) / time constant)")
    << "; gimbal rate limit " << (o.rate_limit > 0 ? FormatNumber(o.rate_limit) + " rad/s" : "off")
    << ", acceleration limit "
    << (o.accel_limit > 0 ? FormatNumber(o.accel_limit) + " rad/s^2" : "off") << ". RK4 on "
    << "(omega, gamma, rate) in substeps h <= " << o.max_step_ratio << " x time constant, "
    << (o.step_tolerance > 0
            ? "chosen by step-doubling error control (local error <= " +
                  FormatNumber(o.step_tolerance) +
                  " x the momentum scale; substeps = the most in one dt, rk4_substeps the total, "
                  "unresolved_substeps those kept at the smallest substep above the tolerance)"
            : std::to_string(ServoSubsteps(o, s.run.dt)) + " fixed substep(s) per dt")
    << (s.run.control_sampling == ControlSampling::kZeroOrderHold
            ? "; controller and law sampled once per dt (zero-order hold: the command is held "
              "over each step, law_evaluations = one per step). The "
            : "; controller and law at every stage. The ")
    << "controller's tau_i uses the rate states (explicit: the tau_i and gamma_ddot keys do not "
    << "apply); its gamma_ddot term is left to feedback, exact in the plant. rate and rate_norm "
    << "are the plant's gimbal rates; saturated_steps counts substeps with a clipped or "
    << "non-finite command.\n\n";
  return m.str();
}

// One summary.csv row.
std::vector<std::string> SummaryCells(const Settings& s, const Ran& r, double dref, double dideal) {
  const bool servo = s.run.servo.mode != GimbalServoMode::kIdeal;
  const long start_row = std::lround(s.run.start_window / s.run.dt);
  const SpacecraftRunStats& st = r.stats;
  const LawOptions& o = r.options;
  const bool lee = o.law == "lee";
  const double cond_start = start_row < static_cast<long>(r.condition_number.size())
                                ? r.condition_number[start_row]
                                : nan;
  std::vector<std::string> cells = {r.initial,
                                    r.name,
                                    o.law,
                                    lee ? ToString(o.index) : "",
                                    lee ? ToString(o.hessian) : "",
                                    lee ? FormatNumber(o.rho) : "",
                                    ToString(s.params.inertia),
                                    FormatNumber(st.max_condition_number),
                                    FormatNumber(st.mean_condition_number),
                                    FormatNumber(cond_start),
                                    FormatNumber(st.max_rate_norm),
                                    FormatNumber(st.mean_rate_norm),
                                    FormatNumber(st.max_rate_norm_start),
                                    FormatNumber(st.rms_tracking_error),
                                    FormatNumber(st.max_tracking_error),
                                    FormatNumber(st.final_tracking_error),
                                    FormatNumber(dref),
                                    FormatNumber(dideal),
                                    FormatNumber(st.max_torque_error),
                                    FormatNumber(st.momentum_drift)};
  for (long v : {st.fallback_steps, st.b_indefinite_steps, st.rate_limited_steps,
                 st.nonfinite_steps, st.steps, st.law_evaluations})
    cells.push_back(std::to_string(v));
  if (servo) {
    cells.push_back(ToString(s.run.servo.mode));
    cells.push_back(FormatNumber(s.run.servo.time_constant));
    cells.push_back(std::to_string(st.substeps));
    cells.push_back(std::to_string(st.saturated_steps));
    for (long v : {st.rk4_substeps, st.rejected_substeps, st.unresolved_substeps})
      cells.push_back(std::to_string(v));
  }
  return cells;
}

}  // namespace

std::vector<std::string> AccuracyWarnings(const Settings& s, const std::vector<Ran>& ran) {
  std::vector<std::string> w;
  const bool held = s.run.control_sampling == ControlSampling::kZeroOrderHold;
  for (const auto& r : ran) {
    const SpacecraftRunStats& st = r.stats;
    if (st.unresolved_substeps == 0) continue;
    std::ostringstream m;
    m << "case " << r.name << " from " << r.initial << ": " << st.unresolved_substeps << " of "
      << st.rk4_substeps << " RK4 substeps stayed above the error tolerance "
      << FormatNumber(s.run.servo.step_tolerance)
      << " at the smallest substep (unresolved_substeps), so its momentum_drift "
      << FormatNumber(st.momentum_drift) << " and the other columns carry integration error; "
      << (held ? "a smaller servo_max_step_ratio (finer substeps) avoids it"
               : "control_sampling = \"zero_order_hold\" (the command held over each dt) avoids "
                 "it")
      << " (docs/spacecraft.md#control-sampling)";
    w.push_back(m.str());
  }
  return w;
}

const Ran* Find(const std::vector<Ran>& ran, const std::string& initial, const std::string& name) {
  for (const auto& r : ran)
    if (r.initial == initial && r.name == name) return &r;
  return nullptr;
}

std::vector<std::string> SummaryHeader(const Settings& s) {
  const bool servo = s.run.servo.mode != GimbalServoMode::kIdeal;
  std::vector<std::string> sum_header = {"initial",
                                         "case",
                                         "law",
                                         "index",
                                         "hessian",
                                         "rho",
                                         "inertia_model",
                                         "max_condition_number",
                                         "mean_condition_number",
                                         "condition_number_at_start_window",
                                         "max_rate_norm",
                                         "mean_rate_norm",
                                         "max_rate_norm_start",
                                         "rms_tracking_error",
                                         "max_tracking_error",
                                         "final_tracking_error",
                                         "omega_deviation_reference",
                                         "omega_deviation_ideal",
                                         "max_torque_error",
                                         "momentum_drift",
                                         "fallback_steps",
                                         "b_indefinite_steps",
                                         "rate_limited_steps",
                                         "infinite_steps",
                                         "steps",
                                         "law_evaluations"};
  // Servo mode only (the paper's idealised mode keeps the table as it was).
  if (servo)
    for (const char* h : {"gimbal_servo", "servo_time_constant", "substeps", "saturated_steps",
                          "rk4_substeps", "rejected_substeps", "unresolved_substeps"})
      sum_header.push_back(h);
  return sum_header;
}

std::vector<std::vector<std::string>> WriteSummaryCsv(const Settings& s,
                                                      const std::vector<Ran>& ran,
                                                      const Deviations& dev, StagedDirectory& out) {
  CsvWriter summary(SummaryHeader(s));
  std::vector<std::vector<std::string>> md;
  for (const auto& r : ran) {
    const auto [dref, dideal] = dev.at({r.initial, r.name});
    md.push_back(SummaryCells(s, r, dref, dideal));
    summary.RowMixed(md.back());
  }
  out.WriteText("summary.csv", summary.text());
  return md;
}

std::vector<std::vector<std::string>> WriteSweepCsv(const Settings& s,
                                                    const std::vector<SweepRow>& sweep,
                                                    StagedDirectory& out) {
  std::vector<std::string> sweep_header = {"index",
                                           "rho",
                                           "initial",
                                           "max_condition_number",
                                           "mean_condition_number",
                                           "max_rate_norm",
                                           "max_rate_norm_start",
                                           "rms_tracking_error",
                                           "objective",
                                           "max_rate_norm_all",
                                           "feasible",
                                           "chosen"};
  CsvWriter sweep_csv(sweep_header);
  std::vector<std::vector<std::string>> sweep_md;
  for (const auto& row : sweep) {
    for (size_t i = 0; i < s.initials.size(); ++i) {
      const SpacecraftRunStats& st = row.per_initial[i];
      sweep_csv.RowMixed({ToString(row.index), FormatNumber(row.rho), s.initials[i].name,
                          FormatNumber(st.max_condition_number),
                          FormatNumber(st.mean_condition_number), FormatNumber(st.max_rate_norm),
                          FormatNumber(st.max_rate_norm_start), FormatNumber(st.rms_tracking_error),
                          FormatNumber(row.objective), FormatNumber(row.max_rate),
                          Yes(row.feasible), Yes(row.chosen)});
    }
    std::vector<std::string> cells = {ToString(row.index), FormatNumber(row.rho)};
    for (const auto& st : row.per_initial) {
      cells.push_back(FormatNumber(st.max_condition_number));
      cells.push_back(FormatNumber(st.mean_condition_number));
      cells.push_back(FormatNumber(st.max_rate_norm));
    }
    cells.push_back(FormatNumber(row.objective));
    cells.push_back(Yes(row.feasible));
    cells.push_back(row.chosen ? "**chosen**" : "");
    sweep_md.push_back(cells);
  }
  if (s.sweep) out.WriteText("rho_sweep.csv", sweep_csv.text());

  return sweep_md;
}

namespace {

// The opening paragraphs and the summary table.
std::string Intro(const Settings& s, const std::vector<std::vector<std::string>>& md) {
  const std::vector<std::string> sum_header = SummaryHeader(s);
  const RateControlOptions& c = s.run.control;
  std::ostringstream m;
  m << "# Spacecraft angular-rate control (paper §4.3, Figs. 5–6)\n\n"
    << "Array " << s.array.name() << "; inertia model `" << ToString(s.params.inertia)
    << "`; J_T = diag(" << s.params.J_T(0, 0) << ", " << s.params.J_T(1, 1) << ", "
    << s.params.J_T(2, 2) << ") kg m², I_cf = " << s.params.I_cf << ", I_ch = " << s.params.I_ch
    << ", I_cg = " << s.params.I_cg << ", I_wh = " << s.params.I_wh
    << " kg m², Omega = " << s.params.Omega << " rad/s; K_P = " << c.K_P << "; omega0 = ["
    << FormatNumber(s.omega0[0]) << ", " << FormatNumber(s.omega0[1]) << ", "
    << FormatNumber(s.omega0[2]) << "] rad/s; external torque "
    << (s.tau_e.IsZero() ? "none" : "on") << ". RK4, dt = " << s.run.dt << " s, " << s.run.duration
    << " s; the steering law is evaluated at every RK4 "
    << "stage. tau_i in eq. (25): `" << ToString(c.tau_i) << "`"
    << (c.tau_i == TauIMode::kFixedPoint
            ? " (" + std::to_string(c.tau_i_iterations) + " law evaluations per stage)"
            : " (rates of the previous law evaluation)")
    << "; gamma_ddot: `" << ToString(c.gamma_ddot) << "`"
    << (c.gamma_ddot == GammaDdotMode::kPrevious ? " (finite difference of the previous step's "
                                                   "stage-4 and stage-1 rates, held over the step)"
                                                 : " (zero)")
    << ".\n\nColumns: statistics over every step t_k = k dt (stage-1 values). "
    << "max_rate_norm_start and condition_number_at_start_window: over / at t <= "
    << s.run.start_window << " s. omega_deviation_reference: max_k,i |omega_i - omega_i of `"
    << s.reference_case << "`| (same initial condition); omega_deviation_ideal: max_k,i against "
    << "the closed-form solution of omega' = -K_P (omega - omega_e) (what eq. (25) gives when "
    << "the torque is met exactly; nan with external torque). max_torque_error: "
    << "max_k |F rate - u| I_wh Omega (N m) — the torque the law did not deliver. momentum_drift: "
    << "max_k ||L_k| - |L_0|| / |L_0| with L = J_T omega + I_cg G rate + I_wh Omega sum h; "
    << "conserved only by the consistent model with the exact gamma_ddot (the prescribed-rate "
       "test), "
    << "here it also measures the gamma_ddot / tau_i approximations and, with large rates, "
    << "RK4 at dt = " << s.run.dt << " s. Everything in this folder is bit-reproducible.\n\n"
    << ServoNote(s) << MarkdownTable(sum_header, md, 2);

  return m.str();
}

// The ρ sweep section (empty without a sweep).
std::string SweepSection(const Settings& s, const std::vector<std::vector<std::string>>& sweep_md) {
  std::ostringstream m;
  if (s.sweep) {
    m << "\n## rho sweep\n\nFor each lee index, case `lee-V<k>` (paper Hessian mode, [law] "
         "defaults) is run from every initial condition with each rho. Criterion: minimise "
      << (s.rho.criterion == RhoSweepCriterion::kMeanCondition
              ? "the time-mean condition number averaged over the initial conditions"
              : "the largest peak condition number over the initial conditions")
      << ", subject to max |rate| <= " << s.rho.rate_bound
      << " rad/s over all initial conditions (ties: the smaller rho; if no rho meets the bound, "
         "the rho with the smallest peak rate). The chosen rho is used by every main case of "
         "that index.\n\n";
    std::vector<std::string> h = {"index", "rho"};
    for (const auto& ic : s.initials) {
      h.push_back(ic.name + " max cond");
      h.push_back(ic.name + " mean cond");
      h.push_back(ic.name + " max rate");
    }
    h.push_back("objective");
    h.push_back("rate bound met");
    h.push_back("chosen");
    m << MarkdownTable(h, sweep_md);
  }

  return m.str();
}

}  // namespace

std::string SummaryMarkdown(const Settings& s, const std::vector<std::vector<std::string>>& md,
                            const std::vector<std::vector<std::string>>& sweep_md,
                            const std::vector<SweepRow>& sweep, const std::vector<Ran>& ran,
                            const Deviations& dev) {
  std::ostringstream m;
  m << Intro(s, md) << SweepSection(s, sweep_md);
  m << ClaimsSection(s, sweep, ran, dev);  // paper §4.3, each claim as a measurable criterion
  if (const auto warnings = AccuracyWarnings(s, ran); !warnings.empty()) {
    m << "\n## Warnings\n\n";
    for (const auto& w : warnings) m << "- " << w << "\n";
  }
  if (!s.skipped.empty()) {
    m << "\nSkipped cases:\n";
    for (const auto& k : s.skipped) m << "- " << k << "\n";
  }
  return m.str();
}

}  // namespace cmglab::spacecraft_control
