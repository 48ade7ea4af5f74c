// The statistics module (cmglab/stats/): descriptive statistics, ranks, local maxima, the
// bootstrap, the Wilcoxon signed-rank test and the Holm correction, against values worked out by
// hand (the arithmetic is in the comments), and the one NaN / empty-input policy of
// descriptive.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cmglab/stats/descriptive.hpp"
#include "cmglab/stats/paired.hpp"
#include "cmglab/stats/random.hpp"

namespace cmglab::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Location and spread

TEST(StatsQuantile, Type7) {
  // x = 1, 2, 3, 4: h = 3p; p = 0.25 → h = 0.75, x_(0) + 0.75 (x_(1) − x_(0)) = 1.75.
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.25), 1.75);
  // p = 0.5: h = 1.5 → 2 + 0.5 (3 − 2) = 2.5.
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  // n = 3, p = 0.5: h = 1 → the middle value 3.
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 1), 4.0);
  // p = 0.9 of 10, 20, 30: h = 1.8 → 20 + 0.8 (30 − 20) = 28.
  EXPECT_DOUBLE_EQ(Quantile({30, 10, 20}, 0.9), 28.0);
}

TEST(StatsQuantile, InfinitiesAreOrderedValues) {
  // 1, +∞: h = 0.5 → 1 + 0.5 (∞ − 1) = ∞; equal infinite neighbours give ∞, not ∞ − ∞ = NaN.
  EXPECT_EQ(Median({kInf, 1}), kInf);
  EXPECT_EQ(Median({kInf, kInf}), kInf);
  EXPECT_EQ(Quantile({-kInf, 0, 5}, 0), -kInf);
  EXPECT_EQ(Quantile({-kInf, 0, 5}, 0.5), 0.0);
}

TEST(StatsQuantile, BadLevelThrows) {
  EXPECT_THROW(Quantile({1, 2}, 1.5), std::invalid_argument);
  EXPECT_THROW(Quantile({1, 2}, -0.1), std::invalid_argument);
  EXPECT_THROW(Quantile({1, 2}, kNaN), std::invalid_argument);
}

TEST(StatsDescriptive, MeanRmsMinMax) {
  // Mean of 1, 2, 6 = 9/3 = 3; RMS of 3, 4 = √((9 + 16)/2) = √12.5.
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6}), 3.0);
  EXPECT_DOUBLE_EQ(Rms({3, 4}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(Rms({-3, 4}), std::sqrt(12.5));
  EXPECT_EQ(Min({2, -1, 7}), -1.0);
  EXPECT_EQ(Max({2, -1, 7}), 7.0);
  // IEEE arithmetic on infinities (policy rule 3).
  EXPECT_EQ(Mean({1, kInf}), kInf);
  EXPECT_TRUE(std::isnan(Mean({kInf, -kInf})));
  EXPECT_EQ(Max({1, kInf}), kInf);
  EXPECT_EQ(Min({1, -kInf}), -kInf);
}

// Policy rules 1 and 2: NaN is dropped; nothing left is NaN (not 0).
TEST(StatsPolicy, NaNIsDroppedAndEmptyIsNaN) {
  EXPECT_DOUBLE_EQ(Mean({1, kNaN, 2}), 1.5);
  EXPECT_DOUBLE_EQ(Rms({3, kNaN, 4}), std::sqrt(12.5));
  EXPECT_EQ(Min({kNaN, 4, -2}), -2.0);  // a leading NaN does not stick
  EXPECT_EQ(Max({kNaN, 4, -2}), 4.0);
  EXPECT_EQ(Max({4, kNaN, 9}), 9.0);
  // Median of {3, 1} (the NaN dropped): h = 0.5 → 1 + 0.5 (3 − 1) = 2.
  EXPECT_DOUBLE_EQ(Median({kNaN, 3, 1}), 2.0);
  EXPECT_DOUBLE_EQ(Quantile({kNaN, 4, kNaN, 1, 3, 2}, 0.25), 1.75);
  for (const std::vector<double>& empty :
       {std::vector<double>{}, std::vector<double>{kNaN, kNaN}}) {
    EXPECT_TRUE(std::isnan(Mean(empty)));
    EXPECT_TRUE(std::isnan(Rms(empty)));
    EXPECT_TRUE(std::isnan(Min(empty)));
    EXPECT_TRUE(std::isnan(Max(empty)));
    EXPECT_TRUE(std::isnan(Median(empty)));
    EXPECT_TRUE(std::isnan(Quantile(empty, 0.9)));
  }
}

// ---------------------------------------------------------------------------------------------
// Correlation, ranks, local maxima

TEST(StatsCorrelation, PearsonByHand) {
  // x = 1..5, y = 2, 4, 5, 4, 5: x̄ = 3, ȳ = 4; x − x̄ = −2, −1, 0, 1, 2; y − ȳ = −2, 0, 1, 0, 1.
  // Σ(x−x̄)(y−ȳ) = 4 + 0 + 0 + 0 + 2 = 6, Σ(x−x̄)² = 10, Σ(y−ȳ)² = 4 + 0 + 1 + 0 + 1 = 6;
  // r = 6/√60 = 0.7745966692414834.
  EXPECT_NEAR(Pearson({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}), 0.7745966692414834, 1e-15);
  // Exact linear relations: ±1.
  EXPECT_NEAR(Pearson({1, 2, 3}, {5, 7, 9}), 1.0, 1e-15);
  EXPECT_NEAR(Pearson({1, 2, 3}, {9, 7, 5}), -1.0, 1e-15);
}

TEST(StatsCorrelation, SpearmanByHand) {
  // x = 10, 20, 30, 40 → ranks 1, 2, 3, 4; y = 1, 3, 2, 4 → ranks 1, 3, 2, 4. Rank deviations from
  // 2.5: −1.5, −0.5, 0.5, 1.5 and −1.5, 0.5, −0.5, 1.5; Σ products = 2.25 − 0.25 − 0.25 + 2.25 = 4,
  // Σ squares = 5 each: ρ = 4/5 = 0.8 (= 1 − 6Σd²/(n(n² − 1)) = 1 − 6·2/60).
  EXPECT_NEAR(Spearman({10, 20, 30, 40}, {1, 3, 2, 4}), 0.8, 1e-15);
  // Ties: x = 1, 2, 2, 3 → ranks 1, 2.5, 2.5, 4; y = 1, 2, 3, 4. Deviations −1.5, 0, 0, 1.5 and
  // −1.5, −0.5, 0.5, 1.5: Σ products = 4.5, Σ squares 4.5 and 5: ρ = 4.5/√22.5 =
  // 0.9486832980505138.
  EXPECT_NEAR(Spearman({1, 2, 2, 3}, {1, 2, 3, 4}), 0.9486832980505138, 1e-15);
  // Any increasing map of x has ρ = 1 exactly (identical rank vectors), though Pearson < 1.
  const std::vector<double> x = {0.5, 1, 2, 3, 4};
  std::vector<double> y;
  for (double v : x) y.push_back(std::exp(3 * v));
  EXPECT_EQ(Spearman(x, y), 1.0);
  EXPECT_LT(Pearson(x, y), 0.95);
}

TEST(StatsCorrelation, PolicyForUndefinedAndNaN) {
  // Undefined: fewer than two pairs, a constant series, an infinite value (rule 2).
  EXPECT_TRUE(std::isnan(Pearson({}, {})));
  EXPECT_TRUE(std::isnan(Pearson({1}, {2})));
  EXPECT_TRUE(std::isnan(Pearson({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(Pearson({1, 2, 3}, {1, kInf, 3})));
  EXPECT_TRUE(std::isnan(Spearman({1, 1, 1}, {1, 2, 3})));
  // Spearman ranks infinities like any value: x = 1, ∞, 3 has ranks 1, 3, 2, y = 1, 2, 3 ranks
  // 1, 2, 3; deviations from 2: −1, 1, 0 and −1, 0, 1; Σ products = 1, Σ squares 2 and 2: ρ = 0.5.
  EXPECT_NEAR(Spearman({1, kInf, 3}, {1, 2, 3}), 0.5, 1e-15);
  // A pair with a NaN member is dropped (rule 1): x = 1, 2, 3 and y = 2, 4, 7 remain; x̄ = 2,
  // ȳ = 13/3; Σ products = (−1)(−7/3) + 0 + 1·(8/3) = 5, Σ(x−x̄)² = 2,
  // Σ(y−ȳ)² = (49 + 1 + 64)/9 = 114/9; r = 5/√(228/9) = 15/√228 = 0.9933992677987828.
  EXPECT_NEAR(Pearson({1, 2, kNaN, 3}, {2, 4, 100, 7}), 0.9933992677987828, 1e-15);
  EXPECT_NEAR(Pearson({1, 2, 5, 3}, {2, 4, kNaN, 7}), 0.9933992677987828, 1e-15);
  EXPECT_NEAR(Spearman({1, 2, kNaN, 3}, {2, 4, 100, 7}), 1.0, 1e-15);
  // Unequal lengths are a usage error (rule 5).
  EXPECT_THROW(Pearson({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(Spearman({1, 2}, {1, 2, 3}), std::invalid_argument);
}

TEST(StatsRanks, AverageRanksForTies) {
  EXPECT_EQ(Ranks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  // 3, 1, 3, 3, 2: 1 → rank 1, 2 → rank 2, the three 3s share ranks 3, 4, 5 → 4.
  EXPECT_EQ(Ranks({3, 1, 3, 3, 2}), (std::vector<double>{4, 1, 4, 4, 2}));
  EXPECT_EQ(Ranks({-kInf, kInf, 0}), (std::vector<double>{1, 3, 2}));
  EXPECT_TRUE(Ranks({}).empty());
  // A NaN keeps its position with rank NaN; the others are ranked among themselves (rule 4).
  const std::vector<double> r = Ranks({2, kNaN, 1, 2});
  EXPECT_EQ(r[0], 2.5);
  EXPECT_TRUE(std::isnan(r[1]));
  EXPECT_EQ(r[2], 1.0);
  EXPECT_EQ(r[3], 2.5);
}

TEST(StatsLocalMaxima, InteriorPeaksAndPlateaus) {
  // 0 1 0 2 2 1 3: i = 1 (0 < 1 ≥ 0) and i = 3 (0 < 2 ≥ 2, a plateau's first point); i = 4 is
  // not (2 < 2 fails), and the last point is not interior.
  EXPECT_EQ(LocalMaxima({0, 1, 0, 2, 2, 1, 3}), (std::vector<size_t>{1, 3}));
  EXPECT_EQ(LocalMaxima({0, kInf, 1}), (std::vector<size_t>{1}));
  EXPECT_TRUE(LocalMaxima({1, 2}).empty());
  EXPECT_TRUE(LocalMaxima({}).empty());
  // A NaN is never a maximum, nor a lower neighbour (rule 4): 1 (next to NaN) and 2 (after it)
  // are not reported; 5 in 0, 5, 4 is.
  EXPECT_EQ(LocalMaxima({0, 1, kNaN, 2, 0, 5, 4}), (std::vector<size_t>{5}));
}

// ---------------------------------------------------------------------------------------------
// Bootstrap

std::vector<double> Skewed(int n, uint64_t seed) {
  SplitMix64 g(seed);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(std::exp(3 * g.Uniform()));  // log-uniform
  return x;
}

TEST(StatsBootstrap, IntervalContainsTheMedianAndIsDeterministic) {
  for (int n : {1, 2, 7, 50, 301}) {
    const std::vector<double> x = Skewed(n, 100 + n);
    const double med = Median(x);
    const Interval a = BootstrapInterval(x, Statistic::kMedian, 1000, 0.95, 42);
    EXPECT_LE(a.lo, med) << "n = " << n;
    EXPECT_GE(a.hi, med) << "n = " << n;
    const Interval b = BootstrapInterval(x, Statistic::kMedian, 1000, 0.95, 42);
    EXPECT_EQ(a.lo, b.lo) << "same seed, same interval (n = " << n << ")";
    EXPECT_EQ(a.hi, b.hi) << "same seed, same interval (n = " << n << ")";
    if (n >= 50) {
      EXPECT_LT(a.lo, a.hi) << "n = " << n;
      const Interval c = BootstrapInterval(x, Statistic::kMedian, 1000, 0.95, 43);
      EXPECT_TRUE(a.lo != c.lo || a.hi != c.hi) << "another seed, other resamples";
      const Interval narrow = BootstrapInterval(x, Statistic::kMedian, 1000, 0.5, 42);
      EXPECT_GE(narrow.lo, a.lo);
      EXPECT_LE(narrow.hi, a.hi);
    }
  }
  // Constant data: every resample has the same median.
  const Interval k = BootstrapInterval({2, 2, 2, 2}, Statistic::kMedian, 200, 0.95, 1);
  EXPECT_EQ(k.lo, 2.0);
  EXPECT_EQ(k.hi, 2.0);
}

TEST(StatsBootstrap, IntervalOfAFraction) {
  // 30 of 100 runs exceed: the mean's CI must contain 0.3 and be about ±1.96·√(0.3·0.7/100)
  // = ±0.09 wide.
  std::vector<double> x(100, 0.0);
  for (int i = 0; i < 30; ++i) x[3 * i] = 1;
  const Interval ci = BootstrapInterval(x, Statistic::kMean, 2000, 0.95, 5);
  EXPECT_LE(ci.lo, 0.3);
  EXPECT_GE(ci.hi, 0.3);
  EXPECT_NEAR(ci.lo, 0.21, 0.03);
  EXPECT_NEAR(ci.hi, 0.39, 0.03);
}

TEST(StatsBootstrap, NaNAndEmptyInput) {
  // NaNs are dropped before resampling: the same resamples as the NaN-free data.
  const std::vector<double> x = Skewed(20, 9);
  std::vector<double> with_nan = x;
  with_nan.insert(with_nan.begin() + 5, kNaN);
  with_nan.push_back(kNaN);
  const Interval a = BootstrapInterval(x, Statistic::kMedian, 300, 0.9, 3);
  const Interval b = BootstrapInterval(with_nan, Statistic::kMedian, 300, 0.9, 3);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  for (const std::vector<double>& empty : {std::vector<double>{}, std::vector<double>{kNaN}}) {
    const Interval e = BootstrapInterval(empty, Statistic::kMean, 10, 0.95, 1);
    EXPECT_TRUE(std::isnan(e.lo) && std::isnan(e.hi));
  }
  EXPECT_THROW(BootstrapInterval(x, Statistic::kMean, 0, 0.95, 1), std::invalid_argument);
  EXPECT_THROW(BootstrapInterval(x, Statistic::kMean, 10, 1.0, 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Wilcoxon signed-rank test (values cross-checked with scipy.stats.wilcoxon(x, y,
// zero_method="wilcox", correction=False, method="approx")).

// Every field of r against the values worked out by hand, {n, zeros, positive, negative, w_plus,
// w_minus, z, p}: counts and rank sums exactly, z and p to 1e-12.
void ExpectWilcoxon(const WilcoxonResult& r, const WilcoxonResult& hand) {
  EXPECT_EQ(r.n, hand.n);
  EXPECT_EQ(r.zeros, hand.zeros);
  EXPECT_EQ(r.positive, hand.positive);
  EXPECT_EQ(r.negative, hand.negative);
  EXPECT_DOUBLE_EQ(r.w_plus, hand.w_plus);
  EXPECT_DOUBLE_EQ(r.w_minus, hand.w_minus);
  EXPECT_NEAR(r.z, hand.z, 1e-12);
  EXPECT_NEAR(r.p, hand.p, 1e-12);
}

TEST(StatsWilcoxon, AllPositive) {
  // d = 1, 2, 3, 4, 5: ranks 1..5, W+ = 15, n = 5, E = 5·6/4 = 7.5,
  // Var = 5·6·11/24 = 13.75, z = 7.5/√13.75 = 2.0225996, p = erfc(z/√2) = 0.0431144.
  const WilcoxonResult r = WilcoxonSignedRank({1, 2, 3, 4, 5}, {0, 0, 0, 0, 0});
  ExpectWilcoxon(r, {5, 0, 5, 0, 15, 0, 7.5 / std::sqrt(13.75), 0.043114446783075383});
  // Swapping x and y flips the sign of z, not p.
  const WilcoxonResult s = WilcoxonSignedRank({0, 0, 0, 0, 0}, {1, 2, 3, 4, 5});
  EXPECT_NEAR(s.z, -r.z, 1e-12);
  EXPECT_NEAR(s.p, r.p, 1e-12);
  EXPECT_EQ(s.negative, 5);
}

TEST(StatsWilcoxon, TiesAndZeros) {
  // d = +1, −1, +2, +2, 0, −3, +4: the zero is dropped, n = 6; |d| = 1, 1, 2, 2, 3, 4 get ranks
  // 1.5, 1.5, 3.5, 3.5, 5, 6. W+ = 1.5 + 3.5 + 3.5 + 6 = 14.5, W− = 1.5 + 5 = 6.5 (sum 21 = 6·7/2).
  // E = 6·7/4 = 10.5; two tie groups of size 2: Σ(t³ − t) = 12, Var = 6·7·13/24 − 12/48 = 22.5;
  // z = 4/√22.5 = 0.8432740, p = 0.3990752.
  ExpectWilcoxon(WilcoxonSignedRank({1, -1, 2, 2, 0, -3, 4}, {0, 0, 0, 0, 0, 0, 0}),
                 {6, 1, 4, 2, 14.5, 6.5, 4 / std::sqrt(22.5), 0.39907519654823725});
}

TEST(StatsWilcoxon, PairedDifferences) {
  // x = 3, 1, 4, 1, 5; y = 2, 7, 1, 8, 2: d = 1, −6, 3, −7, 3; |d| ranks 1, 4, 2.5, 5, 2.5;
  // W+ = 1 + 2.5 + 2.5 = 6, E = 7.5, Var = 13.75 − (8 − 2)/48 = 13.625,
  // z = −1.5/√13.625 = −0.4063713, p = 0.6844698.
  const WilcoxonResult r = WilcoxonSignedRank({3, 1, 4, 1, 5}, {2, 7, 1, 8, 2});
  EXPECT_DOUBLE_EQ(r.w_plus, 6);
  EXPECT_NEAR(r.z, -1.5 / std::sqrt(13.625), 1e-12);
  EXPECT_NEAR(r.p, 0.6844698210251553, 1e-12);
}

TEST(StatsWilcoxon, NaNPairsAreDropped) {
  // The pairs (NaN, 7) and (∞, ∞) (d = ∞ − ∞ = NaN) are dropped: d = 1..5 remain, as in
  // AllPositive. (∞, 0) is a difference like any other: d = ∞ takes the largest rank.
  const WilcoxonResult r =
      WilcoxonSignedRank({1, 2, kNaN, 3, 4, kInf, 5}, {0, 0, 7, 0, 0, kInf, 0});
  EXPECT_EQ(r.n, 5);
  EXPECT_EQ(r.zeros, 0);
  EXPECT_DOUBLE_EQ(r.w_plus, 15);
  EXPECT_NEAR(r.p, 0.043114446783075383, 1e-12);
  // d = −1, +∞: ranks 1, 2; W+ = 2, E = 1.5, Var = 2·3·5/24 = 1.25, z = 0.5/√1.25.
  const WilcoxonResult s = WilcoxonSignedRank({0, kInf}, {1, 0});
  EXPECT_DOUBLE_EQ(s.w_plus, 2);
  EXPECT_NEAR(s.z, 0.5 / std::sqrt(1.25), 1e-12);
}

TEST(StatsWilcoxon, Degenerate) {
  const WilcoxonResult r = WilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(r.n, 0);
  EXPECT_EQ(r.zeros, 3);
  EXPECT_EQ(r.p, 1.0);
  EXPECT_EQ(r.z, 0.0);
  const WilcoxonResult e = WilcoxonSignedRank({}, {});
  EXPECT_EQ(e.n, 0);
  EXPECT_EQ(e.p, 1.0);
  EXPECT_THROW(WilcoxonSignedRank({1, 2}, {1}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Holm correction

TEST(StatsHolm, ByHand) {
  // Sorted: 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, 0.04·1 = 0.04 → max(0.06, 0.04) = 0.06.
  const std::vector<double> adj = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
  // Capped at 1: 0.5·2 = 1, max(1, 0.9·1) = 1.
  const std::vector<double> big = HolmAdjust({0.5, 0.9});
  EXPECT_DOUBLE_EQ(big[0], 1.0);
  EXPECT_DOUBLE_EQ(big[1], 1.0);
  EXPECT_TRUE(HolmAdjust({}).empty());
}

TEST(StatsHolm, NaNDoesNotCount) {
  // K = 2 (the NaN is not a test): 0.01·2 = 0.02, max(0.02, 0.04·1) = 0.04.
  const std::vector<double> adj = HolmAdjust({0.01, kNaN, 0.04});
  EXPECT_NEAR(adj[0], 0.02, 1e-15);
  EXPECT_TRUE(std::isnan(adj[1]));
  EXPECT_NEAR(adj[2], 0.04, 1e-15);
  EXPECT_THROW(HolmAdjust({0.1, 1.5}), std::invalid_argument);
  EXPECT_THROW(HolmAdjust({-0.1}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Random streams

// Vigna's reference splitmix64.c, state 0: the first outputs.
TEST(StatsRandom, SplitMix64MatchesTheReference) {
  SplitMix64 g(0);
  EXPECT_EQ(g.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(g.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(g.Next(), 0x06c45d188009454fULL);
  SplitMix64 u(1);
  for (int i = 0; i < 1000; ++i) {
    const double x = u.Uniform(-2, 3);
    ASSERT_TRUE(x >= -2 && x < 3) << x;
    ASSERT_LT(u.Below(7), 7u);
  }
  EXPECT_NE(StreamSeed(1, Stream::kStart, 0), StreamSeed(1, Stream::kStart, 1));
  EXPECT_NE(StreamSeed(1, Stream::kStart, 0), StreamSeed(1, Stream::kTorque, 0));
  EXPECT_NE(StreamSeed(1, Stream::kStart, 0), StreamSeed(2, Stream::kStart, 0));
}

}  // namespace
}  // namespace cmglab::stats
