// sr and gsr: singularity-robust inverses (docs/steering.md#sr, docs/steering.md#gsr).
//   sr  (Nakamura & Hanafusa; Bedrossian):  γ̇ = Fᵀ(FFᵀ + λI)⁻¹u
//   gsr (Wie, Bailey & Heiberg 2001):      γ̇ = Fᵀ(FFᵀ + λE(t))⁻¹u,
//        E = [[1, ε3, ε2], [ε3, 1, ε1], [ε2, ε1, 1]],  ε_i = ε0 sin(ω_ε t + φ_i)
// with λ = λ0 exp(−μ det FFᵀ). Both trade torque error for bounded rates near singularity.
#include <Eigen/LU>
#include <cmath>

#include "laws_internal.hpp"

namespace cmglab::internal {

template <bool kDither>  // false: sr, true: gsr
struct SrRule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions& o, const Vec3& u, double t,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    const double det = k.A.determinant();
    const double lambda = o.lambda0 * std::exp(-o.mu * det);
    out->diagnostics.sr_lambda = lambda;
    Mat3 E = Mat3::Identity();
    if constexpr (kDither) {
      Vec3 e;
      for (int i = 0; i < 3; ++i)
        e[i] = o.dither_amplitude * std::sin(o.dither_frequency * t + o.dither_phase[i]);
      E(0, 1) = E(1, 0) = e[2];
      E(0, 2) = E(2, 0) = e[1];
      E(1, 2) = E(2, 1) = e[0];
    }
    Vec3 w;
    if (SolveSymmetric3(k.A + lambda * E, u, &w)) {
      out->rates.noalias() = k.F.transpose() * w;
    } else {
      out->rates = PseudoInverseRates<N>(k.F, u);
      out->diagnostics.fallback = true;
    }
    return false;
  }
};

CMGLAB_DEFINE_LAW(MakeSrLaw, SrRule<false>)
CMGLAB_DEFINE_LAW(MakeGsrLaw, SrRule<true>)

}  // namespace cmglab::internal
