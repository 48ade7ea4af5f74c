// Experiment "monte_carlo": every case of the file on M random starts × random torque profiles,
// each run as in paper §4.2 (explicit Euler, eq. 24), with per-case distributions, bootstrap
// confidence intervals and paired significance tests between cases.
//
//   cmglab sweep experiments/monte_carlo.toml --out results --threads 2
//   cmglab sweep experiments/monte_carlo.toml --out parts --shard 1/3   # … 2/3, 3/3 elsewhere
//   cmglab merge parts/monte_carlo_shard_*_of_3 --out results
//
// Reproducibility contract: run r draws its start and its torque profile from its own SplitMix64
// streams, derived from (seed, r) only; results go to a preallocated (case, run) array and every
// statistic is computed afterwards, in a fixed order, from the numbers runs.csv holds (parsed back
// from their shortest round-trip text). So DIR/monte_carlo/ is byte for byte the same for any
// thread count, and the same whether it was written by one process or merged from shards.
// Run r belongs to shard (r mod n) + 1 of n.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace cmglab::mc {

// SplitMix64 (Steele, Lea & Flood 2014, with Vigna's constants): a 64-bit state advanced by the
// golden-ratio increment and put through a bijective mixer. Fully specified here — no
// implementation-defined std:: distributions — so streams are identical on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t state) : state_(state) {}
  uint64_t Next();
  double Uniform();                       // [0, 1), 53 random bits
  double Uniform(double lo, double hi);   // lo + (hi − lo)·Uniform()
  uint64_t Below(uint64_t n);             // [0, n) by multiply-high (bias < n/2⁶⁴)

 private:
  uint64_t state_;
};

// The SplitMix64 finaliser on its own: a bijection of 64-bit words.
uint64_t Mix64(uint64_t x);
// Purposes of the independent streams of one master seed.
enum class Stream : uint64_t { kStart = 1, kTorque = 2, kBootstrap = 3 };
// Seed of stream (purpose, index) of master seed `seed`: Mix64(Mix64(Mix64(seed) ^ purpose) ^ index).
uint64_t StreamSeed(uint64_t seed, Stream purpose, uint64_t index);

// Sample quantile with linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R and NumPy): h = (n − 1)p, x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋)). NaNs are dropped;
// an empty input gives NaN.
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
  long n = 0;          // pairs with d ≠ 0
  long zeros = 0;      // pairs with d = 0 (dropped)
  long positive = 0;   // d > 0 (x larger)
  long negative = 0;   // d < 0 (x smaller)
  double w_plus = 0, w_minus = 0;
  double z = 0, p = 1;
};
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

// Holm–Bonferroni step-down adjusted p-values (same order as the input): with p sorted ascending
// p_(1) ≤ … ≤ p_(K), p̃_(i) = min(1, max_{j≤i} (K − j + 1) p_(j)). Reject H_i when p̃_i < α; this
// controls the family-wise error rate at α.
std::vector<double> HolmAdjust(const std::vector<double>& p);

// "i/n" with 1 ≤ i ≤ n (1-based). Throws std::invalid_argument naming the text otherwise.
struct ShardSpec {
  int index = 1, count = 1;
};
ShardSpec ParseShardSpec(const std::string& text);
inline bool InShard(long run, const ShardSpec& s) { return run % s.count + 1 == s.index; }

struct SweepOptions {
  int threads = 0;                 // worker threads; 0 = std::thread::hardware_concurrency()
  std::optional<ShardSpec> shard;  // only this shard's runs → DIR/monte_carlo_shard_<i>_of_<n>/
};

// Runs FILE (experiment = "monte_carlo"). Without a shard, writes DIR/monte_carlo/ with runs.csv,
// summary.csv, summary.md, pairwise.csv and monte_carlo.png (if ctx.plots and matplotlib); with a
// shard, writes DIR/monte_carlo_shard_<i>_of_<n>/ with runs.csv (its runs only), experiment.toml
// (a byte copy of FILE) and shard.toml (i, n, quick). ConfigError for bad input.
ExperimentReport RunMonteCarloSweep(const std::string& file, const ExperimentContext& ctx,
                                    const SweepOptions& options);

// Merges shard directories into DIR/monte_carlo/ (ctx.out_dir), byte for byte what one process
// writes. Throws std::invalid_argument if the shards come from different experiment files, shard
// counts or --quick settings, if a shard is missing or given twice, or if a runs.csv does not
// hold exactly its shard's runs; ConfigError if the embedded experiment file is bad.
ExperimentReport MergeMonteCarloShards(const std::vector<std::filesystem::path>& shard_dirs,
                                       const ExperimentContext& ctx);

}  // namespace cmglab::mc
