// One profile type for every prescribed function of time: the commanded torque u^c of §4.2 and
// of the Monte Carlo draws, the external torque τ_e and the rate reference ω^e of §4.3, and the
// prescribed gimbal angles of the conservation tests. Per channel k = 0…channels−1,
//
// clang-format off
//   p_k(t) = c_k + Σ_j a_kj sin(ω_kj t + φ_kj) + T_k(t)
// clang-format on
//
// with an optional constant c_k, any number of sinusoids and an optional table T shared by the
// channels: rows (t_i, v_i), piecewise linear between the rows or held from one row to the next,
// held at the first / last row outside [t_0, t_last].
//
// Evaluation order (results are bit-reproducible): per channel the constant (if set), then the
// sinusoids in the order they were added, each term added to the running sum, then the table. A
// channel without a constant starts from its first term (so a single sinusoid gives exactly
// a·sin(ω t + φ)); a channel with nothing is 0.
//
//   auto u = cmglab::TorqueProfile::Paper();                   // the paper's u^c (§4.2)
//   auto e = cmglab::TorqueProfile::Constant(Vec3(0, 0, 1e-3)).AddSinusoid(0, 1e-3, 0.1, 0);
//   Vec3 v = u(2.0);                                          // 3 channels
#pragma once

#include <string>
#include <vector>

#include "cmglab/types.hpp"

namespace cmglab {

class TorqueProfile {
 public:
  struct Sinusoid {
    double amplitude = 0, frequency = 0, phase = 0;  // a, ω (rad/s), φ (rad)
  };
  enum class Interpolation { kLinear, kHold };

  TorqueProfile() : TorqueProfile(3) {}  // three channels, all zero
  // Throws std::invalid_argument unless channels ≥ 1.
  explicit TorqueProfile(int channels);

  // a_k sin(ω_k t + φ_k): one sinusoid per channel (channels = the vectors' size).
  static TorqueProfile Sinusoids(const Eigen::VectorXd& amplitude, const Eigen::VectorXd& frequency,
                                 const Eigen::VectorXd& phase);
  // The paper's u^c (§4.2): a = (1, 1, 1), ω = (1, √5, √3), φ = (1, −1, 0).
  static TorqueProfile Paper();
  static TorqueProfile Constant(const Eigen::VectorXd& value);
  // c + a sin(ω t + φ) per channel; channels with a = 0 get no sinusoid (value exactly c).
  static TorqueProfile ConstantPlusSinusoids(const Eigen::VectorXd& constant,
                                             const Eigen::VectorXd& amplitude,
                                             const Eigen::VectorXd& frequency,
                                             const Eigen::VectorXd& phase);

  // Builders; throw std::invalid_argument for a channel out of range, a non-finite number, or a
  // table whose times are not strictly increasing or whose values are not rows × channels.
  TorqueProfile& SetConstant(int channel, double value);
  TorqueProfile& AddSinusoid(int channel, double amplitude, double frequency, double phase);
  TorqueProfile& SetTable(std::vector<double> times, const Eigen::MatrixXd& values,
                          Interpolation interpolation);

  int channels() const { return static_cast<int>(terms_.size()); }
  bool has_constant(int channel) const { return has_constant_.at(channel) != 0; }
  double constant(int channel) const { return constant_.at(channel); }
  const std::vector<Sinusoid>& sinusoids(int channel) const { return terms_.at(channel); }
  bool has_table() const { return !times_.empty(); }
  // True if every value is zero at every t (no nonzero constant, amplitude or table entry).
  bool IsZero() const;

  // p(t) into out[0…channels−1].
  void Evaluate(double t, double* out) const;

  // p(t_k) at the steps t_k = k·dt of a fixed-step loop, k = 0, 1, 2, …: each sinusoid's sin and
  // cos are advanced by the angle-addition recurrence (the angle grows by ω·dt per step, two
  // products and a sum each) instead of a libm sin per term and step, and re-anchored with libm at
  // every kAnchorEvery-th step and at any k that does not follow the previous one. Between anchors
  // the recurrence's rounding adds at most 3ε per step (the rotation has norm 1 ± 2ε), and the
  // angle j·fl(ω dt) differs from Evaluate's fl(ω fl(k dt)) + φ by Evaluate's own rounding of its
  // argument, so per channel |Sequence − Evaluate(k·dt)| ≤ ε Σ|a| (4 kAnchorEvery + 2|ω t_k + φ|)
  // (tests/torque_profile_test.cpp asserts it and prints the worst drift). The constant and the
  // table are added as Evaluate adds them, in its order. One Sequence per loop (it has state); the
  // profile must outlive it.
  class Sequence {
   public:
    static constexpr long kAnchorEvery = 64;
    // Throws std::invalid_argument unless dt is finite and positive.
    Sequence(const TorqueProfile& profile, double dt);
    // p(k·dt) into out[0…channels−1].
    void Evaluate(long k, double* out);

   private:
    struct Term {
      double amplitude, sin, cos, sin_step, cos_step;
    };
    // A channel's terms are terms_[begin, end); its constant is copied from the profile, so a
    // step reads one flat array (the profile's vectors of vectors cost more than the recurrence).
    struct Channel {
      size_t begin, end;
      double constant;
      bool has_constant;
    };
    void Anchor(long k);
    const TorqueProfile& profile_;
    double dt_;
    long last_ = -2;
    bool has_table_;
    std::vector<Term> terms_;  // every sinusoid, channel by channel in the profile's order
    std::vector<Channel> channels_;
  };
  // p(t) of a three-channel profile (torques, rates); throws std::logic_error for any other.
  Vec3 operator()(double t) const;
  // Exact first and second time derivatives (constants drop out; a linear table contributes its
  // slope, 0 at and beyond the ends, and no second derivative; a held table contributes 0).
  void Derivatives(double t, double* rate, double* accel) const;
  // acc[k] += ∫₀ᵗ p_k: c_k t, then per sinusoid (a/ω)(cos φ − cos(ω t + φ)) (a t sin φ for ω = 0),
  // each added to acc[k] in order, then the table's integral.
  void AccumulateIntegral(double t, double* acc) const;
  // acc[k] += an upper bound of |p_k(t)| over all t: |c_k|, then each |a_kj| in order, then the
  // largest |table value| of the channel.
  void AccumulateBound(double* acc) const;

 private:
  void CheckChannel(int channel) const;
  double TableValue(int channel, double t) const;
  // p_k(t) in the evaluation order above from a channel's parts: the constant if has_constant,
  // term(m) = a_km sin(ω_km t + φ_km) for m < n, then table() if has_table (Evaluate and
  // Sequence::Evaluate differ only in how they get the sine).
  template <class Term, class Table>
  static double SumChannel(bool has_constant, double constant, size_t n, bool has_table,
                           Term&& term, Table&& table);
  double TableSlope(int channel, double t) const;
  double TableIntegral(int channel, double t) const;

  std::vector<std::vector<Sinusoid>> terms_;  // [channel]
  std::vector<double> constant_;
  std::vector<char> has_constant_;
  std::vector<double> times_;
  Eigen::MatrixXd values_;  // rows × channels
  Interpolation interpolation_ = Interpolation::kLinear;
};

}  // namespace cmglab
