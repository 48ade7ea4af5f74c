// V5 = −½ det A (paper eq. 23; appendix derivatives correct as printed).
//
// V5,i = f_iᵀ Â h_i with Â = adj A. The Hessian is written in polynomial form, finite and exact
// at det A = 0 (the appendix's |A|·{…A⁻¹…} form divides by |A|): from Cayley–Hamilton,
// Â = ½[(trA)² − trA²] I − (trA) A + A², and tr A,i = 0,
//   det,ij = −trA tr(A,iA,j) + tr(A (A,iA,j + A,jA,i)) + tr(Â A,ij),   V5,ij = −½ det,ij.
#include "index_internal.hpp"

namespace cmglab::internal {

template <int N>
void EvalDet(IndexWorkspace<N>& ws, Order order, const IndexOptions& options, IndexResult<N>* out) {
  out->value = -0.5 * ws.det;
  out->limiter_quantity = ws.det;
  if (order != Order::kValue) {
    const auto& F = ws.kin.F;
    const auto& H = ws.kin.H;
    ComputeAdjugateProducts(&ws, order);
    out->gradient = ws.FtAdjH.diagonal();
    if (order == Order::kHessian) {
      const Mat3& A = ws.kin.A;
      ws.FtF.noalias() = F.transpose() * F;
      ws.HtH.noalias() = H.transpose() * H;
      ws.FtH.noalias() = F.transpose() * H;
      ws.AF.noalias() = A * F;
      ws.AH.noalias() = A * H;
      ws.FtAH.noalias() = F.transpose() * ws.AH;
      ws.FtAF.noalias() = F.transpose() * ws.AF;
      ws.HtAH.noalias() = H.transpose() * ws.AH;
      // clang-format off
      // tr(A,iA,j) = 2[(f_iᵀh_j)(f_jᵀh_i) + (f_iᵀf_j)(h_iᵀh_j)]
      // tr(A(A,iA,j + A,jA,i)) = 2 T_ij,
      //   T_ij = (f_iᵀh_j)(f_jᵀAh_i) + (f_iᵀf_j)(h_iᵀAh_j) + (h_iᵀh_j)(f_iᵀAf_j) + (f_jᵀh_i)(f_iᵀAh_j)
      // clang-format on
      const double trA = A.trace();
      out->hessian =
          -2.0 * trA * (ws.FtH.cwiseProduct(ws.FtH.transpose()) + ws.FtF.cwiseProduct(ws.HtH)) +
          2.0 * (ws.FtH.cwiseProduct(ws.FtAH.transpose()) + ws.FtF.cwiseProduct(ws.HtAH) +
                 ws.HtH.cwiseProduct(ws.FtAF) + ws.FtH.transpose().cwiseProduct(ws.FtAH));
      out->hessian.diagonal() += 2.0 * (ws.HtAdjH.diagonal() - ws.FtAdjF.diagonal());
      out->hessian *= -0.5;
    }
  }
  LimitGeneric(options, order, out);
}

CMGLAB_INSTANTIATE_INDEX(EvalDet)

}  // namespace cmglab::internal
