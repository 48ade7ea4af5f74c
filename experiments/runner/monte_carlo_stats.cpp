#include "monte_carlo_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "stats.hpp"

namespace cmglab::mc {

// ---------------------------------------------------------------------------------------------
// Random streams

uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t SplitMix64::Next() { return Mix64(state_ += 0x9e3779b97f4a7c15ULL); }
double SplitMix64::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
double SplitMix64::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
uint64_t SplitMix64::Below(uint64_t n) {
  return static_cast<uint64_t>((static_cast<unsigned __int128>(Next()) * n) >> 64);
}

uint64_t StreamSeed(uint64_t seed, Stream purpose, uint64_t index) {
  return Mix64(Mix64(Mix64(seed) ^ static_cast<uint64_t>(purpose)) ^ index);
}

// ---------------------------------------------------------------------------------------------
// Statistics

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a + f(b − a), exact at f = 0 and for a = b (also when both are ±∞).
double Lerp(double a, double b, double f) { return (f == 0 || a == b) ? a : a + f * (b - a); }

std::vector<double> WithoutNaN(std::vector<double> x) {
  std::erase_if(x, [](double v) { return std::isnan(v); });
  return x;
}

// Type-7 median of a non-empty NaN-free buffer (reorders it); the same arithmetic as Quantile.
double MedianInPlace(std::vector<double>* x) {
  const size_t n = x->size(), k = (n - 1) / 2;
  std::nth_element(x->begin(), x->begin() + k, x->end());
  const double a = (*x)[k];
  if (n % 2) return a;
  return Lerp(a, *std::min_element(x->begin() + k + 1, x->end()), 0.5);
}

}  // namespace

double MeanOf(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double Quantile(std::vector<double> x, double p) {
  x = WithoutNaN(std::move(x));
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  return Lerp(x[lo], x[hi], h - static_cast<double>(lo));
}

double Median(std::vector<double> x) { return Quantile(std::move(x), 0.5); }

Interval BootstrapInterval(const std::vector<double>& x0, Statistic statistic, int resamples,
                           double confidence, uint64_t seed) {
  if (resamples < 1) throw std::invalid_argument("bootstrap: need at least one resample");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("bootstrap: confidence must be in (0, 1)");
  const std::vector<double> x = WithoutNaN(x0);
  if (x.empty()) return {kNaN, kNaN};
  const size_t n = x.size();
  std::vector<double> boot(resamples), buf(n);
  for (int b = 0; b < resamples; ++b) {
    SplitMix64 rng(StreamSeed(seed, Stream::kBootstrap, static_cast<uint64_t>(b)));
    for (size_t i = 0; i < n; ++i) buf[i] = x[rng.Below(n)];
    boot[b] = statistic == Statistic::kMedian ? MedianInPlace(&buf) : MeanOf(buf);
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
  const std::vector<double> rank = stats::Ranks(absd);  // average ranks for ties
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
  const size_t k = p.size();
  std::vector<size_t> order(k);
  for (size_t i = 0; i < k; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(k);
  double running = 0;
  for (size_t i = 0; i < k; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(k - i) * p[order[i]]));
    adjusted[order[i]] = running;
  }
  return adjusted;
}

}  // namespace cmglab::mc
