// The solver-independent description of paper eq. (8): objective, derivatives, constraint,
// null-space parametrisation and the eq. (7) reference (see problem.hpp).
#include "cmglab/steering/problem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "laws_internal.hpp"

namespace cmglab {

std::string ToString(ProblemKind k) { return k == ProblemKind::kFull ? "full" : "model"; }

ProblemKind ProblemKindFromString(std::string_view s) {
  if (s == "full") return ProblemKind::kFull;
  if (s == "model") return ProblemKind::kModel;
  throw std::invalid_argument("unknown problem '" + std::string(s) + "' (known: full, model)");
}

template <int N>
SteeringProblem<N>::SteeringProblem(const LawOptions& law, ProblemKind kind)
    : index_(law.index),
      index_options_{law.hessian, law.limiter_threshold},
      c_(law.c),
      kind_(kind),
      W_option_(law.W) {
  std::string error;
  if (!law.IsValid(&error)) throw std::invalid_argument("steering problem: " + error);
  if (kind == ProblemKind::kFull && law.limiter_threshold > 0) {
    throw std::invalid_argument(
        "steering problem 'full': the limiter of eq. (22) applies to problem 'model' only (the "
        "limited derivatives are not derivatives of V)");
  }
}

template <int N>
void SteeringProblem<N>::Set(const ArrayModel<N>& model, const VecN<N>& gamma, const Vec3& u) {
  if (!gamma.allFinite()) throw std::invalid_argument("gimbal angles must be finite");
  Kinematics<N> kin;
  ComputeKinematics(model, gamma, &kin);  // checks the number of angles
  SetFromKinematics(kin, u);
}

template <int N>
void SteeringProblem<N>::SetFromKinematics(const Kinematics<N>& kin, const Vec3& u) {
  const int n = static_cast<int>(kin.F.cols());
  if (n < 3 || kin.H.cols() != n) {
    throw std::invalid_argument("steering problem: expected 3xN kinematics with N >= 3, got " +
                                std::to_string(kin.F.cols()) + " columns");
  }
  if (!kin.F.allFinite() || !kin.H.allFinite())
    throw std::invalid_argument("steering problem: kinematics must be finite");
  if (!u.allFinite()) throw std::invalid_argument("commanded torque must be finite");
  if (!W_ready_ || W_.rows() != n) {
    if (W_option_.size() == 0) {
      W_.setIdentity(n, n);
    } else if (W_option_.rows() != n || W_option_.cols() != n) {
      throw std::invalid_argument("W is " + std::to_string(W_option_.rows()) + "x" +
                                  std::to_string(W_option_.cols()) + ", expected " +
                                  std::to_string(n) + "x" + std::to_string(n));
    } else {
      W_ = W_option_;
    }
    W_ready_ = true;
  }
  kin_ = kin;
  u_ = u;
  ws_.kin = kin;
  EvaluateIndexOnKinematics<N>(index_, index_options_, Order::kHessian, &ws_, &at_gamma_);
  B_ = W_;
  B_.noalias() += c_ * at_gamma_.hessian;
  B_indefinite_ = Eigen::LLT<MatN<N>>(B_).info() != Eigen::Success;

  // F = X Σ Yᵀ: γ̇ₚ = Y Σ⁺ Xᵀ u, Z = the columns of Y beyond the third.
  Eigen::JacobiSVD<Mat3N<N>> svd(kin.F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 s = svd.singularValues();
  Vec3 w = svd.matrixU().transpose() * u;
  rank_deficient_ = false;
  for (int k = 0; k < 3; ++k) {
    if (s[k] > 1e-9 * s[0]) {
      w[k] /= s[k];
    } else {
      w[k] = 0.0;
      rank_deficient_ = true;
    }
  }
  particular_.noalias() = svd.matrixV().leftCols(3) * w;
  Z_ = svd.matrixV().rightCols(n - 3);
}

template <int N>
bool SteeringProblem<N>::Evaluate(const VecN<N>& rates, double* value, VecN<N>* gradient,
                                  MatN<N>* hessian) const {
  if (rates.size() != num_rates() || !rates.allFinite()) return false;
  if (kind_ == ProblemKind::kFull) return EvaluateFull(rates, value, gradient, hessian);
  const VecN<N> Br = B_ * rates;
  const double v = at_gamma_.gradient.dot(rates) + 0.5 * rates.dot(Br);
  if (!std::isfinite(v)) return false;
  if (value) *value = v;
  if (gradient) *gradient = at_gamma_.gradient + Br;
  if (hessian) *hessian = B_;
  return true;
}

template <int N>
bool SteeringProblem<N>::EvaluateFull(const VecN<N>& rates, double* value, VecN<N>* gradient,
                                      MatN<N>* hessian) const {
  // Kinematics at γ + cγ̇ by rotating each CMG's (h_i, f_i) pair (eq. 3).
  Kinematics<N>& k = ahead_ws_.kin;
  const int n = num_rates();
  k.H.resize(3, n);
  k.F.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double d = c_ * rates[i];
    const double s = std::sin(d), co = std::cos(d);
    k.H.col(i) = co * kin_.H.col(i) + s * kin_.F.col(i);
    k.F.col(i) = co * kin_.F.col(i) - s * kin_.H.col(i);
  }
  k.A.noalias() = k.F * k.F.transpose();
  const Order order = hessian ? Order::kHessian : gradient ? Order::kGradient : Order::kValue;
  EvaluateIndexOnKinematics<N>(index_, index_options_, order, &ahead_ws_, &ahead_);
  if (!std::isfinite(ahead_.value) || !std::isfinite(at_gamma_.value)) return false;
  const VecN<N> Wr = W_ * rates;
  const double v = (ahead_.value - at_gamma_.value) / c_ + 0.5 * rates.dot(Wr);
  if (!std::isfinite(v)) return false;
  if (gradient) {
    *gradient = ahead_.gradient + Wr;  // d/dγ̇ (1/c)V(γ + cγ̇) = ∇V(γ + cγ̇)
    if (!gradient->allFinite()) return false;
  }
  if (hessian) {
    *hessian = W_;
    hessian->noalias() += c_ * ahead_.hessian;
    if (!hessian->allFinite()) return false;
  }
  if (value) *value = v;
  return true;
}

template <int N>
bool SteeringProblem<N>::EvaluateReduced(const VecZ<N>& z, double* value, VecZ<N>* gradient,
                                         MatZ<N>* hessian) const {
  if (z.size() != null_dim()) return false;
  VecN<N> g;
  MatN<N> H;
  if (!Evaluate(RatesFromReduced(z), value, gradient ? &g : nullptr, hessian ? &H : nullptr))
    return false;
  if (gradient) gradient->noalias() = Z_.transpose() * g;
  if (hessian) *hessian = Z_.transpose() * H * Z_;
  return true;
}

template <int N>
VecN<N> SteeringProblem<N>::RatesFromReduced(const VecZ<N>& z) const {
  VecN<N> r = particular_;
  r.noalias() += Z_ * z;
  return r;
}

template <int N>
VecZ<N> SteeringProblem<N>::ReducedFromRates(const VecN<N>& rates) const {
  return Z_.transpose() * (rates - particular_);
}

template <int N>
VecN<N> SteeringProblem<N>::ProjectOntoConstraint(const VecN<N>& rates) const {
  return RatesFromReduced(ReducedFromRates(rates));
}

template <int N>
double SteeringProblem<N>::ConstraintResidual(const VecN<N>& rates) const {
  return (kin_.F * rates - u_).norm();
}

template <int N>
bool SteeringProblem<N>::AnalyticRates(VecN<N>* rates) const {
  const VecN<N>& n = at_gamma_.gradient;
  if (!B_.allFinite() || !n.allFinite()) return false;
  Eigen::Matrix<double, N, 3> Y;
  VecN<N> Bn;
  if (!internal::FactorAndSolve<N>(B_, kin_.F, n, &Y, &Bn)) {  // as the analytic law (lee.cpp)
    Eigen::LDLT<MatN<N>> ldlt(B_);  // indefinite B: as lee without the floor
    Y = ldlt.solve(kin_.F.transpose());
    Bn = ldlt.solve(n);
  }
  const Mat3 M = kin_.F * Y;
  const Vec3 rhs = u_ + kin_.F * Bn;
  Vec3 v;
  if (!internal::SolveSymmetric3(M, rhs, &v)) return false;
  rates->noalias() = Y * v;
  *rates -= Bn;
  return rates->allFinite();
}

template class SteeringProblem<4>;
template class SteeringProblem<kDynamic>;

}  // namespace cmglab
