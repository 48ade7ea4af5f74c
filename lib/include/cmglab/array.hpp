// A CMG array: the immutable model of a cluster of single-gimbal CMGs.
//
// CMG i is defined by its fixed gimbal axis g_i and its rotor-momentum direction h_i at γ_i = 0
// (unit vectors, orthogonal). The torque direction is f_i = g_i × h_i. At gimbal angle γ_i
//   h_i(γ) = cos γ_i h_i(0) + sin γ_i f_i(0),   f_i(γ) = cos γ_i f_i(0) − sin γ_i h_i(0),
// so that ∂h_i/∂γ_i = f_i and ∂f_i/∂γ_i = −h_i (paper eq. 3).
//
//   cmglab::Array a = cmglab::MakePyramid(4, cmglab::kDefaultSkew);  // paper eqs. (1)–(2)
//   cmglab::Array b = cmglab::MakeArray("pyramid6", beta);           // by name
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cmglab {

// The paper's skew angle β = acos(1/√3) ≈ 54.7356°.
extern const double kDefaultSkew;

class Array {
 public:
  // Throws std::invalid_argument if the sizes differ, N < 3, or the axes are not orthonormal
  // pairs (tolerance 1e-12).
  Array(std::string name, Eigen::Matrix3Xd gimbal_axes, Eigen::Matrix3Xd h_at_zero);

  const std::string& name() const { return name_; }
  int size() const { return static_cast<int>(g_.cols()); }
  const Eigen::Matrix3Xd& g() const { return g_; }
  const Eigen::Matrix3Xd& h0() const { return h0_; }
  const Eigen::Matrix3Xd& f0() const { return f0_; }

 private:
  std::string name_;
  Eigen::Matrix3Xd g_, h0_, f0_;
};

// n-CMG pyramid with skew angle β (radians, 0 < β < π/2): gimbal i at azimuth φ_i = 2π(i−1)/n,
// g_i = (sβ cφ_i, sβ sφ_i, cβ), h_i(0) = (−sφ_i, cφ_i, 0). n = 4 gives paper eqs. (1)–(2).
Array MakePyramid(int n, double beta);

// Roof array of 2k CMGs (k ≥ 2): two groups of parallel gimbal axes, g = (±sβ, 0, cβ),
// the rotors of each group spread evenly in their plane at γ = 0.
Array MakeRoof(int n, double beta);

// By name: "pyramid4" (the paper's), "pyramid6", "pyramid<N>" (N ≥ 3), "roof4", "roof6", ...
// Throws std::invalid_argument naming the array for unknown names or β outside (0, π/2).
Array MakeArray(const std::string& name, double beta);

// The names MakeArray accepts, for help texts.
std::vector<std::string> ArrayNames();

}  // namespace cmglab
