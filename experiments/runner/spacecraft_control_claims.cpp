// The paper's §4.3 claims as measured criteria, the last section of summary.md of experiment
// "spacecraft_control" (spacecraft_control_report.cpp writes the rest).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cmglab/util.hpp"
#include "spacecraft_control_internal.hpp"

namespace cmglab::spacecraft_control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Claim 1: V1's peak rate at the start against V2's and V3's (also at equal ρ, from the sweep).
std::string ClaimPeakRate(const Settings& s, const std::vector<Ran>& ran,
                          const std::vector<SweepRow>& sweep) {
  std::ostringstream m;
  const Ran* a1 = Find(ran, s.fig5_initial, s.reference_case);
  const Ran* v1 = Find(ran, s.fig5_initial, "lee-V1");
  const Ran* v2 = Find(ran, s.fig5_initial, "lee-V2");
  const Ran* v3 = Find(ran, s.fig5_initial, "lee-V3");
  if (v1 && v2 && v3) {
    const double p1 = v1->stats.max_rate_norm_start, p2 = v2->stats.max_rate_norm_start,
                 p3 = v3->stats.max_rate_norm_start;
    const double ratio = p1 / std::max(p2, p3);
    m << "1. *From " << s.fig5_initial << ", V1 demands a far larger peak |rate| at the start than "
      << "V2 and V3.* Criterion: peak |rate| over t <= " << s.run.start_window
      << " s of lee-V1 >= " << s.far_larger_factor << " x the larger of lee-V2's and lee-V3's. "
      << "Measured: V1 " << FormatNumber(p1) << ", V2 " << FormatNumber(p2) << ", V3 "
      << FormatNumber(p3);
    if (a1) m << ", " << s.reference_case << " " << FormatNumber(a1->stats.max_rate_norm_start);
    m << " rad/s; ratio " << FormatNumber(ratio) << ": "
      << (ratio >= s.far_larger_factor ? "holds" : "does not hold") << ".";
    // The same at equal ρ, from the sweep.
    std::vector<std::string> eq;
    size_t i5 = 0;
    for (size_t i = 0; i < s.initials.size(); ++i)
      if (s.initials[i].name == s.fig5_initial) i5 = i;
    for (double rho : s.rho.values) {
      double q[3] = {kNan, kNan, kNan};
      for (const auto& row : sweep)
        if (row.rho == rho && static_cast<int>(row.index) <= 2)
          q[static_cast<int>(row.index)] = row.per_initial[i5].max_rate_norm_start;
      if (std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))
        eq.push_back("rho " + FormatNumber(rho) + ": " + FormatNumber(q[0] / std::max(q[1], q[2])));
    }
    if (!eq.empty()) m << " At equal rho (sweep), the ratio is " << Join(eq, "; ") << ".";
    m << "\n";
  }
  return m.str();
}

// Claim 2, per initial condition: V2 and V3 keep the condition number below the reference's.
std::string ClaimCondition(const Settings& s, const std::vector<Ran>& ran, int* item) {
  std::ostringstream m;
  const long start_row = std::lround(s.run.start_window / s.run.dt);
  for (const auto& ic : s.initials) {
    const Ran* a = Find(ran, ic.name, s.reference_case);
    const Ran* b2 = Find(ran, ic.name, "lee-V2");
    const Ran* b3 = Find(ran, ic.name, "lee-V3");
    if (!a || !b2 || !b3) continue;
    auto below = [&](const Ran* v) {
      long k = 0;
      for (size_t j = 0; j < v->condition_number.size(); ++j)
        k += v->condition_number[j] <= a->condition_number[j];
      return double(k) / v->condition_number.size();
    };
    const bool holds = b2->stats.mean_condition_number < a->stats.mean_condition_number &&
                       b3->stats.mean_condition_number < a->stats.mean_condition_number &&
                       b2->stats.max_condition_number <= a->stats.max_condition_number &&
                       b3->stats.max_condition_number <= a->stats.max_condition_number;
    m << (*item)++ << ". *From " << ic.name << ", V2 and V3 keep the condition number below the "
      << "no-null-motion case.* Criterion: time-mean and peak condition number of lee-V2 and "
      << "lee-V3 below (peak: not above) " << s.reference_case
      << "'s. Measured mean / peak: " << s.reference_case << " "
      << FormatNumber(a->stats.mean_condition_number) << " / "
      << FormatNumber(a->stats.max_condition_number) << ", V2 "
      << FormatNumber(b2->stats.mean_condition_number) << " / "
      << FormatNumber(b2->stats.max_condition_number) << ", V3 "
      << FormatNumber(b3->stats.mean_condition_number) << " / "
      << FormatNumber(b3->stats.max_condition_number) << "; fraction of steps with condition "
      << "number not above " << s.reference_case << "'s: V2 " << FormatNumber(below(b2)) << ", V3 "
      << FormatNumber(below(b3)) << ": " << (holds ? "holds" : "does not hold")
      << ". (The paper adds that V2 and V3 apply somewhat larger rates than no null motion all "
         "along: mean |rate| "
      << s.reference_case << " " << FormatNumber(a->stats.mean_rate_norm) << ", V2 "
      << FormatNumber(b2->stats.mean_rate_norm) << ", V3 " << FormatNumber(b3->stats.mean_rate_norm)
      << " rad/s; condition number at t = " << s.run.start_window << " s: " << s.reference_case
      << " "
      << FormatNumber(
             a->condition_number.at(std::min<size_t>(start_row, a->condition_number.size() - 1)))
      << ", V2 "
      << FormatNumber(
             b2->condition_number.at(std::min<size_t>(start_row, b2->condition_number.size() - 1)))
      << ", V3 "
      << FormatNumber(
             b3->condition_number.at(std::min<size_t>(start_row, b3->condition_number.size() - 1)))
      << ".)\n";
  }
  return m.str();
}

// Claim 3: while the torque is realisable, ω tracking is the same for every law.
std::string ClaimTracking(const Settings& s, const std::vector<Ran>& ran, const Deviations& dev,
                          int item) {
  std::ostringstream m;
  {
    // Against the closed-form ideal closed loop (equal for every law by construction), or, with
    // an external torque, against the reference case.
    const bool ideal = s.tau_e.IsZero();
    double worst = 0;
    std::vector<std::string> exact, inexact, over;
    for (const auto& r : ran) {
      const auto [dref, dideal] = dev.at({r.initial, r.name});
      const double d = ideal ? dideal : dref;
      const std::string id = r.initial + "/" + r.name;
      if (r.stats.max_torque_error <= s.realisable_torque) {
        exact.push_back(id);
        if (std::isfinite(d)) worst = std::max(worst, d);
        if (d > s.tracking_tolerance)
          over.push_back(id + " (" + FormatNumber(d) + " rad/s, max |rate| " +
                         FormatNumber(r.stats.max_rate_norm) + " rad/s)");
      } else {
        inexact.push_back(id + " (torque error " + FormatNumber(r.stats.max_torque_error) +
                          " N m, omega deviation " + FormatNumber(d) + " rad/s)");
      }
    }
    m << item
      << ". *While the torque is realisable, the omega tracking is the same for every law.* "
      << "Criterion: every run whose max torque error is <= " << s.realisable_torque
      << " N m has every omega component within " << s.tracking_tolerance << " rad/s of "
      << (ideal ? "the ideal closed loop omega' = -K_P (omega - omega_e)"
                : "`" + s.reference_case + "`")
      << " at every step. Measured: " << exact.size() << " such runs, largest deviation "
      << FormatNumber(worst)
      << " rad/s: " << (worst <= s.tracking_tolerance ? "holds" : "does not hold")
      << ". Above the tolerance: " << (over.empty() ? "none" : Join(over, "; "))
      << ". Runs whose torque is not met: " << (inexact.empty() ? "none" : Join(inexact, "; "))
      << ".\n";
  }
  return m.str();
}

}  // namespace

std::string ClaimsSection(const Settings& s, const std::vector<SweepRow>& sweep,
                          const std::vector<Ran>& ran, const Deviations& dev) {
  std::ostringstream m;
  m << "\n## The paper's claims, measured\n\n" << ClaimPeakRate(s, ran, sweep);
  int item = 2;
  m << ClaimCondition(s, ran, &item);
  m << ClaimTracking(s, ran, dev, item);
  return m.str();
}

}  // namespace cmglab::spacecraft_control
