// Per-step statistics of the §4.3 rate loop (SpacecraftRunStats), shared by the ideal loop
// (spacecraft_simulation.cpp) and the gimbal-servo loop (spacecraft_servo_loop.cpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "cmglab/sim/spacecraft_simulation.hpp"

namespace cmglab::internal {

class RateLoopStats {
 public:
  // One recorded row k at time t: condition number, ‖γ̇‖, tracking error ‖ω − ω^e‖, torque
  // error (N m; hw = I_wh Ω normalises it) and |L|. The first row sets the reference |L| of
  // momentum_drift.
  void Add(long k, double t, double dt, double start_window, double cond, double rate_norm,
           double err, double torque_err, double hw, double L, SpacecraftRunStats* s) {
    if (k == 0) s->initial_momentum_norm = L;
    if (std::isfinite(cond)) {
      s->max_condition_number = std::max(s->max_condition_number, cond);
      sum_cond_ += cond;
      ++finite_cond_;
    } else {
      ++s->nonfinite_steps;
    }
    s->max_rate_norm = std::max(s->max_rate_norm, rate_norm);
    sum_rate_ += rate_norm;
    if (t <= start_window + 1e-9 * dt)
      s->max_rate_norm_start = std::max(s->max_rate_norm_start, rate_norm);
    sum_err2_ += err * err;
    s->max_tracking_error = std::max(s->max_tracking_error, err);
    s->final_tracking_error = err;
    s->max_torque_error = std::max(s->max_torque_error, torque_err);
    const double normalised = torque_err / hw;
    sum_torque_err2_ += normalised * normalised;
    if (s->initial_momentum_norm > 0)
      s->momentum_drift = std::max(
          s->momentum_drift, std::abs(L - s->initial_momentum_norm) / s->initial_momentum_norm);
  }

  // The means over `rows` recorded rows.
  void Finish(long rows, SpacecraftRunStats* s) const {
    s->mean_condition_number = finite_cond_ ? sum_cond_ / finite_cond_ : 0;
    s->rms_tracking_error = std::sqrt(sum_err2_ / rows);
    s->mean_rate_norm = sum_rate_ / rows;
    s->rms_normalised_torque_error = rows ? std::sqrt(sum_torque_err2_ / rows) : 0;
  }

 private:
  double sum_cond_ = 0, sum_err2_ = 0, sum_rate_ = 0, sum_torque_err2_ = 0;
  long finite_cond_ = 0;
};

}  // namespace cmglab::internal
