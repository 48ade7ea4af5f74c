// Descriptive statistics (cmglab/stats/descriptive.hpp); NaN and empty-input policy in the header.
#include "cmglab/stats/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "stats_internal.hpp"

namespace cmglab::stats {

namespace {

// The pairs (x_i, y_i) with neither member NaN, in order.
void PairsWithoutNaN(const std::vector<double>& x, const std::vector<double>& y,
                     std::vector<double>* a, std::vector<double>* b, const char* what) {
  if (x.size() != y.size())
    throw std::invalid_argument(std::string(what) + ": paired series of sizes " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()));
  a->clear();
  b->clear();
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    a->push_back(x[i]);
    b->push_back(y[i]);
  }
}
}  // namespace

namespace internal {

double Lerp(double a, double b, double f) { return (f == 0 || a == b) ? a : a + f * (b - a); }

std::vector<double> WithoutNaN(std::vector<double> x) {
  std::erase_if(x, [](double v) { return std::isnan(v); });
  return x;
}

double QuantileOfSorted(const std::vector<double>& x, double p) {
  const double h = static_cast<double>(x.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  return Lerp(x[lo], x[hi], h - static_cast<double>(lo));
}

}  // namespace internal

double Mean(const std::vector<double>& x) {
  double s = 0;
  size_t n = 0;
  for (double v : x) {
    if (std::isnan(v)) continue;
    s += v;
    ++n;
  }
  return n ? s / static_cast<double>(n) : kNaN;
}

double Rms(const std::vector<double>& x) {
  double s = 0;
  size_t n = 0;
  for (double v : x) {
    if (std::isnan(v)) continue;
    s += v * v;
    ++n;
  }
  return n ? std::sqrt(s / static_cast<double>(n)) : kNaN;
}

double Min(const std::vector<double>& x) {
  double m = kNaN;
  for (double v : x)
    if (!std::isnan(v) && !(v >= m)) m = v;  // the first non-NaN value replaces the NaN seed
  return m;
}

double Max(const std::vector<double>& x) {
  double m = kNaN;
  for (double v : x)
    if (!std::isnan(v) && !(v <= m)) m = v;
  return m;
}

double Quantile(std::vector<double> x, double p) {
  if (!(p >= 0 && p <= 1))
    throw std::invalid_argument("quantile level " + std::to_string(p) + " is outside [0, 1]");
  x = internal::WithoutNaN(std::move(x));
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  return internal::QuantileOfSorted(x, p);
}

double Median(std::vector<double> x) { return Quantile(std::move(x), 0.5); }

double Pearson(const std::vector<double>& x0, const std::vector<double>& y0) {
  std::vector<double> x, y;
  PairsWithoutNaN(x0, y0, &x, &y, "Pearson correlation");
  const size_t n = x.size();
  if (n < 2) return kNaN;
  for (size_t i = 0; i < n; ++i)
    if (std::isinf(x[i]) || std::isinf(y[i])) return kNaN;
  const double mx = Mean(x), my = Mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return kNaN;  // a constant series
  return sxy / std::sqrt(sxx * syy);
}

std::vector<double> Ranks(const std::vector<double>& x) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isnan(x[i])) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size(), kNaN);
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1;  // mean of ranks i+1 … j+1
    for (size_t k = i; k <= j; ++k) r[idx[k]] = avg;
    i = j + 1;
  }
  return r;
}

double Spearman(const std::vector<double>& x0, const std::vector<double>& y0) {
  std::vector<double> x, y;
  PairsWithoutNaN(x0, y0, &x, &y, "Spearman correlation");
  return Pearson(Ranks(x), Ranks(y));
}

std::vector<size_t> LocalMaxima(const std::vector<double>& x) {
  std::vector<size_t> m;
  // A comparison with NaN is false: a NaN is never a maximum and never a lower neighbour.
  for (size_t i = 1; i + 1 < x.size(); ++i)
    if (x[i - 1] < x[i] && x[i] >= x[i + 1]) m.push_back(i);
  return m;
}

}  // namespace cmglab::stats
