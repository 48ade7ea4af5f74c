// The gradient limiter of paper eq. (22): use ε V,i and ε² V,ij with
//   ε = 1 if J ≥ Th,  ε = J/Th if J < Th,
// J = σ3 for σ-based indices, J = det(FFᵀ) for determinant-based ones.
//
// EvaluateIndex applies it when IndexOptions::limiter_threshold > 0 (for V3 in the adjugate form,
// finite at det = 0); these helpers are the rule itself, for callers with their own derivatives.
#pragma once

#include <algorithm>

#include "cmglab/types.hpp"

namespace cmglab {

// ε of eq. (22); threshold ≤ 0 means "no limiter" (ε = 1). J below 0 (rounding) counts as 0.
inline double LimiterEpsilon(double J, double threshold) {
  if (!(threshold > 0) || J >= threshold) return 1.0;
  return std::max(J, 0.0) / threshold;
}

// Scales a gradient by ε and a Hessian by ε² (either may be null).
template <int N>
void ApplyLimiter(double epsilon, VecN<N>* gradient, MatN<N>* hessian) {
  if (epsilon == 1.0) return;
  if (gradient) *gradient *= epsilon;
  if (hessian) *hessian *= epsilon * epsilon;
}

}  // namespace cmglab
