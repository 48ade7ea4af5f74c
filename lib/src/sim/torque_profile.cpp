#include "cmglab/sim/torque_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cmglab {

namespace {
void RequireFinite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string("torque profile: non-finite ") + what);
}
void RequireSize(const Eigen::VectorXd& v, Eigen::Index n, const char* what) {
  if (v.size() != n)
    throw std::invalid_argument(std::string("torque profile: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
}
}  // namespace

TorqueProfile::TorqueProfile(int channels) {
  if (channels < 1)
    throw std::invalid_argument("torque profile: needs at least one channel (got " +
                                std::to_string(channels) + ")");
  terms_.resize(channels);
  constant_.assign(channels, 0.0);
  has_constant_.assign(channels, 0);
}

TorqueProfile TorqueProfile::Sinusoids(const Eigen::VectorXd& amplitude,
                                       const Eigen::VectorXd& frequency,
                                       const Eigen::VectorXd& phase) {
  const Eigen::Index n = amplitude.size();
  RequireSize(frequency, n, "frequency");
  RequireSize(phase, n, "phase");
  TorqueProfile p(static_cast<int>(n));
  for (int k = 0; k < n; ++k) p.AddSinusoid(k, amplitude[k], frequency[k], phase[k]);
  return p;
}

TorqueProfile TorqueProfile::Paper() {
  return Sinusoids(Vec3(1, 1, 1), Vec3(1, std::sqrt(5.0), std::sqrt(3.0)), Vec3(1, -1, 0));
}

TorqueProfile TorqueProfile::Constant(const Eigen::VectorXd& value) {
  TorqueProfile p(static_cast<int>(value.size()));
  for (int k = 0; k < value.size(); ++k) p.SetConstant(k, value[k]);
  return p;
}

TorqueProfile TorqueProfile::ConstantPlusSinusoids(const Eigen::VectorXd& constant,
                                                   const Eigen::VectorXd& amplitude,
                                                   const Eigen::VectorXd& frequency,
                                                   const Eigen::VectorXd& phase) {
  RequireSize(amplitude, constant.size(), "amplitude");
  TorqueProfile p = Constant(constant);
  RequireSize(frequency, constant.size(), "frequency");
  RequireSize(phase, constant.size(), "phase");
  for (int k = 0; k < constant.size(); ++k)
    if (amplitude[k] != 0) p.AddSinusoid(k, amplitude[k], frequency[k], phase[k]);
  return p;
}

void TorqueProfile::CheckChannel(int channel) const {
  if (channel < 0 || channel >= channels())
    throw std::invalid_argument("torque profile: channel " + std::to_string(channel) +
                                " out of range [0, " + std::to_string(channels()) + ")");
}

TorqueProfile& TorqueProfile::SetConstant(int channel, double value) {
  CheckChannel(channel);
  RequireFinite(value, "constant");
  constant_[channel] = value;
  has_constant_[channel] = 1;
  return *this;
}

TorqueProfile& TorqueProfile::AddSinusoid(int channel, double amplitude, double frequency,
                                          double phase) {
  CheckChannel(channel);
  RequireFinite(amplitude, "amplitude");
  RequireFinite(frequency, "frequency");
  RequireFinite(phase, "phase");
  terms_[channel].push_back({amplitude, frequency, phase});
  return *this;
}

TorqueProfile& TorqueProfile::SetTable(std::vector<double> times, const Eigen::MatrixXd& values,
                                       Interpolation interpolation) {
  if (times.empty()) throw std::invalid_argument("torque profile: the table has no row");
  if (values.rows() != static_cast<Eigen::Index>(times.size()) || values.cols() != channels())
    throw std::invalid_argument("torque profile: table values are " +
                                std::to_string(values.rows()) + " x " +
                                std::to_string(values.cols()) + ", expected " +
                                std::to_string(times.size()) + " x " + std::to_string(channels()));
  for (size_t i = 0; i < times.size(); ++i) {
    RequireFinite(times[i], "table time");
    if (i > 0 && !(times[i] > times[i - 1]))
      throw std::invalid_argument("torque profile: table times must increase strictly (row " +
                                  std::to_string(i) + ")");
  }
  if (!values.allFinite()) throw std::invalid_argument("torque profile: non-finite table value");
  times_ = std::move(times);
  values_ = values;
  interpolation_ = interpolation;
  return *this;
}

bool TorqueProfile::IsZero() const {
  for (int k = 0; k < channels(); ++k) {
    if (constant_[k] != 0) return false;
    for (const Sinusoid& s : terms_[k])
      if (s.amplitude != 0) return false;
  }
  return !has_table() || values_.isZero(0);
}

// Row i with times_[i] ≤ t < times_[i + 1] (t inside the table's span).
namespace {
size_t Segment(const std::vector<double>& times, double t) {
  return static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
}
}  // namespace

double TorqueProfile::TableValue(int k, double t) const {
  if (t <= times_.front()) return values_(0, k);
  if (t >= times_.back()) return values_(values_.rows() - 1, k);
  const size_t i = Segment(times_, t);
  if (interpolation_ == Interpolation::kHold) return values_(i, k);
  const double s = (t - times_[i]) / (times_[i + 1] - times_[i]);
  return values_(i, k) + s * (values_(i + 1, k) - values_(i, k));
}

double TorqueProfile::TableSlope(int k, double t) const {
  if (interpolation_ == Interpolation::kHold || t <= times_.front() || t >= times_.back()) return 0;
  const size_t i = Segment(times_, t);
  return (values_(i + 1, k) - values_(i, k)) / (times_[i + 1] - times_[i]);
}

// ∫ from times_[0] to t of the table (negative below times_[0], where the table is held).
double TorqueProfile::TableIntegral(int k, double t) const {
  if (t <= times_.front()) return values_(0, k) * (t - times_.front());
  double sum = 0;
  for (size_t i = 0; i + 1 < times_.size() && times_[i] < t; ++i) {
    const double end = std::min(t, times_[i + 1]), h = end - times_[i];
    sum += interpolation_ == Interpolation::kHold
               ? values_(i, k) * h
               : h * (values_(i, k) + 0.5 * (TableValue(k, end) - values_(i, k)));
  }
  if (t > times_.back()) sum += values_(values_.rows() - 1, k) * (t - times_.back());
  return sum;
}

template <class Term, class Table>
double TorqueProfile::SumChannel(bool has_constant, double constant, size_t n, bool has_table,
                                 Term&& term, Table&& table) {
  bool started = has_constant;
  double v = started ? constant : 0.0;
  for (size_t m = 0; m < n; ++m) {
    const double x = term(m);
    v = started ? v + x : x;
    started = true;
  }
  if (has_table) {
    const double x = table();
    v = started ? v + x : x;
  }
  return v;
}

void TorqueProfile::Evaluate(double t, double* out) const {
  for (int k = 0; k < channels(); ++k) {
    const std::vector<Sinusoid>& terms = terms_[k];
    out[k] = SumChannel(
        has_constant_[k] != 0, constant_[k], terms.size(), has_table(),
        [&](size_t m) {
          return terms[m].amplitude * std::sin(terms[m].frequency * t + terms[m].phase);
        },
        [&] { return TableValue(k, t); });
  }
}

TorqueProfile::Sequence::Sequence(const TorqueProfile& profile, double dt)
    : profile_(profile), dt_(dt), has_table_(profile.has_table()) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("torque profile sequence: dt must be a positive number");
  for (int c = 0; c < profile.channels(); ++c) {
    const size_t begin = terms_.size();
    for (const Sinusoid& s : profile.terms_[c]) {
      const double step = s.frequency * dt;
      terms_.push_back({s.amplitude, 0.0, 1.0, std::sin(step), std::cos(step)});
    }
    channels_.push_back(
        {begin, terms_.size(), profile.constant_[c], profile.has_constant_[c] != 0});
  }
}

// sin and cos of ω t_k + φ from libm, the argument formed as Evaluate forms it.
void TorqueProfile::Sequence::Anchor(long k) {
  const double t = k * dt_;
  size_t j = 0;
  for (const auto& channel : profile_.terms_)
    for (const Sinusoid& s : channel) {
      const double x = s.frequency * t + s.phase;
      terms_[j].sin = std::sin(x);
      terms_[j].cos = std::cos(x);
      ++j;
    }
}

void TorqueProfile::Sequence::Evaluate(long k, double* out) {
  if (k != last_ + 1 || k % kAnchorEvery == 0) {
    Anchor(k);
  } else {
    // sin(θ + δ) = sin θ cos δ + cos θ sin δ, cos(θ + δ) = cos θ cos δ − sin θ sin δ.
    for (Term& term : terms_) {
      const double s = term.sin * term.cos_step + term.cos * term.sin_step;
      term.cos = term.cos * term.cos_step - term.sin * term.sin_step;
      term.sin = s;
    }
  }
  last_ = k;
  const double t = k * dt_;
  for (size_t c = 0; c < channels_.size(); ++c) {
    const Channel& ch = channels_[c];
    const Term* terms = terms_.data() + ch.begin;
    out[c] = SumChannel(
        ch.has_constant, ch.constant, ch.end - ch.begin, has_table_,
        [&](size_t m) { return terms[m].amplitude * terms[m].sin; },
        [&] { return profile_.TableValue(static_cast<int>(c), t); });
  }
}

Vec3 TorqueProfile::operator()(double t) const {
  if (channels() != 3)
    throw std::logic_error("torque profile: a Vec3 asked of a " + std::to_string(channels()) +
                           "-channel profile");
  Vec3 v;
  Evaluate(t, v.data());
  return v;
}

void TorqueProfile::Derivatives(double t, double* rate, double* accel) const {
  for (int k = 0; k < channels(); ++k) {
    bool started = false;
    double r = 0, a = 0;
    for (const Sinusoid& s : terms_[k]) {
      const double x = s.frequency * t + s.phase, w = s.frequency;
      const double dr = s.amplitude * w * std::cos(x), da = -s.amplitude * w * w * std::sin(x);
      r = started ? r + dr : dr;
      a = started ? a + da : da;
      started = true;
    }
    if (has_table()) r += TableSlope(k, t);
    rate[k] = r;
    accel[k] = a;
  }
}

void TorqueProfile::AccumulateIntegral(double t, double* acc) const {
  for (int k = 0; k < channels(); ++k) {
    if (has_constant_[k]) acc[k] += constant_[k] * t;
    for (const Sinusoid& s : terms_[k])
      acc[k] += s.frequency > 0 ? s.amplitude / s.frequency *
                                      (std::cos(s.phase) - std::cos(s.frequency * t + s.phase))
                : s.frequency < 0 ? s.amplitude / s.frequency *
                                        (std::cos(s.phase) - std::cos(s.frequency * t + s.phase))
                                  : s.amplitude * t * std::sin(s.phase);
    if (has_table()) acc[k] += TableIntegral(k, t) - TableIntegral(k, 0);
  }
}

void TorqueProfile::AccumulateBound(double* acc) const {
  for (int k = 0; k < channels(); ++k) {
    acc[k] += std::abs(constant_[k]);
    for (const Sinusoid& s : terms_[k]) acc[k] += std::abs(s.amplitude);
    if (has_table()) acc[k] += values_.col(k).cwiseAbs().maxCoeff();
  }
}

}  // namespace cmglab
