// V4 = −σ3 (paper eq. 13). The paper's "V,ij = 0" (eq. 14) is its approximation; kPaper uses the
// appendix σ-curvature instead, kExact the true Hessian.
#include "index_internal.hpp"

namespace cmglab::internal {

template <int N>
void EvalSigmaMin(IndexWorkspace<N>& ws, Order order, const IndexOptions& options,
                  IndexResult<N>* out) {
  out->value = -ws.sigma[2];
  out->limiter_quantity = ws.sigma[2];
  if (order != Order::kValue) {
    out->gradient = -ws.dsigma.row(2).transpose();
    if (order == Order::kHessian) out->hessian = -ws.d2sigma[2];
  }
  LimitGeneric(options, order, out);
}

CMGLAB_INSTANTIATE_INDEX(EvalSigmaMin)

}  // namespace cmglab::internal
