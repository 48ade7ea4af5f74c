// Shared intermediates of the index implementations (not part of the public API).
#pragma once

#include "cmglab/indices/index.hpp"
#include "cmglab/indices/limiter.hpp"

namespace cmglab::internal {

// det A, adj A (cofactors), det_tol and det_floored = max(det, det_tol).
template <int N>
void ComputeDeterminantData(IndexWorkspace<N>* ws);

// FtAdjH = Fᵀ Â H and, for Order::kHessian, FtAdjF = Fᵀ Â F and HtAdjH = Hᵀ Â H (needs
// ComputeDeterminantData first). Fixed N = 4: one vectorised pass with the same bits as the
// general path's Eigen products (which also fill the scratch adjH, adjF; N = 4 leaves them).
template <int N>
void ComputeAdjugateProducts(IndexWorkspace<N>* ws, Order order);

namespace simd_detail {
// The two variants of the N = 4 kernels (for tests). ComputeAdjugateProducts<4>: from Â (3×3) and
// F, H (3×4), all column-major, FtAdjH and, with `hessian`, FtAdjF and HtAdjH (4×4). The AVX2 one
// may only be called when sincos_detail::HasAvx2().
void AdjugateProducts4Baseline(const double* adj, const double* F, const double* H, bool hessian,
                               double* FtAdjH, double* FtAdjF, double* HtAdjH);
void AdjugateProducts4Avx2(const double* adj, const double* F, const double* H, bool hessian,
                           double* FtAdjH, double* FtAdjF, double* HtAdjH);
// Xᵀ M (3×4) for the eigenvectors X (3×3) and M = F or H, and the squared norms of its rows if
// squared_norms is not null (ComputeSigmaData for N = 4).
void TransposeTimes4Baseline(const double* X, const double* M, double* XtM, double* squared_norms);
void TransposeTimes4Avx2(const double* X, const double* M, double* XtM, double* squared_norms);
// V3's gradient and, with `hessian`, Hessian (v3_log_det.cpp) for N = 4 from Â, F, H, d = max(det,
// 0) and the divisor denom.
void LogDetDerivatives4Baseline(const double* adj, const double* F, const double* H, double d,
                                double denom, bool hessian, double* gradient, double* hess);
void LogDetDerivatives4Avx2(const double* adj, const double* F, const double* H, double d,
                            double denom, bool hessian, double* gradient, double* hess);
}  // namespace simd_detail

// Eigen-decomposition of A, σ_k, and, as `order` asks, ∂σ_k and ∂²σ_k for k = 1, 3 with the
// group-mean rule at repeated singular values (docs/derivatives.md#repeated-singular-values), in
// the given Hessian mode.
template <int N>
void ComputeSigmaData(IndexWorkspace<N>* ws, Order order, HessianMode mode);

// One function per index, in lib/src/indices/v*.cpp, of type IndexEvalFn<N> (index.hpp). Each
// fills value (and derivatives as `order` asks) from the intermediates above, and applies the
// limiter of `options`. Declared by its row in registry.cpp (CMGLAB_DECLARE_INDEX), defined and
// instantiated in its own file (CMGLAB_INSTANTIATE_INDEX).
#define CMGLAB_DECLARE_INDEX(fn)                                                               \
  template <int N>                                                                             \
  void fn(IndexWorkspace<N>&, Order, const IndexOptions&, IndexResult<N>*);                    \
  extern template void fn<4>(IndexWorkspace<4>&, Order, const IndexOptions&, IndexResult<4>*); \
  extern template void fn<kDynamic>(IndexWorkspace<kDynamic>&, Order, const IndexOptions&,     \
                                    IndexResult<kDynamic>*);

#define CMGLAB_INSTANTIATE_INDEX(fn)                                                    \
  template void fn<4>(IndexWorkspace<4>&, Order, const IndexOptions&, IndexResult<4>*); \
  template void fn<kDynamic>(IndexWorkspace<kDynamic>&, Order, const IndexOptions&,     \
                             IndexResult<kDynamic>*);

// Applies the generic limiter of eq. (22) with J = out->limiter_quantity.
template <int N>
void LimitGeneric(const IndexOptions& options, Order order, IndexResult<N>* out) {
  out->epsilon = LimiterEpsilon(out->limiter_quantity, options.limiter_threshold);
  if (order == Order::kValue) return;
  ApplyLimiter<N>(out->epsilon, &out->gradient, order == Order::kHessian ? &out->hessian : nullptr);
}

}  // namespace cmglab::internal
