// dsea: directional singularity escape and avoidance (D. Valk, A. Berry, H. Vallery, "Directional
// Singularity Escape and Avoidance for Single-Gimbal Control Moment Gyroscopes", JGCD 41(5),
// 2018; docs/steering.md#dsea). Equation numbers below are that paper's.
//
// In cmglab's units (u = τ_r / h, the torque over the rotor momentum, so u = F γ̇):
//   α = σ_min² exp(η (σ_min² − σ_3²))                 damping of the smallest singular direction
//   F° = Fᵀ (F Fᵀ + α u_3 u_3ᵀ)⁻¹                      the singular-direction-avoidance inverse
//   γ̇ = F° u + (I − F° F) γ̇_s                          eqs. (38)–(44)
// with γ̇_s the perturbation rates of the anti-saturated gimbals I = {i : h_iᵀu < 0} (Algorithm 1):
//   |γ̇_s,i| = d0 (‖u‖/u_max)^ζ (h_iᵀu)² ‖(I − Z) Uᵀ u‖ / (‖u‖³ + u_min³)             eq. (46)
//   at the reference-aligned singularity, where f_i = −(g_i × u)/‖g_i × u‖:
//   |γ̇_s,i|_RA = d0 (‖u‖/u_max)^ζ ‖u‖ (uᵀu − (g_iᵀu)²) / (‖u‖³ + u_min³)             eq. (47)
//   Z = diag(σ_j² / (σ_j² + κ_j)), κ_j = σ_acp² exp(η (σ_acp² − σ_j²))   (the tracking index)
// and the signs θ_i = ±1 minimising ‖Σ_i f_i,RA θ_i |γ̇_s,i|_RA‖ (the torque the perturbation would
// make at that singularity), tried in binary order with the first anti-saturated gimbal as the
// most significant digit and digit 0 as +1 (the authors' de2bi/flipud enumeration; the first strict
// minimum wins). Algorithm 2 (anti-chattering): keep the previous θ while I is unchanged and the
// cost moved by less than u_min; otherwise take θ or −θ, whichever is closer to the previous
// perturbation rates (−θ on a tie, as on the first activation: the authors' strict comparison).
// θ and the previous rates are the law's run state (SteerWorkspace::law_state); a step with
// ‖u‖ < u_min or no anti-saturated gimbal (or more than 16: the search is 2^m) has γ̇_s = 0 and
// resets them.
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

#include "laws_internal.hpp"

namespace cmglab::internal {

namespace {

struct DseaParams {
  double sigma_acp, sigma_min, eta, d0, zeta, u_min, u_max;
  explicit DseaParams(const LawOptions& o)
      : sigma_acp(LawParameterValue(o, "sigma_acp")),
        sigma_min(LawParameterValue(o, "sigma_min")),
        eta(LawParameterValue(o, "eta")),
        d0(LawParameterValue(o, "d0")),
        zeta(LawParameterValue(o, "zeta")),
        u_min(LawParameterValue(o, "u_min")),
        u_max(LawParameterValue(o, "u_max")) {}
};

template <int N>
struct DseaState final : LawState {
  VecN<N> theta, previous;  // θ of the last active step and its perturbation rates
  explicit DseaState(int n) : theta(VecN<N>::Zero(n)), previous(VecN<N>::Zero(n)) {}
};

// The perturbation rates γ̇_s of Algorithms 1 and 2 (zero and state reset when inactive).
template <int N>
VecN<N> PerturbationRates(const DseaParams& p, const Kinematics<N>& k, const Mat3& U,
                          const Vec3& s2, const Vec3& u, DseaState<N>* st) {
  const int n = static_cast<int>(k.F.cols());
  VecN<N> none = VecN<N>::Zero(n);
  const double un = u.norm();
  std::array<int, 16> anti;  // no allocation per step
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (k.H.col(i).dot(u) < 0 && m++ < 16) anti[m - 1] = i;
  if (!(un >= p.u_min) || m == 0 || m > 16) {
    st->theta.setZero();
    st->previous.setZero();
    return none;
  }
  Vec3 z;
  for (int j = 0; j < 3; ++j) {
    const double kappa =
        p.sigma_acp * p.sigma_acp * std::exp(p.eta * (p.sigma_acp * p.sigma_acp - s2[j]));
    z[j] = s2[j] / (s2[j] + kappa);
  }
  const Vec3 w = U.transpose() * u;
  const double track = (w.array() * (1.0 - z.array())).matrix().norm();
  const double scale =
      p.d0 * std::pow(un / p.u_max, p.zeta) / (un * un * un + std::pow(p.u_min, 3));
  VecN<N> mag = none, ra_mag = none;
  Mat3N<N> ra_f = Mat3N<N>::Zero(3, n);
  for (int q = 0; q < m; ++q) {
    const int i = anti[q];
    const Vec3 g = k.H.col(i).cross(k.F.col(i));  // gimbal axis g = h × f (f = g × h)
    const Vec3 b = g.cross(u);
    const double hu = k.H.col(i).dot(u), gu = g.dot(u);
    if (!(b.norm() > 1e-12 * un)) continue;  // u along g_i: no reference-aligned singularity
    ra_f.col(i) = -b / b.norm();
    mag[i] = scale * hu * hu * track;
    ra_mag[i] = scale * un * (un * un - gu * gu);
  }
  auto cost = [&](const VecN<N>& theta) { return (ra_f * theta.cwiseProduct(ra_mag)).norm(); };
  VecN<N> best = none, theta = none;
  double best_cost = std::numeric_limits<double>::infinity();
  for (long code = 0; code < (1L << m); ++code) {
    for (int q = 0; q < m; ++q) theta[anti[q]] = ((code >> (m - 1 - q)) & 1) ? -1.0 : 1.0;
    const double c = cost(theta);
    if (c < best_cost) best_cost = c, best = theta;
  }
  bool same_set = true;
  for (int i = 0; i < n; ++i) same_set &= (st->theta[i] != 0) == (best[i] != 0);
  VecN<N> chosen;
  if (same_set && std::abs(best_cost - cost(st->theta)) < p.u_min) {
    chosen = st->theta;
  } else {
    const VecN<N> c = best.cwiseProduct(mag);
    chosen = (c - st->previous).norm() < (c + st->previous).norm() ? best : VecN<N>(-best);
  }
  const VecN<N> rates = chosen.cwiseProduct(mag);
  st->theta = chosen;
  st->previous = rates;
  return rates;
}

template <int N>
class DseaLaw final : public SteeringLaw<N> {
 public:
  explicit DseaLaw(const LawOptions& o) : SteeringLaw<N>(o), p_(o) {}

 protected:
  bool Rates(const Vec3& u, double, SteerWorkspace<N>* ws, SteerResult<N>* out) const override {
    const auto& k = ws->index.kin;
    const int n = static_cast<int>(k.F.cols());
    auto* st = dynamic_cast<DseaState<N>*>(ws->law_state.get());
    if (!st || st->theta.size() != n) {
      ws->law_state.Reset(std::make_unique<DseaState<N>>(n));
      st = static_cast<DseaState<N>*>(ws->law_state.get());
    }
    Eigen::SelfAdjointEigenSolver<Mat3> es(k.A);  // ascending: column 0 is u_3
    const Mat3& U = es.eigenvectors();
    const Vec3 s2 = es.eigenvalues().cwiseMax(0.0);
    const double alpha =
        p_.sigma_min * p_.sigma_min * std::exp(p_.eta * (p_.sigma_min * p_.sigma_min - s2[0]));
    out->diagnostics.sr_lambda = alpha;
    const VecN<N> s = PerturbationRates<N>(p_, k, U, s2, u, st);
    Vec3 x;
    if (!SolveSymmetric3(k.A + alpha * U.col(0) * U.col(0).transpose(), u - k.F * s, &x)) {
      out->rates = PseudoInverseRates<N>(k.F, u);
      out->diagnostics.fallback = true;
      return false;
    }
    // F° (u − F γ̇_s) + γ̇_s = F° u + (I − F° F) γ̇_s
    out->rates.noalias() = k.F.transpose() * x;
    out->rates += s;
    return false;
  }

 private:
  DseaParams p_;
};

}  // namespace

template <int N>
std::unique_ptr<SteeringLaw<N>> MakeDseaLaw(const LawOptions& options) {
  return std::make_unique<DseaLaw<N>>(options);
}
CMGLAB_INSTANTIATE_LAW(MakeDseaLaw)

// The parameters of DSEA, with the paper's Table 3 values as defaults; the torque thresholds in
// cmglab's units (torque / rotor momentum): the paper's τ_min = 0.001 N m and τ_max = 10 N m over
// its h = 10 N m s.
std::vector<LawParameter> DseaParameters() {
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"sigma_acp", 0.75, 0.0, inf, "",
       "sigma_acp: the singular value above which the tracking index counts a direction as able to "
       "make torque"},
      {"sigma_min", 0.25, 0.0, inf, "",
       "sigma_min: the damping alpha of the smallest singular direction is sigma_min^2 where "
       "sigma_3 = sigma_min"},
      {"eta", 10.0, 0.0, inf, "",
       "eta: sharpness of the exponential switches of alpha and the tracking index"},
      {"d0", 3.0, 0.0, inf, "rad/s", "d0 of eqs. (46)-(47): perturbation rate scale"},
      {"zeta", 0.5, 0.0, inf, "",
       "zeta of eqs. (46)-(47): exponent of the torque ratio norm(u) / u_max"},
      {"u_min", 1e-4, 0.0, inf, "1/s",
       "tau_min / h: torque below which the perturbation is off (also Algorithm 2's threshold)"},
      {"u_max", 1.0, 1e-300, inf, "1/s",
       "tau_max / h: the torque at which the perturbation scale reaches d0"},
  };
}

}  // namespace cmglab::internal
