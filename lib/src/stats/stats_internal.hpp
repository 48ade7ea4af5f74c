// Helpers shared by descriptive.cpp and paired.cpp (not installed).
#pragma once

#include <limits>
#include <vector>

namespace cmglab::stats {
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace cmglab::stats

namespace cmglab::stats::internal {

// a + f(b − a), exact at f = 0 and for a = b (also when both are ±∞).
double Lerp(double a, double b, double f);
// x without its NaN entries, in order.
std::vector<double> WithoutNaN(std::vector<double> x);
// The type-7 quantile (descriptive.hpp) of a sorted, NaN-free, non-empty x.
double QuantileOfSorted(const std::vector<double>& x, double p);

}  // namespace cmglab::stats::internal
