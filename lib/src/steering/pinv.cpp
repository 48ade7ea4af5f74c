// pinv: Moore–Penrose inverse, γ̇ = Fᵀ(FFᵀ)⁻¹u — no null motion (paper §4.2 case a).
// At a singular FFᵀ the true Moore–Penrose inverse (SVD, zero singular values dropped) is used.
#include "laws_internal.hpp"

namespace cmglab::internal {

struct PinvRule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions&, const Vec3& u, double,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    Vec3 w;
    if (SolveSymmetric3Inline(k.A, u, &w)) {
      out->rates.noalias() = k.F.transpose() * w;
    } else {
      out->rates = PseudoInverseRates<N>(k.F, u);
      out->diagnostics.fallback = true;  // law.hpp: the SVD pseudo-inverse replaced FᵀA⁻¹u
    }
    return false;
  }
};

CMGLAB_DEFINE_LAW(MakePinvLaw, PinvRule)

}  // namespace cmglab::internal
