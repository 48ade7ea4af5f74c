// lee: the analytic steering law of Lee et al., paper eqs. (7) and (9):
//   γ̇ = T u + ρ S n,  n = ∂V/∂γ,  T = B⁻¹Fᵀ(FB⁻¹Fᵀ)⁻¹,  S = (TF − I)B⁻¹,  B = W + cB̂,
// with B̂ = ∂²V/∂γ² (exact or paper mode) and, optionally, the limiter of eq. (22) on n and B̂.
// Computed as γ̇ = Y (FY)⁻¹ (u + ρ F B⁻¹n) − ρ B⁻¹n with Y = B⁻¹Fᵀ, which is T u + ρ S n.
//
// Eq. (7) solves the quadratic model of eq. (8) only while B is positive definite. B is checked
// every step (Cholesky); an indefinite B is counted (diagnostics.b_indefinite) and, by default,
// used as the paper did (LDLᵀ solve). With b_eigenvalue_floor the remedy replaces B by
// V max(Λ, b_floor) Vᵀ, which restores a minimiser of the (modified) model.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "laws_internal.hpp"

namespace cmglab::internal {

struct LeeRule {
  template <int N>
  [[gnu::always_inline]] static bool Rates(const LawOptions& o, const Vec3& u, double,
                                           SteerWorkspace<N>* ws, SteerResult<N>* out) {
    const auto& k = ws->index.kin;
    const int n = static_cast<int>(k.F.cols());
    IndexResult<N>& ir = ws->index_result;
    EvaluateIndexOnKinematics<N>(o.index, {o.hessian, o.limiter_threshold}, Order::kHessian,
                                 &ws->index, &ir);
    out->index_value = ir.value;
    out->diagnostics.epsilon = ir.epsilon;
    if (o.W.size() > 0) {
      if (o.W.rows() != n) {
        throw std::invalid_argument("W is " + std::to_string(o.W.rows()) + "x" +
                                    std::to_string(o.W.cols()) + ", expected " + std::to_string(n) +
                                    "x" + std::to_string(n));
      }
      ws->B = o.W;
      ws->B.noalias() += o.c * ir.hessian;
    } else {
      ws->B.noalias() = o.c * ir.hessian;  // W = I: the same sums as I + cB̂, one pass
      ws->B.diagonal().array() += 1.0;
    }
    if (!AllFinite(ws->B) || !AllFinite(ir.gradient)) {
      out->rates.setConstant(n, std::numeric_limits<double>::quiet_NaN());  // → fallback
      return true;
    }
    if (FactorAndSolve(ws->B, k.F, ir.gradient, &ws->Y, &ws->B_inverse_n)) {
      // B positive definite: Y = B⁻¹Fᵀ, B_inverse_n = B⁻¹n.
    } else {
      out->diagnostics.b_indefinite = true;
      if (o.b_eigenvalue_floor) {
        Eigen::SelfAdjointEigenSolver<MatN<N>> es(ws->B);
        const auto& V = es.eigenvectors();
        const VecN<N> inv = es.eigenvalues().cwiseMax(o.b_floor).cwiseInverse();
        ws->B_floored_inverse.noalias() = V * inv.asDiagonal() * V.transpose();
        out->diagnostics.b_modified = true;
        ws->Y.noalias() = ws->B_floored_inverse * k.F.transpose();
        ws->B_inverse_n.noalias() = ws->B_floored_inverse * ir.gradient;
      } else {
        Eigen::LDLT<MatN<N>> ldlt(ws->B);
        ws->Y = ldlt.solve(k.F.transpose());
        ws->B_inverse_n = ldlt.solve(ir.gradient);
      }
    }
    const Mat3 M = k.F * ws->Y;
    const Vec3 rhs = u + o.rho * (k.F * ws->B_inverse_n);
    Vec3 v;
    if (!SolveSymmetric3(M, rhs, &v)) {
      out->rates.setConstant(n, std::numeric_limits<double>::quiet_NaN());  // → fallback
      return true;
    }
    out->rates.noalias() = ws->Y * v;
    out->rates.noalias() -= o.rho * ws->B_inverse_n;
    return true;
  }
};

CMGLAB_DEFINE_LAW(MakeLeeLaw, LeeRule)

}  // namespace cmglab::internal
