// Paired-run statistics (cmglab/stats/paired.hpp).
#include "cmglab/stats/paired.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cmglab/stats/descriptive.hpp"
#include "cmglab/stats/random.hpp"
#include "stats_internal.hpp"

namespace cmglab::stats {

namespace {

// Type-7 median of a non-empty NaN-free buffer (reorders it); the same arithmetic as Quantile.
double MedianInPlace(std::vector<double>* x) {
  const size_t n = x->size(), k = (n - 1) / 2;
  std::nth_element(x->begin(), x->begin() + k, x->end());
  const double a = (*x)[k];
  if (n % 2) return a;
  return internal::Lerp(a, *std::min_element(x->begin() + k + 1, x->end()), 0.5);
}
}  // namespace

Interval BootstrapInterval(const std::vector<double>& x0, Statistic statistic, int resamples,
                           double confidence, uint64_t seed) {
  if (resamples < 1) throw std::invalid_argument("bootstrap: need at least one resample");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("bootstrap: confidence must be in (0, 1)");
  const std::vector<double> x = internal::WithoutNaN(x0);
  if (x.empty()) return {kNaN, kNaN};
  const size_t n = x.size();
  std::vector<double> boot(resamples), buf(n);
  for (int b = 0; b < resamples; ++b) {
    SplitMix64 rng(StreamSeed(seed, Stream::kBootstrap, static_cast<uint64_t>(b)));
    for (size_t i = 0; i < n; ++i) buf[i] = x[rng.Below(n)];
    boot[b] = statistic == Statistic::kMedian ? MedianInPlace(&buf) : Mean(buf);
  }
  const double tail = (1 - confidence) / 2;
  return {Quantile(boot, tail), Quantile(boot, 1 - tail)};
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("Wilcoxon signed-rank test: paired samples of sizes " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()));
  WilcoxonResult r;
  std::vector<double> d, absd;
  for (size_t i = 0; i < x.size(); ++i) {
    const double di = x[i] - y[i];
    if (std::isnan(di)) continue;  // a NaN, or ∞ − ∞
    if (di == 0) {
      ++r.zeros;
      continue;
    }
    d.push_back(di);
    absd.push_back(std::abs(di));
  }
  r.n = static_cast<long>(d.size());
  if (r.n == 0) return r;
  const std::vector<double> rank = Ranks(absd);  // average ranks for ties
  for (size_t i = 0; i < d.size(); ++i) {
    if (d[i] > 0) {
      r.w_plus += rank[i];
      ++r.positive;
    } else {
      r.w_minus += rank[i];
      ++r.negative;
    }
  }
  std::sort(absd.begin(), absd.end());
  double ties = 0;  // Σ (t³ − t) over groups of equal |d|
  for (size_t i = 0; i < absd.size();) {
    size_t j = i;
    while (j < absd.size() && absd[j] == absd[i]) ++j;
    const double t = static_cast<double>(j - i);
    ties += t * t * t - t;
    i = j;
  }
  const double n = static_cast<double>(r.n);
  const double mean = n * (n + 1) / 4;
  const double var = n * (n + 1) * (2 * n + 1) / 24 - ties / 48;
  r.z = (r.w_plus - mean) / std::sqrt(var);
  r.p = std::erfc(std::abs(r.z) / std::numbers::sqrt2);
  return r;
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  std::vector<size_t> order;
  for (size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i])) continue;
    if (!(p[i] >= 0 && p[i] <= 1))
      throw std::invalid_argument("Holm correction: p-value " + std::to_string(p[i]) + " (entry " +
                                  std::to_string(i) + ") is outside [0, 1]");
    order.push_back(i);
  }
  const size_t k = order.size();
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size(), kNaN);
  double running = 0;
  for (size_t i = 0; i < k; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(k - i) * p[order[i]]));
    adjusted[order[i]] = running;
  }
  return adjusted;
}

}  // namespace cmglab::stats
