// Classical RK4 over one interval [t0, t0 + dt] in substeps, fixed or with error control.
//
// Fixed (tolerance ≤ 0): ⌈dt / h_max⌉ equal substeps (the classical scheme, order 4).
// Adaptive (tolerance > 0): step doubling (Richardson extrapolation's error estimate; E. Hairer,
// S. P. Nørsett, G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Springer 1993,
// §II.4). Each substep h is taken once (y_h) and as two halves (y_h/2); for an order-4 method
// y_h − y_h/2 ≈ (15/16) of the error of y_h, and the halves' error is about 1/16 of it. The halves
// are kept when error(y_h, y_h/2) ≤ tolerance; otherwise the substep is retried shorter. Next
// substep (both cases, standard controller, ibid. §II.4 eq. (4.13)):
// clang-format off
//   h ← h · min(4, max(0.2, 0.9 (tolerance / err)^(1/5))),   h_min ≤ h ≤ h_max
// clang-format on
// h_max is the caller's stability cap (for a first-order servo with time constant τ_s, RK4 is
// stable for h < 2.78 τ_s). A substep that still fails at h_min is kept and counted
// (`unresolved`), so a run never stalls; a non-finite result at h_min throws std::runtime_error.
//
//   Rk4SubstepOptions o{h_max, 1e-12};
//   double h = o.h_max;                    // carried from interval to interval
//   Rk4SubstepStats st;
//   Rk4Interval<Y, K>(o, t, dt, k1, &y, &h, &st, deriv, step, error);
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cmglab {

struct Rk4SubstepOptions {
  double h_max = 0;           // > 0, largest substep
  double tolerance = 0;       // ≤ 0: fixed substeps; > 0: bound on error(y_h, y_h/2) to keep
  double h_min_ratio = 1e-2;  // smallest adaptive substep, relative to h_max
};

struct Rk4SubstepStats {
  long substeps = 0;         // kept substeps (adaptive: each half counts)
  long rejected = 0;         // adaptive substeps retried shorter
  long unresolved = 0;       // kept at h_min with the error above tolerance
  long flagged = 0;          // kept substeps whose step reported an event (e.g. a saturated stage)
  int max_per_interval = 0;  // most kept substeps in one call
  double min_step = std::numeric_limits<double>::infinity();  // smallest kept substep
};

// ⌈dt / h_max⌉ (at least 1; a relative slack keeps dt = k h_max at k).
inline int FixedRk4Substeps(double h_max, double dt) {
  return std::max(1, static_cast<int>(std::ceil(dt / h_max * (1 - 1e-12))));
}

// Advances *y from t0 to t0 + dt. k1_t0 is the derivative at (t0, *y).
//   deriv(t, y, &k)               the derivative at (t, y)
//   step(t, h, y, k1, &out) → int one RK4 step from (t, y), its first stage k1 given; returns
//                                 the number of events (saturated stages, …); out may alias y
//   error(a, b) → double          size of a − b (NaN or ∞ for a non-finite state)
// *h_next carries the adaptive substep between calls (start with o.h_max; unused when fixed).
template <class Y, class K, class Deriv, class Step, class Error>
void Rk4Interval(const Rk4SubstepOptions& o, double t0, double dt, const K& k1_t0, Y* y,
                 double* h_next, Rk4SubstepStats* st, Deriv&& deriv, Step&& step, Error&& error) {
  int kept = 0;
  if (!(o.tolerance > 0)) {
    const int n = FixedRk4Substeps(o.h_max, dt);
    const double h = dt / n;
    K k1;
    for (int j = 0; j < n; ++j) {
      const double tj = t0 + j * h;
      if (j > 0) deriv(tj, *y, &k1);
      st->flagged += step(tj, h, *y, j > 0 ? k1 : k1_t0, y) > 0;
    }
    st->substeps += n;
    st->min_step = std::min(st->min_step, h);
    st->max_per_interval = std::max(st->max_per_interval, n);
    return;
  }
  const double h_min = o.h_max * o.h_min_ratio, t_end = t0 + dt;
  double t = t0;
  K k1 = k1_t0, k1_mid;
  Y coarse, mid, fine;
  bool first = true;
  while (t_end - t > 1e-12 * dt) {
    if (!first) deriv(t, *y, &k1);
    first = false;
    const double remaining = t_end - t;
    // The last substep of the interval ends exactly at t_end (no sliver shorter than h_min left).
    const bool last = *h_next + h_min >= remaining;
    double h = last ? remaining : std::min(*h_next, remaining);
    bool truncated = h < *h_next;  // shortened only to land on t_end
    for (;;) {
      step(t, h, *y, k1, &coarse);
      const int ev_a = step(t, 0.5 * h, *y, k1, &mid);
      deriv(t + 0.5 * h, mid, &k1_mid);
      const int ev_b = step(t + 0.5 * h, 0.5 * h, mid, k1_mid, &fine);
      const double err = error(coarse, fine);
      const bool ok = err <= o.tolerance;
      const double fac =
          std::isfinite(err)
              ? std::clamp(0.9 * std::pow(o.tolerance / std::max(err, 1e-300), 0.2), 0.2, 4.0)
              : 0.2;
      if (ok || h <= h_min * (1 + 1e-12)) {
        if (!std::isfinite(err))
          throw std::runtime_error("RK4 substeps: the state became non-finite at t = " +
                                   std::to_string(t) + " s with the smallest substep");
        st->unresolved += !ok;
        st->flagged += (ev_a > 0) + (ev_b > 0);
        st->min_step = std::min(st->min_step, 0.5 * h);
        *y = fine;
        kept += 2;
        t = h == remaining ? t_end : t + h;
        const double proposal = std::clamp(h * fac, h_min, o.h_max);
        // A substep shortened only to land on t_end does not shrink the next one.
        *h_next = truncated && ok ? std::max(*h_next, proposal) : proposal;
        *h_next = std::min(*h_next, o.h_max);
        break;
      }
      ++st->rejected;
      truncated = false;
      h = std::max(h_min, h * fac);
    }
  }
  st->substeps += kept;
  st->max_per_interval = std::max(st->max_per_interval, kept);
}

}  // namespace cmglab
