// No NaN anywhere (docs/steering.md, "Numerical safeguards"; law.hpp "a law never returns a
// non-finite rate"): every index of the registry (both Hessian modes, limiter off and on) and every
// law of the registry, at 10⁵ states of the paper's pyramid (fixed-size path) — half uniformly
// random, half constructed singular or near-singular — and at fewer states of pyramid6 and roof4
// (dynamic-size path). +∞ is accepted only where docs/steering.md documents it: the value of V1–V3
// and the condition number at an exact singularity (the `singular` flag set).
//
// Singular states: for a unit u, f_i(γ)ᵀu = 0 for every CMG makes u orthogonal to the range of F,
// so σ3 = 0. With f_i(γ) = cos γ f0_i − sin γ h0_i (eq. 3),
//   f_i(γ)ᵀu = cos γ (f0_iᵀu) − sin γ (h0_iᵀu) = 0  ⇔  γ = atan2(f0_iᵀu, h0_iᵀu) (+ π),
// two solutions per gimbal (any γ if u ∥ g_i). Near-singular states add a perturbation of size
// 10^−k, k uniform in [1, 14].
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cmglab/steering/law.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One state: the gimbal angles, a commanded torque, a time, and how it was made.
template <int N>
struct State {
  VecN<N> gamma;
  Vec3 u;
  double t = 0;
  bool exact_singular = false;
};

// γ_i with f_i(γ)ᵀu = 0, choosing one of the two roots at random per gimbal.
template <int N>
VecN<N> SingularGamma(const ArrayModel<N>& m, const Vec3& u, std::mt19937_64& rng) {
  std::bernoulli_distribution flip(0.5);
  VecN<N> g(m.size());
  for (int i = 0; i < m.size(); ++i) {
    g[i] = std::atan2(m.f0.col(i).dot(u), m.h0.col(i).dot(u));
    if (flip(rng)) g[i] += kPi;
  }
  return g;
}

// count/2 uniform random states, count/2 constructed singular states (a quarter exact, three
// quarters perturbed by 10^−k), then every angle combination of the lattice kπ/2 (repeated
// singular values, e.g. γ = 0, and the classic singular sets).
template <int N>
std::vector<State<N>> MakeStates(const ArrayModel<N>& m, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi), time(0.0, 100.0), expo(1.0, 14.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = m.size();
  std::vector<State<N>> v;
  v.reserve(count + 256);
  for (int k = 0; k < count; ++k) {
    State<N> s;
    s.t = time(rng);
    s.u = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    s.gamma.resize(n);
    if (k < count / 2) {
      for (int i = 0; i < n; ++i) s.gamma[i] = angle(rng);
      s.u *= std::exp(normal(rng));  // torque magnitudes over a few orders
    } else {
      s.gamma = SingularGamma(m, s.u, rng);  // u is the singular direction: the hardest command
      s.exact_singular = (k % 4 == 0);
      if (!s.exact_singular) {
        const double size = std::pow(10.0, -expo(rng));
        for (int i = 0; i < n; ++i) s.gamma[i] += size * normal(rng);
      }
    }
    v.push_back(s);
  }
  const int lattice = (n <= 4) ? 1 << (2 * n) : 0;  // 4^n combinations of {0, π/2, π, −π/2}
  for (int c = 0; c < lattice; ++c) {
    State<N> s;
    s.gamma.resize(n);
    for (int i = 0; i < n; ++i) s.gamma[i] = ((c >> (2 * i)) & 3) * kPi / 2;
    s.u = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    v.push_back(s);
  }
  return v;
}

std::string Where(const std::string& what, const Eigen::MatrixXd& gamma) {
  std::ostringstream os;
  os.precision(17);
  os << what << " at gamma = [" << gamma.transpose() << "]";
  return os.str();
}

// No NaN, no −∞; +∞ only if `inf_ok`.
bool Ok(double x, bool inf_ok) { return std::isfinite(x) || (inf_ok && x == kInf); }

struct Counts {
  long evaluations = 0, singular = 0, infinite = 0, fallback = 0;
};

// The per-state conditioning diagnostic (what `cmglab eval` reports for every index): κ = +∞
// only where σ3 reads 0.
template <int N>
void CheckConditioning(const ArrayModel<N>& m, const std::vector<State<N>>& states) {
  IndexWorkspace<N> ws;
  IndexResult<N> r;
  for (const State<N>& s : states) {
    ComputeKinematics(m, s.gamma, &ws.kin);
    ComputeConditioning<N>(&ws, &r);
    if (!r.singular_values.allFinite() || !std::isfinite(r.det) ||
        !Ok(r.condition_number, r.singular_values[2] == 0.0)) {
      ADD_FAILURE() << Where("ComputeConditioning on " + m.name, s.gamma) << ": sigma ["
                    << r.singular_values.transpose() << "], det " << r.det << ", kappa "
                    << r.condition_number;
      return;
    }
  }
}

// Every index of the registry at every state; its Hessian mode and limiter setting cycle with the
// state, so each of the 28 (index, mode, limiter) configurations meets a quarter of the states of
// every kind.
template <int N>
void CheckIndices(const ArrayModel<N>& m, const std::vector<State<N>>& states, Counts* c) {
  IndexWorkspace<N> ws;
  IndexResult<N> r;
  const std::vector<IndexInfo>& indices = AllIndices();
  for (std::size_t k = 0; k < states.size(); ++k) {
    const State<N>& s = states[k];
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const IndexInfo& info = indices[i];
      const std::size_t config = (k + i) % 4;
      const IndexOptions opt{config & 1 ? HessianMode::kPaper : HessianMode::kExact,
                             config & 2 ? 0.1 : 0.0};
      r.singular_values.setZero();  // σ, κ are filled by the σ-based indices only: none stale
      r.condition_number = 0;
      EvaluateIndex<N>(info.id, opt, m, s.gamma, Order::kHessian, &ws, &r);
      ++c->evaluations;
      c->singular += r.singular;
      c->infinite += std::isinf(r.value);
      // +∞ value: only an infinite index (V1–V3), only at a flagged singularity.
      const bool ok = Ok(r.value, info.infinite && r.singular) && r.gradient.allFinite() &&
                      r.hessian.allFinite() && r.singular_values.allFinite() &&
                      std::isfinite(r.det) && Ok(r.condition_number, r.singular) &&
                      std::isfinite(r.limiter_quantity) && std::isfinite(r.epsilon);
      if (!ok) {
        ADD_FAILURE() << Where(std::string(info.name) + " " + ToString(opt.hessian) + " th " +
                                   std::to_string(opt.limiter_threshold) + " on " + m.name,
                               s.gamma)
                      << ": value " << r.value << ", gradient [" << r.gradient.transpose()
                      << "], hessian\n"
                      << r.hessian << "\nsigma [" << r.singular_values.transpose() << "], det "
                      << r.det << ", kappa " << r.condition_number << ", J " << r.limiter_quantity
                      << ", eps " << r.epsilon << ", singular " << r.singular;
        return;  // one report is enough
      }
    }
  }
}

// Every law of the registry; `lee` cycles through every index, both Hessian modes, limiter and
// eigenvalue floor off/on, and a rate limit, so each variant meets states of every kind.
std::vector<LawOptions> LawVariants() {
  std::vector<LawOptions> v;
  for (const std::string& law : SteeringLawNames()) {
    if (FindSteeringLaw(law)->takes_backend) continue;  // mpc needs a solver: tests/solvers/
    if (law != "lee") {
      LawOptions o;
      o.law = law;
      v.push_back(o);
      o.rate_limit = 0.5;
      v.push_back(o);
      continue;
    }
    for (const IndexInfo& info : AllIndices())
      for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper})
        for (int flags = 0; flags < 4; ++flags) {
          LawOptions o;
          o.law = law;
          o.index = info.id;
          o.hessian = mode;
          o.limiter_threshold = (flags & 1) ? 0.1 : 0.0;
          o.b_eigenvalue_floor = (flags & 2) != 0;
          v.push_back(o);
        }
  }
  return v;
}

template <int N>
void CheckLaws(const ArrayModel<N>& m, const std::vector<State<N>>& states, Counts* c) {
  SteerWorkspace<N> ws;
  SteerResult<N> r;
  IndexWorkspace<N> iws;
  IndexResult<N> ir;
  const std::vector<LawOptions> variants = LawVariants();
  std::vector<std::unique_ptr<SteeringLaw<N>>> laws;
  for (const LawOptions& o : variants) laws.push_back(MakeSteeringLaw<N>(o));
  // Each law sees every state (the others with a rate limit at every other one); lee's variants
  // share the states round-robin.
  std::vector<std::size_t> lee_slot(variants.size(), 0);
  std::size_t lee_variants = 0;
  for (std::size_t l = 0; l < variants.size(); ++l)
    if (variants[l].law == "lee") lee_slot[l] = lee_variants++;
  for (std::size_t s = 0; s < states.size(); ++s) {
    for (std::size_t l = 0; l < laws.size(); ++l) {
      const LawOptions& o = variants[l];
      const bool lee = o.law == "lee";
      if (lee && (s % lee_variants) != lee_slot[l]) continue;
      if (!lee && (o.rate_limit > 0) != (s % 2 == 1)) continue;  // odd states: rate limit on
      const State<N>& st = states[s];
      laws[l]->Compute(m, st.gamma, st.u, st.t, &ws, &r);
      ++c->evaluations;
      c->fallback += r.diagnostics.fallback;
      const bool sing = r.diagnostics.singular;
      // The reported index may be +∞ where the index itself is (V1–V3 flagged singular: for V3
      // that is det A below resolution, which can happen while σ3 still reads > 0).
      bool index_inf_ok = false;
      if (r.index_value == kInf) {
        EvaluateIndex<N>(o.index, {o.hessian, 0.0}, m, st.gamma, Order::kValue, &iws, &ir);
        index_inf_ok = GetIndexInfo(o.index).infinite && ir.singular && ir.value == kInf;
      }
      const bool ok = r.rates.allFinite() && r.torque.allFinite() &&
                      Ok(r.index_value, index_inf_ok) && Ok(r.condition_number, sing) &&
                      std::isfinite(r.diagnostics.epsilon) &&
                      std::isfinite(r.diagnostics.sr_lambda);
      if (!ok) {
        ADD_FAILURE() << Where("law " + o.law + " index " + ToString(o.index) + " " +
                                   ToString(o.hessian) + " th " +
                                   std::to_string(o.limiter_threshold) + " floor " +
                                   std::to_string(o.b_eigenvalue_floor) + " on " + m.name,
                               st.gamma)
                      << ", u = [" << st.u.transpose() << "], t = " << st.t << ": rates ["
                      << r.rates.transpose() << "], torque [" << r.torque.transpose() << "], index "
                      << r.index_value << ", kappa " << r.condition_number << ", eps "
                      << r.diagnostics.epsilon << ", lambda " << r.diagnostics.sr_lambda;
        return;
      }
    }
  }
}

// The construction is what it claims: Fᵀu ≈ 0 at the exact states, and the library flags most of
// them singular (so the +∞ branches are exercised, not just the finite ones).
template <int N>
void CheckConstruction(const ArrayModel<N>& m, const std::vector<State<N>>& states) {
  Kinematics<N> k;
  long exact = 0;
  for (const State<N>& s : states) {
    if (!s.exact_singular) continue;
    ComputeKinematics(m, s.gamma, &k);
    ASSERT_LT((k.F.transpose() * s.u).norm(), 1e-13) << Where("construction", s.gamma);
    ++exact;
  }
  ASSERT_GT(exact, 0);
}

template <int N>
void RunAll(const Array& array, int count) {
  const ArrayModel<N> m(array);
  const auto states = MakeStates<N>(m, count, Seed("no_nan " + array.name()));
  CheckConstruction<N>(m, states);
  Counts ci, cl;
  const auto t0 = std::clock();
  CheckConditioning<N>(m, states);
  CheckIndices<N>(m, states, &ci);
  const auto t1 = std::clock();
  CheckLaws<N>(m, states, &cl);
  const auto t2 = std::clock();
  // 7 indices at every state; a quarter of the constructed half is exact (≈ count/8 states): at
  // least half of those must be flagged singular by every index, and V1–V3 then read +∞.
  EXPECT_EQ(ci.evaluations, 7L * static_cast<long>(states.size()));
  EXPECT_GT(ci.singular, 7L * count / 16);
  EXPECT_GT(ci.infinite, 3L * count / 16);
  EXPECT_GT(cl.fallback, 0);
  std::cout << array.name() << ": " << states.size() << " states, " << ci.evaluations
            << " index evaluations (" << ci.singular << " singular, " << ci.infinite
            << " infinite values), " << cl.evaluations << " law steps (" << cl.fallback
            << " fallbacks); CPU s: indices " << double(t1 - t0) / CLOCKS_PER_SEC << ", laws "
            << double(t2 - t1) / CLOCKS_PER_SEC << "\n";
}

TEST(NoNan, Pyramid4EveryIndexAndLaw) { RunAll<4>(MakePyramid(4, kPaperSkew), 100000); }
TEST(NoNan, Pyramid6DynamicPath) { RunAll<kDynamic>(MakeArray("pyramid6", kPaperSkew), 4000); }
TEST(NoNan, Roof4DynamicPath) { RunAll<kDynamic>(MakeArray("roof4", 60 * kDeg), 4000); }

}  // namespace
}  // namespace cmglab::test
