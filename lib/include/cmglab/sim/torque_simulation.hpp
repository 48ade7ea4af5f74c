// Torque-generation simulation (paper §4.2): integrate γ under a steering law for a commanded
// torque history with explicit Euler, eq. (24): γ_{k+1} = γ_k + Δt γ̇_k.
//
// Torque error (docs/paper.md#torque-error): e_k = ‖F(γ_{k+1}) γ̇_k − u^c(t_k)‖ — the torque
// the commanded rates actually give at the updated angles (eq. 7 makes F(γ_k)γ̇_k = u^c exactly).
#pragma once

#include <functional>
#include <vector>

#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {

struct TorqueRunOptions {
  double dt = 0.001;       // Δt of eq. (24), as the paper
  double duration = 40.0;  // docs/paper.md#horizons: Fig. 3(c)–(d) behaviour needs t > 30 s
  int sample_stride = 10;  // record every k-th step (0.01 s at Δt = 0.001)
  bool record = true;      // keep samples (off for Monte Carlo)
  // Singular encounters (docs/singularity.md#encounters): when > 0, every excursion of the
  // condition number above this threshold (from the first step above it to the next step at or
  // below it, or the end of the run) is one encounter, classified once, at the step of the
  // excursion's largest condition number, by ClassifySingularity (the nearby singular state along
  // the smallest singular direction). 0 = off (no cost, no change to any other statistic).
  double encounter_condition = 0;
  // Event counts of TorqueRunStats (statistics only; they change nothing else): a step's torque
  // error is excessive above error_threshold; its condition number favourable below
  // favourable_condition; an excessive step above ill_conditioned is counted apart.
  double error_threshold = 0.1, favourable_condition = 10, ill_conditioned = 20;
  // With a TorqueProfile command: u^c(t_k) by TorqueProfile::Sequence (each sinusoid advanced by
  // the angle-addition recurrence, re-anchored with libm every 64 steps; within its drift bound of
  // the profile's Evaluate, about 1e-13 over 2·10⁴ steps) instead of a libm sin per term and step.
  // Off by default: the command is evaluated at every step (Monte Carlo turns it on,
  // docs/performance.md#torque-recurrence).
  bool torque_recurrence = false;
  // SteerWorkspace::report_index: false skips the reported index of a law that does not evaluate
  // one itself (its index_value, the series' and max_index_value, read 0; nothing else changes).
  // The Monte Carlo, which reports no index, turns it off.
  bool report_index = true;
};

// One row of the series: the state at step k = i * sample_stride, and the peaks over the steps
// k … k + sample_stride - 1 that this row stands for, so that a plotted peak is the peak the
// summary reports (between two samples the error can spike by orders of magnitude).
struct TorqueSample {
  double t;
  Eigen::VectorXd gamma, rates;
  Vec3 uc;
  double torque_error, condition_number, index_value;
  double peak_torque_error, peak_condition_number;  // maxima over the row's steps
};

// Per-run statistics over every step (not only the samples).
struct TorqueRunStats {
  SolveRecord solves;  // per solve of a solver law: wall time, iterations
  long steps = 0;
  double max_torque_error = 0, rms_torque_error = 0;
  double max_condition_number = 0, mean_condition_number = 0;
  double max_rate_norm = 0;
  double min_sigma3 = 0;
  double max_index_value = 0;
  // fallback_steps: the pseudo-inverse replaced the law, or eq. (7) replaced a failed solve.
  long b_indefinite_steps = 0, b_modified_steps = 0, fallback_steps = 0, limited_steps = 0,
       rate_limited_steps = 0, singular_steps = 0;
  long nonfinite_steps = 0;  // steps whose index value or κ was +∞ (reported, not averaged)
  // Solver back-ends (eq. 8): steps a back-end solved, steps it fell back to eq. (7) (also counted
  // in fallback_steps), and the summed wall time of its solves in µs (not bit-reproducible).
  long solver_steps = 0, solver_fallback_steps = 0;
  double solver_time_us = 0;
  double max_solver_deviation = 0;  // max SolverSummary::analytic_deviation (finite ones)
  // Singular encounters (TorqueRunOptions::encounter_condition), by type of the nearby state.
  long encounters = 0, elliptic_encounters = 0, hyperbolic_encounters = 0,
       degenerate_encounters = 0;
  // The paper's §4.2 claims as counts over every step (TorqueRunOptions thresholds): steps with an
  // excessive torque error, episodes (maximal runs of consecutive such steps), the excessive steps
  // at a condition number above ill_conditioned, and the share of favourable steps.
  long excess_error_steps = 0, excess_error_episodes = 0, excess_error_ill_conditioned_steps = 0;
  double fraction_favourable = 0;
  Eigen::VectorXd final_gamma;
  double seconds = 0;  // wall time of the loop (not bit-reproducible)
};

struct TorqueRunResult {
  TorqueRunStats stats;
  std::vector<TorqueSample> samples;
  std::vector<double> torque_error;      // every step (for claims); filled when record is set
  std::vector<double> condition_number;  // every step; filled when record is set
  std::vector<double> index_value;       // every step; filled when record is set
};

template <int N>
TorqueRunResult RunTorqueGeneration(const SteeringLaw<N>& law, const ArrayModel<N>& model,
                                    const VecN<N>& gamma0,
                                    const std::function<Vec3(double)>& torque,
                                    const TorqueRunOptions& options);
// The same for a three-channel profile (std::invalid_argument otherwise), evaluated as
// options.torque_recurrence says; without it, the same bits as the overload above.
template <int N>
TorqueRunResult RunTorqueGeneration(const SteeringLaw<N>& law, const ArrayModel<N>& model,
                                    const VecN<N>& gamma0, const TorqueProfile& torque,
                                    const TorqueRunOptions& options);

}  // namespace cmglab
