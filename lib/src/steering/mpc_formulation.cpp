// The receding-horizon formulation of mpc.hpp: cost, constraints and their exact derivatives.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cmglab/steering/mpc.hpp"

namespace cmglab {

void MpcSettings::Validate() const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("mpc: " + what);
  };
  need(horizon >= 1, "horizon K must be >= 1, got " + std::to_string(horizon));
  need(std::isfinite(interval) && interval > 0, "interval h must be > 0 and finite");
  need(std::isfinite(w_torque) && w_torque >= 0, "weight w_u must be >= 0 and finite");
  need(std::isfinite(w_index) && w_index >= 0, "weight w_V must be >= 0 and finite");
  need(std::isfinite(w_rate) && w_rate >= 0, "weight w_r must be >= 0 and finite");
  need(std::isfinite(w_first) && w_first >= 0, "factor w_u0 must be >= 0 and finite");
  need(discount > 0 && discount <= 1, "discount must be in (0, 1]");
  need(std::isfinite(rate_max) && rate_max > 0, "rate_max must be > 0 and finite");
}

MpcFormulation::MpcFormulation(const MpcSettings& settings, int n) : s_(settings), n_(n) {
  s_.Validate();
  if (n < 1) throw std::invalid_argument("mpc: the array needs at least one CMG");
  nv_ = 2 * s_.horizon * n_;
  H0_ = Eigen::Matrix3Xd::Zero(3, n);
  F0_ = Eigen::Matrix3Xd::Zero(3, n);
  u_.assign(s_.horizon, Vec3::Zero());
  start_ = Eigen::VectorXd::Zero(nv_);
  BuildStructures();
}

void MpcFormulation::BuildStructures() {
  const int K = s_.horizon;
  for (int j = 0; j < K; ++j) {
    for (int i = 0; i < n_; ++i) {
      const int row = j * n_ + i;
      jacobian_.push_back({row, DeltaOffset(j + 1) + i});
      if (j >= 1) jacobian_.push_back({row, DeltaOffset(j) + i});
      jacobian_.push_back({row, RateOffset(j) + i});
    }
  }
  // Lower triangles of the δ_k and r_j blocks, and the full (r_j, δ_j) (j ≥ 1) and (r_j, δ_{j+1})
  // blocks: each cost term couples only the variables of its own interval.
  auto lower = [&](int off) {
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b <= a; ++b) hessian_.push_back({off + a, off + b});
  };
  for (int k = 1; k <= K; ++k) lower(DeltaOffset(k));
  for (int j = 0; j < K; ++j) {
    lower(RateOffset(j));
    for (int k = std::max(j, 1); k <= j + 1; ++k)
      for (int a = 0; a < n_; ++a)
        for (int b = 0; b < n_; ++b) hessian_.push_back({RateOffset(j) + a, DeltaOffset(k) + b});
  }
  position_.assign(static_cast<size_t>(nv_) * nv_, -1);
  for (size_t p = 0; p < hessian_.size(); ++p)
    position_[hessian_[p].row * nv_ + hessian_[p].col] = static_cast<int>(p);
}

void MpcFormulation::Set(const Eigen::Matrix3Xd& H, const Eigen::Matrix3Xd& F,
                         const std::vector<Vec3>& u, const Eigen::VectorXd& start_rates) {
  const int K = s_.horizon;
  if (H.cols() != n_ || F.cols() != n_ || static_cast<int>(u.size()) != K ||
      start_rates.size() != K * n_)
    throw std::invalid_argument("mpc: Set with sizes that do not match the formulation");
  H0_ = H;
  F0_ = F;
  u_ = u;
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(n_);
  for (int j = 0; j < K; ++j) {
    start_.segment(RateOffset(j), n_) = start_rates.segment(j * n_, n_);
    delta += s_.interval * start_rates.segment(j * n_, n_);
    start_.segment(DeltaOffset(j + 1), n_) = delta;
  }
}

void MpcFormulation::VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  lower->setConstant(nv_, -inf);
  upper->setConstant(nv_, inf);
  lower->tail(s_.horizon * n_).setConstant(-s_.rate_max);
  upper->tail(s_.horizon * n_).setConstant(s_.rate_max);
}

void MpcFormulation::ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  lower->setZero(num_constraints());
  upper->setZero(num_constraints());
}

void MpcFormulation::Predicted(const Eigen::VectorXd& x, int k, Eigen::Matrix3Xd* H,
                               Eigen::Matrix3Xd* F) const {
  if (k == 0) {
    *H = H0_;
    *F = F0_;
    return;
  }
  H->resize(3, n_);
  F->resize(3, n_);
  for (int i = 0; i < n_; ++i) {
    const double d = x[DeltaOffset(k) + i], c = std::cos(d), s = std::sin(d);
    H->col(i) = c * H0_.col(i) + s * F0_.col(i);  // eq. (3), turned by δ_i
    F->col(i) = c * F0_.col(i) - s * H0_.col(i);
  }
}

bool MpcFormulation::IndexAt(const Eigen::VectorXd& x, int k, Order order) const {
  Kinematics<kDynamic>& kin = index_ws_.kin;
  Predicted(x, k, &kin.H, &kin.F);
  kin.A.noalias() = kin.F * kin.F.transpose();
  EvaluateIndexOnKinematics<kDynamic>(s_.index, {HessianMode::kExact, 0.0}, order, &index_ws_,
                                      &index_result_);
  return std::isfinite(index_result_.value);
}

bool MpcFormulation::Objective(const Eigen::VectorXd& x, double* f,
                               Eigen::VectorXd* gradient) const {
  const int K = s_.horizon;
  if (x.size() != nv_ || !x.allFinite()) return false;
  const double scale = 1.0 / K, wu = 0.5 * s_.w_torque, wr = s_.w_rate;
  double sum = 0;
  if (gradient) gradient->setZero(nv_);
  for (int j = 0; j < K; ++j) {
    const auto r = x.segment(RateOffset(j), n_);
    sum += wr * r.squaredNorm();
    if (gradient) gradient->segment(RateOffset(j), n_) += 2 * wr * r;
    const double wj = TorqueFactor(j) * wu;
    for (int k = j; k <= j + 1; ++k) {  // the torque error at both ends of the interval
      Predicted(x, k, &Hk_, &Fk_);
      const Vec3 e = Fk_ * r - u_[j];
      sum += wj * e.squaredNorm();
      if (!gradient) continue;
      gradient->segment(RateOffset(j), n_) += 2 * wj * Fk_.transpose() * e;
      if (k == 0) continue;
      for (int i = 0; i < n_; ++i)  // ∂e/∂δ_i = −h_i(δ) r_i
        (*gradient)[DeltaOffset(k) + i] -= 2 * wj * r[i] * e.dot(Hk_.col(i));
    }
  }
  for (int k = 1; k <= K && s_.w_index > 0; ++k) {
    if (!IndexAt(x, k, gradient ? Order::kGradient : Order::kValue)) return false;
    sum += s_.w_index * index_result_.value;
    if (gradient) gradient->segment(DeltaOffset(k), n_) += s_.w_index * index_result_.gradient;
  }
  *f = scale * sum;
  if (gradient) *gradient *= scale;
  return std::isfinite(*f) && (!gradient || gradient->allFinite());
}

bool MpcFormulation::Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const {
  g->resize(num_constraints());
  for (int j = 0; j < s_.horizon; ++j) {
    auto gj = g->segment(j * n_, n_);
    gj = x.segment(DeltaOffset(j + 1), n_) - s_.interval * x.segment(RateOffset(j), n_);
    if (j >= 1) gj -= x.segment(DeltaOffset(j), n_);
  }
  return g->allFinite();
}

bool MpcFormulation::JacobianValues(const Eigen::VectorXd&, double* values) const {
  size_t p = 0;
  for (int j = 0; j < s_.horizon; ++j) {
    for (int i = 0; i < n_; ++i) {
      values[p++] = 1.0;               // ∂/∂δ_{j+1}
      if (j >= 1) values[p++] = -1.0;  // ∂/∂δ_j
      values[p++] = -s_.interval;      // ∂/∂r_j
    }
  }
  return true;
}

// wu ∇²‖e‖² of e = F(δ_k) r_j − u_j into values (k = j or j + 1).
void MpcFormulation::TorqueHessian(const Eigen::VectorXd& x, int k, int j, double wu,
                                   double* values) const {
  Predicted(x, k, &Hk_, &Fk_);
  const auto r = x.segment(RateOffset(j), n_);
  const Vec3 e = Fk_ * r - u_[j];
  const int R = RateOffset(j);
  const Eigen::MatrixXd FtF = Fk_.transpose() * Fk_;
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b <= a; ++b) Add(R + a, R + b, wu * FtF(a, b), values);
  if (k == 0) return;
  const int D = DeltaOffset(k);
  Jd_.resize(3, n_);
  for (int i = 0; i < n_; ++i) Jd_.col(i) = -r[i] * Hk_.col(i);
  const Eigen::MatrixXd DtD = Jd_.transpose() * Jd_, FtD = Fk_.transpose() * Jd_;
  for (int a = 0; a < n_; ++a) {
    for (int b = 0; b <= a; ++b)
      Add(D + a, D + b, wu * (DtD(a, b) - (a == b ? r[a] * e.dot(Fk_.col(a)) : 0.0)), values);
    for (int b = 0; b < n_; ++b)
      Add(R + a, D + b, wu * (FtD(a, b) - (a == b ? e.dot(Hk_.col(a)) : 0.0)), values);
  }
}

// σ∇²J; the constraints are linear, so the multipliers add nothing. Per interval j with
// e = F(δ_j) r_j − u_j: ∂e/∂r_i = f_i, ∂e/∂δ_i = −h_i r_i, ∂²e/∂δ_i² = −f_i r_i,
// ∂²e/∂δ_i∂r_i = −h_i, and ∇²‖e‖² = 2 JᵀJ + 2 Σ e_m ∇²e_m.
bool MpcFormulation::HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd&,
                                   double* values) const {
  const int K = s_.horizon;
  if (x.size() != nv_ || !x.allFinite()) return false;
  std::fill(values, values + hessian_.size(), 0.0);
  const double c = sigma / K, wu = s_.w_torque * c, wr = 2 * s_.w_rate * c;
  for (int j = 0; j < K; ++j) {
    const int R = RateOffset(j);
    for (int a = 0; a < n_; ++a) Add(R + a, R + a, wr, values);
    for (int k = j; k <= j + 1; ++k) TorqueHessian(x, k, j, TorqueFactor(j) * wu, values);
  }
  for (int k = 1; k <= K && s_.w_index > 0; ++k) {
    if (!IndexAt(x, k, Order::kHessian)) return false;
    const int D = DeltaOffset(k);
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b <= a; ++b)
        Add(D + a, D + b, c * s_.w_index * index_result_.hessian(a, b), values);
  }
  for (size_t p = 0; p < hessian_.size(); ++p)
    if (!std::isfinite(values[p])) return false;
  return true;
}

}  // namespace cmglab
