// Small statistics used by the experiment summaries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cmglab::stats {

double Mean(const std::vector<double>& x);
double Rms(const std::vector<double>& x);
double Max(const std::vector<double>& x);
double Min(const std::vector<double>& x);
double Median(std::vector<double> x);
// Pearson correlation; NaN-free: returns 0 if either series is constant.
double Pearson(const std::vector<double>& x, const std::vector<double>& y);
// Spearman rank correlation (average ranks for ties).
double Spearman(const std::vector<double>& x, const std::vector<double>& y);
std::vector<double> Ranks(const std::vector<double>& x);
// Indices of strict local maxima x[i-1] < x[i] >= x[i+1].
std::vector<std::size_t> LocalMaxima(const std::vector<double>& x);
// Fraction of entries > threshold.
double FractionAbove(const std::vector<double>& x, double threshold);

}  // namespace cmglab::stats
