// V3 = −½ ln det A (paper eq. 18), derivatives eq. (20) in the adjugate form of eq. (21).
//
// Eq. (21) as printed drops terms; the correct form (docs/paper.md#eq-21), with Â = adj A:
//   V3,i  = f_iᵀÂh_i / |A|
//   V3,ii = [(f_iᵀÂf_i − |A|)(h_iᵀÂh_i + |A|) + |A|² + (f_iᵀÂh_i)²] / |A|²
//   V3,ij = [(f_iᵀÂf_j)(h_jᵀÂh_i) + (f_iᵀÂh_j)(f_jᵀÂh_i)] / |A|²
// The numerators are finite at |A| = 0, so the limited derivatives of eq. (22) (ε = |A|/Th) are
// numerator/Th and numerator/Th², exact at an exact singularity.
#include <cmath>
#include <limits>

#include "cmglab/sincos4.hpp"
#include "index_internal.hpp"
#include "lanes4.hpp"

namespace cmglab::internal {

namespace {

// Column j of the Hessian: (Fᵀ Â H)∘(Fᵀ Â H)ᵀ + (Fᵀ Â F)∘(Hᵀ Â H), d (f_jᵀÂf_j − h_jᵀÂh_j) added
// to the diagonal entry, over s = denom².
template <int j>
CMGLAB_LANES4_INLINE void HessianColumn(const lanes4::V4d fah[4], const lanes4::V4d fah_t[4],
                                        const lanes4::V4d faf[4], const lanes4::V4d hah[4],
                                        double d, double s, double* out) {
  const lanes4::V4d col = fah[j] * fah_t[j] + faf[j] * hah[j];
  lanes4::V4d with_diagonal;
  lanes4::WithLane<j>(col, col + d * (faf[j] - hah[j]), &with_diagonal);
  lanes4::Store(with_diagonal / s, out + 4 * j);
}

// The gradient and (with `hessian`) the Hessian of the general path below for N = 4, with the
// same operations in the same order (lanes4.hpp; tests/index_identities_test.cpp).
CMGLAB_LANES4_INLINE void LogDetDerivatives(const double* adj, const double* F, const double* H,
                                            double d, double denom, bool hessian, double* gradient,
                                            double* hess) {
  using namespace lanes4;
  V4d f[3], h[3], adj_h[3], fah[4], diagonal;
  Rows(F, f);
  Rows(H, h);
  Mat3Times(adj, h, adj_h);
  Product(f, adj_h, fah);
  Diagonal(fah, &diagonal);
  Store(diagonal / denom, gradient);
  if (!hessian) return;
  V4d adj_f[3], faf[4], hah[4], fah_t[4];
  Mat3Times(adj, f, adj_f);
  Product(f, adj_f, faf);
  Product(h, adj_h, hah);
  Transpose(fah, fah_t);
  const double s = denom * denom;
  HessianColumn<0>(fah, fah_t, faf, hah, d, s, hess);
  HessianColumn<1>(fah, fah_t, faf, hah, d, s, hess);
  HessianColumn<2>(fah, fah_t, faf, hah, d, s, hess);
  HessianColumn<3>(fah, fah_t, faf, hah, d, s, hess);
}

}  // namespace

namespace simd_detail {

void LogDetDerivatives4Baseline(const double* adj, const double* F, const double* H, double d,
                                double denom, bool hessian, double* gradient, double* hess) {
  LogDetDerivatives(adj, F, H, d, denom, hessian, gradient, hess);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void LogDetDerivatives4Avx2(const double* adj, const double* F,
                                                            const double* H, double d, double denom,
                                                            bool hessian, double* gradient,
                                                            double* hess) {
  LogDetDerivatives(adj, F, H, d, denom, hessian, gradient, hess);
}
#else
void LogDetDerivatives4Avx2(const double* adj, const double* F, const double* H, double d,
                            double denom, bool hessian, double* gradient, double* hess) {
  LogDetDerivatives(adj, F, H, d, denom, hessian, gradient, hess);
}
#endif

}  // namespace simd_detail

namespace {
using LogDetDerivatives4Fn = void (*)(const double*, const double*, const double*, double, double,
                                      bool, double*, double*);
LogDetDerivatives4Fn ChooseLogDetDerivatives4() {
  return sincos_detail::HasAvx2() ? &simd_detail::LogDetDerivatives4Avx2
                                  : &simd_detail::LogDetDerivatives4Baseline;
}
}  // namespace

template <int N>
void EvalLogDet(IndexWorkspace<N>& ws, Order order, const IndexOptions& options,
                IndexResult<N>* out) {
  const double det = ws.det;
  const bool singular = det <= ws.det_tol;
  out->value = singular ? std::numeric_limits<double>::infinity() : -0.5 * std::log(det);
  out->limiter_quantity = det;
  out->epsilon = LimiterEpsilon(det, options.limiter_threshold);
  if (order == Order::kValue) return;
  // Scale 1/|A| unlimited, 1/Th when limited: ε V,i = (|A|/Th)(num/|A|) = num/Th.
  const double limited = out->epsilon < 1.0;
  const double denom = limited ? options.limiter_threshold : ws.det_floored;
  const double d = std::max(det, 0.0);
  if constexpr (N == 4) {
    sincos_detail::Dispatch<LogDetDerivatives4Fn, &ChooseLogDetDerivatives4>::Call(
        ws.adj.data(), ws.kin.F.data(), ws.kin.H.data(), d, denom, order == Order::kHessian,
        out->gradient.data(), out->hessian.data());
    return;
  }
  ComputeAdjugateProducts(&ws, order);
  out->gradient = ws.FtAdjH.diagonal() / denom;
  if (order != Order::kHessian) return;
  out->hessian = ws.FtAdjH.cwiseProduct(ws.FtAdjH.transpose()) + ws.FtAdjF.cwiseProduct(ws.HtAdjH);
  out->hessian.diagonal() += d * (ws.FtAdjF.diagonal() - ws.HtAdjH.diagonal());
  out->hessian /= denom * denom;
}

CMGLAB_INSTANTIATE_INDEX(EvalLogDet)

}  // namespace cmglab::internal
