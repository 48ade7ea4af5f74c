// V6 = ½ (σ1 − σ3)² (paper eq. 10).
#include "index_internal.hpp"

namespace cmglab::internal {

template <int N>
void EvalSigmaGap(IndexWorkspace<N>& ws, Order order, const IndexOptions& options,
                  IndexResult<N>* out) {
  const double gap = ws.sigma[0] - ws.sigma[2];
  out->value = 0.5 * gap * gap;
  out->limiter_quantity = ws.sigma[2];
  if (order != Order::kValue) {
    const auto d = (ws.dsigma.row(0) - ws.dsigma.row(2)).transpose();
    out->gradient = gap * d;
    if (order == Order::kHessian) {
      out->hessian = d * d.transpose() + gap * (ws.d2sigma[0] - ws.d2sigma[2]);
    }
  }
  LimitGeneric(options, order, out);
}

CMGLAB_INSTANTIATE_INDEX(EvalSigmaGap)

}  // namespace cmglab::internal
