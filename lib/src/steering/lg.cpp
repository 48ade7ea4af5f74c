// lg: local-gradient null motion on m = det(FFᵀ) (docs/steering.md#lg; Kurokawa, J. Guidance,
// Control, and Dynamics 30(5), 2007):
//   γ̇ = F⁺u + k (I − F⁺F) ∇m,  F⁺ = Fᵀ(FFᵀ)⁻¹,  ∇m_i = −2 f_iᵀ adj(A) h_i  (k > 0 increases m).
// At a singular FFᵀ the step falls back to the SVD pseudo-inverse (no null motion), counted.
#include "laws_internal.hpp"

namespace cmglab::internal {

struct LgRule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions& o, const Vec3& u, double,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    IndexResult<N>& ir = ws->index_result;
    // ∇V5 = f_iᵀ adj(A) h_i and m = −2 V5.
    EvaluateIndexOnKinematics<N>(IndexId::kV5, {}, Order::kGradient, &ws->index, &ir);
    ws->null_motion_gradient = -2.0 * ir.gradient;  // ∇m
    const Vec3 rhs = u - o.lg_gain * (k.F * ws->null_motion_gradient);
    Vec3 w;
    if (!SolveSymmetric3(k.A, rhs, &w)) {
      out->rates = PseudoInverseRates<N>(k.F, u);
      out->diagnostics.fallback = true;
      return false;
    }
    // F⁺u + k(∇m − F⁺F∇m) = Fᵀ A⁻¹ (u − k F∇m) + k ∇m
    out->rates.noalias() = k.F.transpose() * w;
    out->rates.noalias() += o.lg_gain * ws->null_motion_gradient;
    return false;
  }
};

CMGLAB_DEFINE_LAW(MakeLgLaw, LgRule)

}  // namespace cmglab::internal
