// SolverLaw: eq. (8) solved by a back-end every step, with warm start, timing, counting and the
// eq. (7) fallback (see solver.hpp). Also the option and summary enums' string forms.
#include "cmglab/steering/solver.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cmglab {

namespace {
struct Name {
  const char* text;
  int value;
};
template <class E, size_t K>
std::string EnumToString(const Name (&names)[K], E e) {
  for (const auto& n : names)
    if (n.value == static_cast<int>(e)) return n.text;
  return "unknown";
}
template <class E, size_t K>
E EnumFromString(const Name (&names)[K], std::string_view s, const char* what) {
  std::string known;
  for (const auto& n : names) {
    if (s == n.text) return static_cast<E>(n.value);
    known += (known.empty() ? "" : ", ") + std::string(n.text);
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(s) +
                              "' (known: " + known + ")");
}

constexpr Name kTerminationNames[] = {
    {"converged", static_cast<int>(Termination::kConverged)},
    {"max_iterations", static_cast<int>(Termination::kMaxIterations)},
    {"failed", static_cast<int>(Termination::kFailed)},
    {"non_finite", static_cast<int>(Termination::kNonFinite)},
    {"infeasible", static_cast<int>(Termination::kInfeasible)},
    {"exception", static_cast<int>(Termination::kException)},
    {"not_run", static_cast<int>(Termination::kNotRun)},
};
constexpr Name kWarmStartNames[] = {
    {"previous_step", static_cast<int>(WarmStart::kPreviousStep)},
    {"minimum_norm", static_cast<int>(WarmStart::kMinimumNorm)},
    {"analytic", static_cast<int>(WarmStart::kAnalytic)},
};
constexpr Name kNloptNames[] = {
    {"slsqp", static_cast<int>(NloptAlgorithm::kSlsqp)},
    {"auglag", static_cast<int>(NloptAlgorithm::kAuglag)},
};

LawOptions EffectiveLawOptions(LawOptions law, const SolverOptions& solver, bool have_backend) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("solver law: " + m); };
  std::string error;
  if (!solver.IsValid(&error)) fail(error);
  if (!have_backend) fail("no back-end given");
  if (law.law != "lee") fail("eq. (8) is the optimisation of law 'lee', not '" + law.law + "'");
  if (law.rho != 1.0) fail("eq. (8) is eq. (7) with rho = 1; got rho = " + std::to_string(law.rho));
  if (law.b_eigenvalue_floor)
    fail("the eigenvalue floor is a remedy of eq. (7), not part of eq. (8)");
  if (law.limiter_threshold > 0 && solver.problem == ProblemKind::kFull)
    fail("the limiter of eq. (22) applies to problem 'model' only");
  law.hessian = HessianMode::kExact;  // see solver.hpp
  law.problem = ToString(solver.problem);
  if (!law.IsValid(&error)) fail(error);
  return law;
}
}  // namespace

std::string ToString(Termination t) { return EnumToString(kTerminationNames, t); }
Termination TerminationFromString(std::string_view s) {
  return EnumFromString<Termination>(kTerminationNames, s, "termination");
}
std::string ToString(WarmStart w) { return EnumToString(kWarmStartNames, w); }
WarmStart WarmStartFromString(std::string_view s) {
  return EnumFromString<WarmStart>(kWarmStartNames, s, "warm start");
}
std::string ToString(NloptAlgorithm a) { return EnumToString(kNloptNames, a); }
NloptAlgorithm NloptAlgorithmFromString(std::string_view s) {
  return EnumFromString<NloptAlgorithm>(kNloptNames, s, "NLopt algorithm");
}

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return fail("tolerance must be > 0");
  if (!(constraint_tolerance > 0) || !std::isfinite(constraint_tolerance))
    return fail("constraint_tolerance must be > 0");
  return true;
}

SolverOptions SolverOptionsFromLaw(const LawOptions& law) {
  SolverOptions s;
  s.problem = ProblemKindFromString(law.problem);
  return s;
}

template <int N>
SolverLaw<N>::SolverLaw(LawOptions law, const SolverOptions& solver,
                        std::unique_ptr<SolverBackend<N>> backend)
    : SteeringLaw<N>(EffectiveLawOptions(std::move(law), solver, backend != nullptr)),
      solver_(solver),
      backend_(std::move(backend)),
      problem_(this->options_, solver.problem) {}

template <int N>
bool SolverLaw<N>::Rates(const Vec3& u, double, SteerWorkspace<N>* ws, SteerResult<N>* out) const {
  SteeringProblem<N>& p = problem_;
  p.SetFromKinematics(ws->index.kin, u);
  const int n = p.num_rates();
  const IndexResult<N>& at = p.index_at_gamma();
  out->index_value = at.value;
  out->diagnostics.epsilon = at.epsilon;
  out->diagnostics.b_indefinite = p.model_hessian_indefinite();  // as lee counts it
  out->diagnostics.solver_used = true;
  SolverSummary& s = out->diagnostics.solver;
  s = SolverSummary{};
  ++counters_.steps;

  // Eq. (7) at this state: the fallback, a warm start, and the reference of analytic_deviation.
  VecN<N> analytic;
  const bool have_analytic = p.AnalyticRates(&analytic);
  VecN<N> start;
  if (solver_.warm_start == WarmStart::kPreviousStep && have_previous_ && previous_.size() == n) {
    start = p.ProjectOntoConstraint(previous_);
  } else if (solver_.warm_start == WarmStart::kAnalytic && have_analytic) {
    start = p.ProjectOntoConstraint(analytic);
  } else {
    start = p.minimum_norm_rates();
  }

  VecN<N>& rates = out->rates;
  rates.setConstant(n, std::numeric_limits<double>::quiet_NaN());
  if (p.rank_deficient()) {
    s.termination = Termination::kInfeasible;
  } else if (p.null_dim() == 0) {
    rates = start;  // N = 3: the constraint alone fixes the rates
    s.termination = Termination::kConverged;
  } else {
    ++counters_.solves;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const SolverSummary r = backend_->Solve(p, start, &rates);
      s.termination = r.termination;
      s.iterations = r.iterations;
    } catch (...) {
      s.termination = Termination::kException;
      ++counters_.exceptions;
    }
    s.time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }

  double objective = std::numeric_limits<double>::quiet_NaN();
  const bool ok = s.termination == Termination::kConverged && rates.size() == n &&
                  rates.allFinite() && p.Evaluate(rates, &objective, nullptr, nullptr);
  if (ok) {
    ++counters_.converged;
  } else {
    s.fallback = true;
    ++counters_.fallbacks;
    // Eq. (7); if it fails too, NaN rates make SteeringLaw::Compute use the pseudo-inverse.
    if (have_analytic) {
      rates = analytic;
    } else {
      rates.setConstant(n, std::numeric_limits<double>::quiet_NaN());
    }
    if (!p.Evaluate(rates, &objective, nullptr, nullptr))
      objective = std::numeric_limits<double>::quiet_NaN();
  }
  s.objective = objective;
  s.constraint_residual = p.ConstraintResidual(rates);
  if (have_analytic && rates.allFinite()) s.analytic_deviation = (rates - analytic).norm();
  counters_.iterations += s.iterations;
  counters_.time_us += s.time_us;
  if (rates.allFinite()) {
    previous_ = rates;
    have_previous_ = true;
  }
  return true;
}

template class SolverLaw<4>;
template class SolverLaw<kDynamic>;

}  // namespace cmglab
