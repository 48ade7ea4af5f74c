// sda: singular direction avoidance (Ford & Hall 2000). With F = X Σ Yᵀ only the smallest
// singular value is inverted softly: γ̇ = Y diag(1/σ1, 1/σ2, σ3/(σ3² + λ)) Xᵀ u.
// Since y_k = Fᵀx_k/σ_k this is γ̇ = Fᵀ X diag(1/λ1, 1/λ2, 1/(λ3 + λ)) Xᵀ u (λ_k = σ_k²), which
// never divides by σ3 and stays finite at a singular state; λ = λ0 exp(−μ det FFᵀ).
#include <Eigen/Eigenvalues>
#include <cmath>

#include "laws_internal.hpp"

namespace cmglab::internal {

struct SdaRule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions& o, const Vec3& u, double,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    const double lambda = o.lambda0 * std::exp(-o.mu * k.A.determinant());
    out->diagnostics.sr_lambda = lambda;
    Eigen::SelfAdjointEigenSolver<Mat3> es(k.A);  // ascending: index 0 is the smallest
    Vec3 w = es.eigenvectors().transpose() * u;
    const Vec3& l = es.eigenvalues();
    const double tiny = 1e-12 * l[2];
    w[0] /= (std::max(l[0], 0.0) + lambda);  // λ = 0 at a singular state: non-finite → fallback
    w[1] = l[1] > tiny ? w[1] / l[1] : 0.0;
    w[2] = l[2] > 0 ? w[2] / l[2] : 0.0;
    out->rates.noalias() = k.F.transpose() * (es.eigenvectors() * w);
    return false;
  }
};

CMGLAB_DEFINE_LAW(MakeSdaLaw, SdaRule)

}  // namespace cmglab::internal
