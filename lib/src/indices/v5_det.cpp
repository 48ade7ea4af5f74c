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
    ws.MH.noalias() = ws.adj * H;
    ws.Pfh.noalias() = F.transpose() * ws.MH;
    out->gradient = ws.Pfh.diagonal();
    if (order == Order::kHessian) {
      const Mat3& A = ws.kin.A;
      ws.MF.noalias() = ws.adj * F;
      ws.Pff.noalias() = F.transpose() * ws.MF;
      ws.Phh.noalias() = H.transpose() * ws.MH;
      ws.Cff.noalias() = F.transpose() * F;
      ws.Chh.noalias() = H.transpose() * H;
      ws.Cfh.noalias() = F.transpose() * H;
      // A-weighted Grams, reusing the scratch of the adjugate-weighted Pfh after its diagonal
      // was consumed above.
      ws.MF.noalias() = A * F;
      ws.MH.noalias() = A * H;
      MatN<N>& Afh = ws.Pfh;
      Afh.noalias() = F.transpose() * ws.MH;
      const MatN<N> Aff = F.transpose() * ws.MF;
      const MatN<N> Ahh = H.transpose() * ws.MH;
      // tr(A,iA,j) = 2[(f_iᵀh_j)(f_jᵀh_i) + (f_iᵀf_j)(h_iᵀh_j)]
      // tr(A(A,iA,j + A,jA,i)) = 2 T_ij,
      // T_ij = (f_iᵀh_j)(f_jᵀAh_i) + (f_iᵀf_j)(h_iᵀAh_j) + (h_iᵀh_j)(f_iᵀAf_j) +
      // (f_jᵀh_i)(f_iᵀAh_j)
      const double trA = A.trace();
      out->hessian =
          -2.0 * trA * (ws.Cfh.cwiseProduct(ws.Cfh.transpose()) + ws.Cff.cwiseProduct(ws.Chh)) +
          2.0 * (ws.Cfh.cwiseProduct(Afh.transpose()) + ws.Cff.cwiseProduct(Ahh) +
                 ws.Chh.cwiseProduct(Aff) + ws.Cfh.transpose().cwiseProduct(Afh));
      out->hessian.diagonal() += 2.0 * (ws.Phh.diagonal() - ws.Pff.diagonal());
      out->hessian *= -0.5;
    }
  }
  LimitGeneric(options, order, out);
}

CMGLAB_INSTANTIATE_INDEX(EvalDet)

}  // namespace cmglab::internal
