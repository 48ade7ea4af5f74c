// Second-order classification of singular states: P = diag(uᵀh_i), Q = Eᵀ P E and its inertia.
// Sources: Margulies & Aubrun, J. Astronautical Sciences 26(2), 1978 (singular direction, singular
// surfaces); Bedrossian, Paradiso, Bergmann & Rowell, JGCD 13(6), 1990 (Q = EᵀPE, definiteness
// test); Wie, JGCD 27(2), 2004 (elliptic/hyperbolic, degenerate hyperbolic); Kurokawa, JGCD
// 30(5), 2007 (survey; degenerate states). Derivation: docs/singularity.md#classification.
#include "cmglab/singularity/classify.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cmglab/half_plane_angle.hpp"
#include "cmglab/symmetric_eigen3.hpp"

namespace cmglab {

std::string ToString(SingularityType type) {
  switch (type) {
    case SingularityType::kNonsingular:
      return "nonsingular";
    case SingularityType::kElliptic:
      return "elliptic";
    case SingularityType::kHyperbolic:
      return "hyperbolic";
    case SingularityType::kDegenerate:
      return "degenerate";
  }
  return "nonsingular";
}

SingularityType SingularityTypeFromString(const std::string& text) {
  for (SingularityType t : {SingularityType::kNonsingular, SingularityType::kElliptic,
                            SingularityType::kHyperbolic, SingularityType::kDegenerate}) {
    if (ToString(t) == text) return t;
  }
  throw std::invalid_argument("unknown singularity type '" + text +
                              "' (known: nonsingular, elliptic, hyperbolic, degenerate)");
}

namespace {

constexpr int QSize(int n) { return n == kDynamic ? kDynamic : n - 2; }

// Sign convention of docs/singularity.md#direction: uᵀH ≥ 0; for |uᵀH| ≤ 1e-12 the component
// of largest magnitude is positive (ties: the first).
Vec3 Orient(const Vec3& u, const Vec3& momentum) {
  const double d = u.dot(momentum);
  if (std::abs(d) > 1e-12) return d < 0 ? Vec3(-u) : u;
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(u[i]) > std::abs(u[k]) + 1e-12) k = i;
  }
  return u[k] < 0 ? Vec3(-u) : u;
}

// Null-space basis E of F (all columns ⊥ u) and the inertia of Q = EᵀPE at a singular state.
// F = t1 (t1ᵀF) + t2 (t2ᵀF) for an orthonormal basis (t1, t2) of u⊥, so null F is the orthogonal
// complement of the two rows t_kᵀF, taken from a Householder QR of the N×2 matrix of those rows.
// Returns false when rank F ≤ 1 (a state singular in two directions: no unique u).
template <int N>
bool InertiaOfQHouseholder(const Eigen::Matrix<double, N, 2>& rows, const VecN<N>& p,
                           SingularityInfo<N>* info) {
  const int n = static_cast<int>(rows.rows());
  Eigen::HouseholderQR<Eigen::Matrix<double, N, 2>> qr(rows);
  const auto& r = qr.matrixQR();
  const double scale = std::max(1.0, rows.norm());
  const bool rank2 = std::abs(r(0, 0)) > 1e-9 * scale && std::abs(r(1, 1)) > 1e-9 * scale;
  MatN<N> full = qr.householderQ() * MatN<N>::Identity(n, n);
  const Eigen::Matrix<double, N, QSize(N)> E = full.rightCols(n - 2);
  const Eigen::Matrix<double, QSize(N), QSize(N)> Q = E.transpose() * p.asDiagonal() * E;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, QSize(N), QSize(N)>> es;
  if constexpr (N == 4) {
    es.computeDirect(Q, Eigen::EigenvaluesOnly);  // closed form for 2×2
  } else {
    es.compute(Q, Eigen::EigenvaluesOnly);
  }
  info->q_eigenvalues = es.eigenvalues();
  return rank2;
}

// The same for N = 4 in closed form (no Q of the QR formed): Gram–Schmidt (twice) gives an
// orthonormal basis e1, e2 of the row space; Π = I − e1e1ᵀ − e2e2ᵀ projects onto null F (rank
// 2); e3 is Π's column of largest diagonal entry (Π_jj ≥ ½), normalised, and e4 likewise from the
// rank-one Π − e3e3ᵀ (diagonal entry ≥ ¼). Q is then the 2×2 [e3 e4]ᵀ P [e3 e4], its eigenvalues
// m ∓ √(d² + Q01²). The rank test is the Householder one (|r11|, |r22| are the Gram–Schmidt norms).
template <int N>
bool InertiaOfQ4(const Eigen::Matrix<double, N, 2>& rows, const VecN<N>& p,
                 SingularityInfo<N>* info) {
  using V4 = Eigen::Vector4d;
  const V4 v1 = rows.col(0), v2 = rows.col(1);
  const double scale = std::max(1.0, std::sqrt(v1.squaredNorm() + v2.squaredNorm()));
  const double n1 = v1.norm();
  if (!(n1 > 1e-9 * scale)) return InertiaOfQHouseholder<N>(rows, p, info);
  const V4 e1 = v1 / n1;
  V4 w = v2 - e1.dot(v2) * e1;
  const double n2 = w.norm();
  if (!(n2 > 1e-9 * scale)) return InertiaOfQHouseholder<N>(rows, p, info);
  w -= e1.dot(w) * e1;  // second pass: orthogonal to rounding even when v2 is nearly ∥ v1
  const V4 e2 = w.normalized();
  Eigen::Matrix4d proj = -e1 * e1.transpose() - e2 * e2.transpose();
  proj.diagonal().array() += 1.0;
  int j = 0;
  proj.diagonal().maxCoeff(&j);
  const V4 e3 = proj.col(j) / std::sqrt(proj(j, j));
  proj.noalias() -= e3 * e3.transpose();
  proj.diagonal().maxCoeff(&j);
  const V4 e4 = proj.col(j) / std::sqrt(proj(j, j));
  const V4 pv = p;
  const double q00 = (pv.array() * e3.array().square()).sum();
  const double q11 = (pv.array() * e4.array().square()).sum();
  const double q01 = (pv.array() * e3.array() * e4.array()).sum();
  const double m = 0.5 * (q00 + q11), d = 0.5 * (q00 - q11);
  const double r = std::sqrt(d * d + q01 * q01);
  info->q_eigenvalues.resize(2);
  info->q_eigenvalues << m - r, m + r;  // ascending
  return true;
}

template <int N>
bool InertiaOfQ(const Mat3N<N>& F, const VecN<N>& p, const Vec3& u, SingularityInfo<N>* info) {
  const int n = static_cast<int>(F.cols());
  const Vec3 t1 = u.unitOrthogonal(), t2 = u.cross(t1);
  Eigen::Matrix<double, N, 2> rows(n, 2);
  rows.col(0).noalias() = F.transpose() * t1;
  rows.col(1).noalias() = F.transpose() * t2;
  if (n == 4) return InertiaOfQ4<N>(rows, p, info);
  return InertiaOfQHouseholder<N>(rows, p, info);
}

// The type from the inertia of Q (Bedrossian et al. 1990; Wie 2004).
template <int N>
void TypeFromInertia(bool rank2, const SingularityOptions& opt, SingularityInfo<N>* info) {
  int pos = 0, neg = 0, zero = 0;
  for (int i = 0; i < info->q_eigenvalues.size(); ++i) {
    const double mu = info->q_eigenvalues[i];
    if (mu > opt.q_tolerance) {
      ++pos;
    } else if (mu < -opt.q_tolerance) {
      ++neg;
    } else {
      ++zero;
    }
  }
  if (!rank2) {
    info->type = SingularityType::kDegenerate;
    info->degenerate_hyperbolic = false;
  } else if (pos > 0 && neg > 0) {
    info->type = SingularityType::kHyperbolic;
    info->degenerate_hyperbolic = zero > 0;
  } else if (zero == 0) {
    info->type = SingularityType::kElliptic;
    info->degenerate_hyperbolic = false;
  } else {
    info->type = SingularityType::kDegenerate;
    info->degenerate_hyperbolic = true;  // Qλ = 0 for some λ ≠ 0 while Q is not definite
  }
}

}  // namespace

template <int N>
SingularityInfo<N> ClassifySingularity(const ArrayModel<N>& model, const VecN<N>& gamma,
                                       const SingularityOptions& options) {
  if (!gamma.allFinite()) throw std::invalid_argument("gimbal angles must be finite");
  Kinematics<N> k;
  ComputeKinematics(model, gamma, &k);
  const int n = model.size();
  SingularityInfo<N> info;
  info.momentum = TotalMomentum(k);
  SymmetricEigen3 es;  // closed form (symmetric_eigen3.hpp); descending: column 2 is the smallest
  es.Compute(k.A);
  const Vec3 u = Orient(es.vectors().col(2), info.momentum);
  info.direction = u;
  const VecN<N> a = k.F.transpose() * u;  // uᵀf_i = σ3 v_i
  const VecN<N> b = k.H.transpose() * u;  // uᵀh_i
  info.sigma3 = a.norm();                 // ‖Fᵀu‖: accurate to rounding at σ3 = 0
  const double sigma1 = std::sqrt(std::max(es.values()[0], 0.0));
  info.singular = info.sigma3 <= options.singular_tolerance * std::max(1.0, sigma1);
  info.condition_number = info.singular || info.sigma3 == 0
                              ? std::numeric_limits<double>::infinity()
                              : sigma1 / info.sigma3;
  // Projection onto the singular state with singular direction u
  // (docs/singularity.md#near-singular-states): turning gimbal i by δ_i = atan(uᵀf_i / uᵀh_i) makes
  // uᵀf_i = 0 with uᵀh_i keeping its sign. With s = sign b_i and ρ_i = √(a_i² + b_i²), cos δ_i and
  // sin δ_i are (s b_i, s a_i)/ρ_i, the turned f_i is cos δ_i f_i − sin δ_i h_i (angle addition),
  // and δ_i itself is the right-half-plane angle of (s b_i, s a_i), all gimbals at once
  // (half_plane_angle.hpp: no libm call).
  Mat3N<N> F = k.F;
  info.classified_gamma = gamma;
  info.p_diagonal = b;
  info.neighbour_distance = 0;
  if (!info.singular) {
    using ArrayN = Eigen::Array<double, N, 1>;
    const ArrayN s = (b.array() < 0).select(ArrayN::Constant(n, -1.0), ArrayN::Ones(n));
    const ArrayN sa = s * a.array(), sb = s * b.array();
    const ArrayN rho = (sa.square() + sb.square()).sqrt();  // |a_i|, |b_i| ≤ 1: no overflow
    const ArrayN delta = HalfPlaneAngle(sb, sa, rho);       // 0 where ρ_i = 0
    for (int i = 0; i < n; ++i) {
      if (rho[i] == 0) continue;  // δ_i = 0: gimbal i is left as it is
      const double c = sb[i] / rho[i], sn = sa[i] / rho[i];
      F.col(i) = c * k.F.col(i) - sn * k.H.col(i);
      info.p_diagonal[i] = s[i] * rho[i];  // c b_i + sn a_i
    }
    info.classified_gamma.array() += delta;
    info.neighbour_distance = delta.abs().maxCoeff();
  }
  const bool rank2 = InertiaOfQ<N>(F, info.p_diagonal, u, &info);
  info.from_neighbour = !info.singular && info.condition_number > options.near_singular_condition;
  if (info.singular || info.from_neighbour) {
    TypeFromInertia<N>(rank2, options, &info);
  } else {
    info.type = SingularityType::kNonsingular;
  }
  return info;
}

SingularityInfo<kDynamic> ClassifySingularity(const Array& array, const Eigen::VectorXd& gamma,
                                              const SingularityOptions& options) {
  const ArrayModel<kDynamic> model(array);
  return ClassifySingularity<kDynamic>(model, gamma, options);
}

template SingularityInfo<4> ClassifySingularity<4>(const ArrayModel<4>&, const VecN<4>&,
                                                   const SingularityOptions&);
template SingularityInfo<kDynamic> ClassifySingularity<kDynamic>(const ArrayModel<kDynamic>&,
                                                                 const VecN<kDynamic>&,
                                                                 const SingularityOptions&);

}  // namespace cmglab
