// Receding-horizon steering (`mpc`): the gimbal rates of K control intervals of length h,
// optimised with look-ahead, as a Formulation (cmglab/steering/formulation.hpp) any registered
// formulation solver can minimise. docs/solvers.md#the-mpc-formulation.
//
// Variables (multiple shooting), relative to the current angles γ (δ_0 = 0):
//   x = (δ_1, …, δ_K, r_0, …, r_{K−1}),  δ_k = γ_k − γ ∈ ℝⁿ,  r_j = γ̇_j ∈ ℝⁿ held over interval j
// Constraints (linear, constant Jacobian): δ_{j+1} − δ_j − h r_j = 0, j = 0…K−1.
// Bounds: |r_j,i| ≤ rate_max; δ free.
// Cost (mean over the intervals, so the weights do not scale with K):
//   J = (1/K) Σ_j [ (c_j w_u/2)(‖F(γ + δ_j) r_j − u_j‖² + ‖F(γ + δ_{j+1}) r_j − u_j‖²)
//                   + w_V V(γ + δ_{j+1}) + w_r ‖r_j‖² ],   c_j = ρʲ (j ≥ 1), c_0 = w_u0
// The torque error at both ends of an interval (the trapezoid rule for its mean square): held
// rates drift off u as the gimbals turn, and the start of the interval alone would not see it.
// F(γ + δ) is predicted from the current columns by eq. (3): column i turns by δ_i, f_i(δ) =
// cos δ_i f_i − sin δ_i h_i, h_i(δ) = cos δ_i h_i + sin δ_i f_i, so ∂f_i/∂δ_i = −h_i(δ),
// ∂h_i/∂δ_i = f_i(δ) — exact, and no array model is needed. V is the configured index with its
// exact gradient and Hessian (HessianMode::kExact).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab {

struct MpcSettings {
  int horizon = 20;        // K ≥ 1
  double interval = 0.05;  // h > 0, s
  double w_torque = 1.0;   // w_u ≥ 0
  double w_index = 1e-3;   // w_V ≥ 0
  double w_rate = 1e-4;    // w_r ≥ 0
  double w_first = 1.0;    // w_u0 ≥ 0: factor on w_u in the first interval (the one applied)
  double discount = 1.0;   // ρ ∈ (0, 1]: factor ρʲ on w_u in interval j
  double rate_max = 2.0;   // > 0, rad/s
  IndexId index = IndexId::kV3;
  // Throws std::invalid_argument naming the first bad field (K < 1, h ≤ 0, a NaN, …).
  void Validate() const;
};

class MpcFormulation final : public Formulation {
 public:
  // Throws std::invalid_argument for invalid settings or n < 1.
  MpcFormulation(const MpcSettings& settings, int n);

  // The data of one solve: the columns h_i, f_i at the current γ, the commands u_0…u_{K−1} and
  // the start's rates (K·n, interval after interval; the start's δ follow from them).
  void Set(const Eigen::Matrix3Xd& H, const Eigen::Matrix3Xd& F, const std::vector<Vec3>& u,
           const Eigen::VectorXd& start_rates);

  const MpcSettings& settings() const { return s_; }
  int n() const { return n_; }
  int DeltaOffset(int k) const { return (k - 1) * n_; }          // δ_k, k = 1…K
  int RateOffset(int j) const { return (s_.horizon + j) * n_; }  // r_j, j = 0…K−1

  std::string name() const override { return "mpc (K = " + std::to_string(s_.horizon) + ")"; }
  int num_variables() const override { return 2 * s_.horizon * n_; }
  int num_constraints() const override { return s_.horizon * n_; }
  void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;
  void ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;
  void StartingPoint(Eigen::VectorXd* x) const override { *x = start_; }
  bool Objective(const Eigen::VectorXd& x, double* f, Eigen::VectorXd* gradient) const override;
  bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) const override;
  const std::vector<SparseEntry>& JacobianStructure() const override { return jacobian_; }
  bool JacobianValues(const Eigen::VectorXd& x, double* values) const override;
  bool LinearConstraints() const override { return true; }
  const std::vector<SparseEntry>& HessianStructure() const override { return hessian_; }
  bool HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                     double* values) const override;

 private:
  void BuildStructures();
  // The columns at γ + δ_k (k = 0: the current ones) into H, F.
  void Predicted(const Eigen::VectorXd& x, int k, Eigen::Matrix3Xd* H, Eigen::Matrix3Xd* F) const;
  // V at γ + δ_k (k ≥ 1) with gradient/Hessian as `order` asks, into index_result_.
  bool IndexAt(const Eigen::VectorXd& x, int k, Order order) const;
  void TorqueHessian(const Eigen::VectorXd& x, int k, int j, double wu, double* values) const;
  double TorqueFactor(int j) const { return j == 0 ? s_.w_first : std::pow(s_.discount, j); }
  // values[position of (row, col)] += v, row ≥ col.
  void Add(int row, int col, double v, double* values) const {
    values[position_[row * nv_ + col]] += v;
  }

  MpcSettings s_;
  int n_ = 0, nv_ = 0;
  Eigen::Matrix3Xd H0_, F0_;
  std::vector<Vec3> u_;
  Eigen::VectorXd start_;
  std::vector<SparseEntry> jacobian_, hessian_;
  std::vector<int> position_;  // nv × nv: the Hessian entry of (row, col), row ≥ col, or −1
  // Scratch of the evaluations (one formulation serves one solver at a time).
  mutable Eigen::Matrix3Xd Hk_, Fk_, Jd_;
  mutable IndexWorkspace<kDynamic> index_ws_;
  mutable IndexResult<kDynamic> index_result_;
};

}  // namespace cmglab
