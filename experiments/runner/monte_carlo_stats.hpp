// Random streams and statistics of the Monte Carlo suite: SplitMix64 streams derived from
// (seed, purpose, index), quantiles, percentile-bootstrap intervals, the paired Wilcoxon
// signed-rank test and the Holm correction. Platform-independent by construction.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cmglab::mc {

// SplitMix64 (Steele, Lea & Flood 2014, with Vigna's constants): a 64-bit state advanced by the
// golden-ratio increment and put through a bijective mixer. Fully specified here — no
// implementation-defined std:: distributions — so streams are identical on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t state) : state_(state) {}
  uint64_t Next();
  double Uniform();                      // [0, 1), 53 random bits
  double Uniform(double lo, double hi);  // lo + (hi − lo)·Uniform()
  uint64_t Below(uint64_t n);            // [0, n) by multiply-high (bias < n/2⁶⁴)

 private:
  uint64_t state_;
};

// The SplitMix64 finaliser on its own: a bijection of 64-bit words.
uint64_t Mix64(uint64_t x);
// Purposes of the independent streams of one master seed.
enum class Stream : uint64_t { kStart = 1, kTorque = 2, kBootstrap = 3 };
// Seed of stream (purpose, index) of master seed `seed`: Mix64(Mix64(Mix64(seed) ^ purpose) ^
// index).
uint64_t StreamSeed(uint64_t seed, Stream purpose, uint64_t index);

// Sample quantile with linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R and NumPy): h = (n − 1)p, x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋)). NaNs are
// dropped; an empty input gives NaN.
// Mean of the entries (NaN for an empty vector).
double MeanOf(const std::vector<double>& x);
double Quantile(std::vector<double> x, double p);
double Median(std::vector<double> x);  // Quantile(x, 0.5)

struct Interval {
  double lo = 0, hi = 0;
};
enum class Statistic { kMedian, kMean };

// Percentile bootstrap interval of `statistic` at level `confidence` (e.g. 0.95): B resamples of
// size n with replacement; resample b draws its indices from StreamSeed(seed, kBootstrap, b), so
// samples of the same size share resamples (a paired bootstrap across cases). The interval is the
// type-7 (1 − confidence)/2 and (1 + confidence)/2 quantiles of the B statistics. NaNs are dropped
// first; an empty input gives [NaN, NaN].
Interval BootstrapInterval(const std::vector<double>& x, Statistic statistic, int resamples,
                           double confidence, uint64_t seed);

// Wilcoxon signed-rank test of paired samples x, y (same length), two-sided, normal
// approximation with tie correction and no continuity correction (as scipy.stats.wilcoxon with
// zero_method="wilcox", correction=False, method="approx"):
//   d_i = x_i − y_i; pairs with d_i = 0 (or a NaN) are dropped, n pairs remain;
//   ranks of |d_i| (average ranks for ties); W+ = Σ_{d_i>0} rank_i;
//   E = n(n+1)/4, Var = n(n+1)(2n+1)/24 − Σ_ties (t³ − t)/48, z = (W+ − E)/√Var,
//   p = 2(1 − Φ(|z|)) = erfc(|z|/√2). With n = 0: z = 0, p = 1.
// z < 0 means x tends to be smaller than y.
struct WilcoxonResult {
  long n = 0;         // pairs with d ≠ 0
  long zeros = 0;     // pairs with d = 0 (dropped)
  long positive = 0;  // d > 0 (x larger)
  long negative = 0;  // d < 0 (x smaller)
  double w_plus = 0, w_minus = 0;
  double z = 0, p = 1;
};
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

// Holm–Bonferroni step-down adjusted p-values (same order as the input): with p sorted ascending
// p_(1) ≤ … ≤ p_(K), p̃_(i) = min(1, max_{j≤i} (K − j + 1) p_(j)). Reject H_i when p̃_i < α; this
// controls the family-wise error rate at α.
std::vector<double> HolmAdjust(const std::vector<double>& p);

}  // namespace cmglab::mc
