// wie2005: B. Wie's singularity escape/avoidance steering logic (B. Wie, "Singularity Escape/
// Avoidance Steering Logic for Control Moment Gyro Systems", JGCD 28(5), 2005; the "o-DSR" of
// Valk, Berry & Vallery 2018, whose public code the test suite checks it against;
// docs/steering.md#wie2005):
//   γ̇ = W Fᵀ (F W Fᵀ + V)⁻¹ u,
//   V = λ [[1, ε3, ε2], [ε3, 1, ε1], [ε2, ε1, 1]],   ε_i = ε0 sin(ω_ε t + φ_i),
//   W = diag(w_1 … w_N) + λ (1 1ᵀ − I)                 (every off-diagonal entry λ),
//   λ = λ0 exp(−μ det FFᵀ).
// The off-diagonal λ in W rotates the rates out of the plane the diagonal weights would keep them
// in, which is what lets the law leave an elliptic singularity with deliberate torque error; with
// W = I and no off-diagonals it is gsr. λ0, μ and the dither are the shared SR-family options of
// LawOptions (lambda0, mu, dither_*), the weights w_i the diagonal of LawOptions::W (identity when
// W is empty).
#include <Eigen/LU>  // determinant
#include <cmath>

#include "laws_internal.hpp"

namespace cmglab::internal {

struct Wie2005Rule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions& o, const Vec3& u, double t,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    const int n = static_cast<int>(k.F.cols());
    const double lambda = o.lambda0 * std::exp(-o.mu * k.A.determinant());
    out->diagnostics.sr_lambda = lambda;
    Vec3 e;
    for (int i = 0; i < 3; ++i)
      e[i] = o.dither_amplitude * std::sin(o.dither_frequency * t + o.dither_phase[i]);
    Mat3 V;
    V << 1, e[2], e[1], e[2], 1, e[0], e[1], e[0], 1;
    V *= lambda;
    MatN<N> W = MatN<N>::Constant(n, n, lambda);
    for (int i = 0; i < n; ++i) W(i, i) = o.W.size() > 0 ? o.W(i, i) : 1.0;
    const Mat3N<N> FW = k.F * W;  // F W (W symmetric: W Fᵀ = (F W)ᵀ)
    Vec3 x;
    if (SolveSymmetric3(FW * k.F.transpose() + V, u, &x)) {
      out->rates.noalias() = FW.transpose() * x;
    } else {
      out->rates = PseudoInverseRates<N>(k.F, u);
      out->diagnostics.fallback = true;
    }
    return false;
  }
};

CMGLAB_DEFINE_LAW(MakeWie2005Law, Wie2005Rule)

}  // namespace cmglab::internal
