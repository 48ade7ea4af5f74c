// SolverLaw: eq. (8) solved by a back-end every step, with warm start, timing, counting and the
// eq. (7) fallback (see solver.hpp). Also the option and summary enums' string forms.
#include "cmglab/steering/solver.hpp"

#include <algorithm>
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

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return fail("tolerance must be > 0");
  if (!(constraint_tolerance > 0) || !std::isfinite(constraint_tolerance))
    return fail("constraint_tolerance must be > 0");
  if (!(rate_bound > 0)) return fail("rate_bound must be > 0 (infinity for none)");
  if (!(torque_weight >= 0) || !std::isfinite(torque_weight))
    return fail("torque_weight must be >= 0 and finite");
  if (!(relax_weight > 0) || !std::isfinite(relax_weight))
    return fail("relax_weight must be > 0 and finite");
  return true;
}

void RequireKnownBackendOptions(const SolverOptions& options, const std::string& backend,
                                const std::vector<std::string>& known) {
  for (const auto& [key, value] : options.backend_options) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw std::invalid_argument(backend + " back-end: unknown option '" + key +
                                "' (known: " + (list.empty() ? "none" : list) + ")");
  }
}

SolverOptions SolverOptionsFromLaw(const LawOptions& law) {
  SolverOptions s;
  s.problem = ProblemKindFromString(law.problem);
  if (law.rate_bounded && law.rate_limit > 0) s.rate_bound = law.rate_limit;  // else: no bound
  if (law.law == "lee") s.torque_weight = LawParameterValue(law, "torque_weight");
  return s;
}

template <int N>
struct SolverLaw<N>::State final : LawState {
  State(const SolverLaw* o, const LawOptions& law, ProblemKind kind)
      : owner(o), problem(law, kind) {}
  const SolverLaw* owner;  // the law whose run this is
  SteeringProblem<N> problem;
  VecN<N> previous;  // the previous step's rates (the warm start)
  bool have_previous = false;
  SolverCounters counters;
};

template <int N>
SolverLaw<N>::SolverLaw(LawOptions law, const SolverOptions& solver,
                        std::unique_ptr<SolverBackend<N>> backend)
    : SteeringLaw<N>(EffectiveLawOptions(std::move(law), solver, backend != nullptr)),
      solver_(solver),
      backend_(std::move(backend)) {}

template <int N>
typename SolverLaw<N>::State& SolverLaw<N>::StateOf(SteerWorkspace<N>* ws) const {
  auto* st = dynamic_cast<State*>(ws->law_state.get());
  if (st == nullptr || st->owner != this) {
    ws->law_state.Reset(std::make_unique<State>(this, this->options_, solver_.problem));
    st = static_cast<State*>(ws->law_state.get());
  }
  return *st;
}

template <int N>
SolverCounters SolverLaw<N>::counters(const SteerWorkspace<N>& ws) const {
  const auto* st = dynamic_cast<const State*>(ws.law_state.get());
  return st != nullptr && st->owner == this ? st->counters : SolverCounters{};
}

template <int N>
void SolverLaw<N>::ResetWarmStart(SteerWorkspace<N>* ws) const {
  StateOf(ws).have_previous = false;
}

template <int N>
VecN<N> SolverLaw<N>::StartRates(const State& st, bool have_analytic,
                                 const VecN<N>& analytic) const {
  const SteeringProblem<N>& p = st.problem;
  if (solver_.warm_start == WarmStart::kPreviousStep && st.have_previous &&
      st.previous.size() == p.num_rates())
    return p.ProjectOntoConstraint(st.previous);
  if (solver_.warm_start == WarmStart::kAnalytic && have_analytic)
    return p.ProjectOntoConstraint(analytic);
  return p.minimum_norm_rates();
}

// The back-end's solve from `start`, timed and with exceptions caught; fills termination,
// iterations and time of *s.
template <int N>
void SolverLaw<N>::Solve(State& st, const VecN<N>& start, VecN<N>* rates, SolverSummary* s) const {
  const SteeringProblem<N>& p = st.problem;
  rates->setConstant(p.num_rates(), std::numeric_limits<double>::quiet_NaN());
  if (p.rank_deficient()) {
    s->termination = Termination::kInfeasible;
    return;
  }
  if (p.null_dim() == 0) {
    *rates = start;  // N = 3: the constraint alone fixes the rates
    s->termination = Termination::kConverged;
    return;
  }
  ++st.counters.solves;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const SolverSummary r = backend_->Solve(p, start, rates);
    s->termination = r.termination;
    s->iterations = r.iterations;
    s->torque_relaxed = r.torque_relaxed;
  } catch (...) {
    s->termination = Termination::kException;
    ++st.counters.exceptions;
  }
  s->time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

template <int N>
bool SolverLaw<N>::Rates(const Vec3& u, double, SteerWorkspace<N>* ws, SteerResult<N>* out) const {
  State& st = StateOf(ws);
  SteeringProblem<N>& p = st.problem;
  p.SetFromKinematics(ws->index.kin, u);
  const int n = p.num_rates();
  const IndexResult<N>& at = p.index_at_gamma();
  out->index_value = at.value;
  out->diagnostics.epsilon = at.epsilon;
  out->diagnostics.b_indefinite = p.model_hessian_indefinite();  // as lee counts it
  out->diagnostics.solver_used = true;
  SolverSummary& s = out->diagnostics.solver;
  s = SolverSummary{};
  ++st.counters.steps;

  // Eq. (7) at this state: the fallback, a warm start, and the reference of analytic_deviation.
  VecN<N> analytic;
  const bool have_analytic = p.AnalyticRates(&analytic);
  VecN<N>& rates = out->rates;
  Solve(st, StartRates(st, have_analytic, analytic), &rates, &s);

  double objective = std::numeric_limits<double>::quiet_NaN();
  const bool ok = s.termination == Termination::kConverged && rates.size() == n &&
                  rates.allFinite() && p.Evaluate(rates, &objective, nullptr, nullptr);
  st.counters.relaxed += s.torque_relaxed;
  if (ok) {
    ++st.counters.converged;
  } else {
    s.fallback = true;
    ++st.counters.fallbacks;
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
  st.counters.iterations += s.iterations;
  st.counters.time_us += s.time_us;
  if (rates.allFinite()) {
    st.previous = rates;
    st.have_previous = true;
  }
  return true;
}

template class SolverLaw<4>;
template class SolverLaw<kDynamic>;

}  // namespace cmglab
