// Steering laws: commanded torque u (normalised by I_wh Ω, eq. 6 sign convention) → gimbal rates.
//
// One interface for all laws, picked by name at run time through MakeSteeringLaw:
//   pinv  Moore–Penrose γ̇ = Fᵀ(FFᵀ)⁻¹u (no null motion)
//   lee   Lee et al., paper eq. (7), with index V1–V7, c, W, ρ and the limiter of eq. (22)
//   sr    singularity-robust inverse   γ̇ = Fᵀ(FFᵀ + λI)⁻¹u, λ = λ0 exp(−μ det FFᵀ)
//   gsr   generalized SR inverse (Wie, Bailey & Heiberg 2001) γ̇ = Fᵀ(FFᵀ + λE(t))⁻¹u
//   sda   singular direction avoidance (Ford & Hall 2000)
//   lg    local-gradient null motion on det(FFᵀ)
//   dsea  directional singularity escape and avoidance (Valk, Berry & Vallery 2018)
//   wie2005  Wie's singularity escape/avoidance logic (2005): off-diagonal weights and dither
//
// The laws are those of the registry (SteeringLawNames(); RegisterSteeringLaw adds one).
//
//   cmglab::LawOptions o;  o.law = "lee";  o.index = cmglab::IndexId::kV3;
//   auto law = cmglab::MakeSteeringLaw<4>(o);
//   cmglab::SteerWorkspace<4> ws;  cmglab::SteerResult<4> r;
//   law->Compute(model, gamma, u, t, &ws, &r);   // r.rates, r.torque, r.diagnostics
//
// A law never returns a non-finite rate: when an intermediate is singular or non-finite (F B⁻¹Fᵀ
// singular, FFᵀ singular for pinv/lg) the step falls back to the SVD pseudo-inverse (finite at
// singular states) and diagnostics.fallback says so.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/steering/solver_summary.hpp"

namespace cmglab {

struct LawOptions {
  std::string law = "pinv";
  // Index of `lee` (and the index whose value every law reports).
  IndexId index = IndexId::kV3;
  // `lee` uses the paper's Hessian approximation by default, as the paper's figures did.
  HessianMode hessian = HessianMode::kPaper;
  double c = 0.001;  // eq. (8) look-ahead c
  double rho = 1.0;  // null-motion gain ρ of eq. (7)
  // W of eq. (8); empty means the identity.
  Eigen::MatrixXd W;
  double limiter_threshold = 0.0;  // Th of eq. (22); 0 = off
  // Remedy for an indefinite B = W + cB̂: floor B's eigenvalues at b_floor (B := V max(Λ, b_floor)
  // Vᵀ). Off by default, so that the paper's cases run the law as written (indefinite steps
  // counted).
  bool b_eigenvalue_floor = false;
  double b_floor = 0.1;
  // Singularity-robust parameters (docs/steering.md#sr): λ = λ0 exp(−μ det FFᵀ), for sr, gsr,
  // sda.
  double lambda0 = 0.01;
  double mu = 10.0;
  // gsr dither ε_i = ε0 sin(ω_ε t + φ_i).
  double dither_amplitude = 0.01;
  double dither_frequency = std::numbers::pi / 2;
  Eigen::Vector3d dither_phase{0.0, std::numbers::pi / 2, std::numbers::pi};
  double lg_gain = 1.0;  // k of the local-gradient law
  // Gimbal-rate limit |γ̇_i| ≤ rate_limit by scaling the whole vector; 0 = off.
  double rate_limit = 0.0;
  // Solver back-end for `lee`: "analytic" (eq. 7) or one registered by solvers/ (eq. 8).
  std::string backend = "analytic";
  // Variant of eq. (8) a solver back-end solves: "full" (V at γ + cγ̇) or "model" (its quadratic
  // model, = eq. 7 with ρ = 1); see cmglab/steering/problem.hpp. Ignored by "analytic".
  std::string problem = "full";
  // Solver back-ends: rate_limit as box constraints of eq. (8) that the solution meets by
  // construction (SolverOptions::rate_bound; case token -bounded), not only the scaling after it.
  // Without a rate limit (0) there is nothing to bound: eq. (8) as without it.
  bool rate_bounded = false;
  // Parameters a law declares for itself (SteeringLawDefinition::parameters), keyed
  // "<law>.<name>", e.g. "dsea.d0"; a law reads them with LawParameterValue, which gives the
  // declared default for a missing one. Keys of other laws are carried and ignored, so one
  // LawOptions can hold the defaults of every case of an experiment.
  std::map<std::string, double> parameters;

  // Checks ranges (c > 0, ρ ≥ 0, …); on failure writes the reason and returns false.
  bool IsValid(std::string* error) const;
};

struct SteerDiagnostics {
  bool b_indefinite = false;  // B = W + cB̂ had an eigenvalue ≤ 0 (lee)
  bool b_modified = false;    // the eigenvalue floor changed B (lee, remedy on)
  double epsilon = 1.0;       // limiter ε of eq. (22)
  double sr_lambda = 0.0;     // λ of sr/gsr/sda
  bool fallback = false;      // the SVD pseudo-inverse replaced the law this step
  bool rate_limited = false;  // the rate limit scaled the rates
  bool singular = false;      // FFᵀ singular to floating-point resolution
  bool solver_used = false;   // a solver back-end solved eq. (8) this step (`solver` is set)
  SolverSummary solver;       // termination, iterations, objective, residual, time, …
};

template <int N>
struct SteerResult {
  VecN<N> rates;           // γ̇
  Vec3 torque;             // F γ̇ at the current γ
  double index_value = 0;  // V of LawOptions::index at γ
  double condition_number = 0;
  SteerDiagnostics diagnostics;
};

// Per-run state of a law, held by the workspace (see SteerWorkspace::law_state).
struct LawState {
  virtual ~LawState() = default;
};
// Owns a LawState. Copying a workspace copies its scratch, not a law's run state: the copy
// starts empty.
class LawStateSlot {
 public:
  LawStateSlot() = default;
  LawStateSlot(const LawStateSlot&) {}
  LawStateSlot& operator=(const LawStateSlot&) {
    state_.reset();
    return *this;
  }
  LawStateSlot(LawStateSlot&&) noexcept = default;
  LawStateSlot& operator=(LawStateSlot&&) noexcept = default;
  LawState* get() const { return state_.get(); }
  void Reset(std::unique_ptr<LawState> state = nullptr) { state_ = std::move(state); }

 private:
  std::unique_ptr<LawState> state_;
};

// Per-step scratch, sized on first use; the 4-CMG path allocates nothing per step. One workspace
// per simulation run (or thread): a law that carries state from step to step (SolverLaw's warm
// start) keeps it in `law_state`, never in itself.
template <int N>
struct SteerWorkspace {
  // Compute the index value and condition number of each step (an eigen-solve of FFᵀ). Off, only
  // the rates, torque and law diagnostics are filled (index_value and condition_number read 0
  // unless the law evaluated its index anyway) — for timing the law itself.
  bool diagnostics = true;
  // With diagnostics: evaluate the reported index (LawOptions::index) for a law that does not
  // evaluate one itself (pinv, sr, sda, lg, …). Off, such a law's index_value reads 0 and the
  // condition number is computed as before (a caller that reports no index, the Monte Carlo).
  bool report_index = true;
  IndexWorkspace<N> index;      // kinematics at γ and the index intermediates
  IndexResult<N> index_result;  // the last index evaluation of this step
  // lee (eq. 7): B = W + cB̂, its floored inverse (remedy on), Y = B⁻¹Fᵀ and B⁻¹n, n = ∂V/∂γ.
  MatN<N> B, B_floored_inverse;
  Eigen::Matrix<double, N, 3> Y;
  VecN<N> B_inverse_n;
  // lg: the gradient its null motion follows, ∇m with m = det FFᵀ.
  VecN<N> null_motion_gradient;
  // State a law keeps between the steps of one run (SolverLaw: warm start, problem, counters),
  // created by the law on first use; law_state.Reset() starts the next step afresh.
  LawStateSlot law_state;
  // The command the plant will give at a later time t' (u(t')), when the plant knows it (the
  // kinematics plant sets it from its torque profile); empty otherwise. A law that predicts the
  // command (mpc with preview) uses it, and holds the current command when it is empty.
  std::function<Vec3(double)> command_preview;
};

template <int N>
class SteeringLaw {
 public:
  explicit SteeringLaw(LawOptions options) : options_(std::move(options)) {}
  virtual ~SteeringLaw() = default;
  const LawOptions& options() const { return options_; }

  // Rates at γ for torque u at time t. Fills every field of *out, including index value and
  // condition number. Throws std::invalid_argument for a wrong number of angles or non-finite
  // inputs.
  void Compute(const ArrayModel<N>& model, const VecN<N>& gamma, const Vec3& u, double t,
               SteerWorkspace<N>* ws, SteerResult<N>* out) const;
  // The same when the caller has already put the kinematics at γ into ws->index.kin (the
  // spacecraft loop computes them for its own model): saves recomputing sin/cos of every angle.
  // Throws std::invalid_argument for non-finite kinematics, torque or time.
  void ComputeOnKinematics(const Vec3& u, double t, SteerWorkspace<N>* ws,
                           SteerResult<N>* out) const;

 protected:
  // The law proper: ws->index.kin holds H, F, A at γ. Sets out->rates and diagnostics; may set
  // out->index_value (if it evaluated the index) and return true, else the caller evaluates it.
  virtual bool Rates(const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const = 0;

  LawOptions options_;
  // Set by a law whose Rates, when it returns true, evaluated its index on ws->index at the current
  // kinematics and left ws->index alone after that (the built-in rules, lib/src/steering/
  // laws_internal.hpp): the conditioning then reuses that evaluation's determinant data.
  bool index_workspace_current_ = false;
};

// ---- The registries ----------------------------------------------------------------------
// Every list of laws and back-ends (case names, CLI help, error messages, the law tests,
// benchmarks, evaluation rows) comes from here. The built-in laws are the rows of TheLaws() in
// lib/src/steering/law.cpp; solver back-ends are registered by solvers/ (RegisterAll).

// Throws std::invalid_argument for an unknown law or back-end (saying which back-ends were
// compiled in) or invalid options.
template <int N>
std::unique_ptr<SteeringLaw<N>> MakeSteeringLaw(const LawOptions& options);

// One parameter a law declares for itself (docs/steering.md#law-parameters). From the declaration
// come its validation (MakeSteeringLaw), its TOML key ([law.<law>] <name>), its CLI flag
// (--param <law>.<name>=VALUE), its Python keyword (SteeringLaw("<law>", <name>=VALUE)) and its row
// in the documentation's table (tests check that the table matches).
struct LawParameter {
  std::string name;  // letters, digits and '_'
  double default_value = 0;
  double min = 0, max = 0;  // the closed range of valid values
  std::string unit;         // "" when dimensionless
  std::string doc;          // one line
};

struct SteeringLawDefinition {
  std::string name;         // unique; a case name's first token; letters and digits only
  std::string description;  // one line, for help texts
  // The law steers with the derivatives of LawOptions::index, so the limiter (-th), the
  // eigenvalue floor (-floor) and the Hessian mode apply to it (lee); otherwise the index is only
  // reported.
  bool uses_index_derivatives = false;
  std::function<std::unique_ptr<SteeringLaw<4>>(const LawOptions&)> make4;
  std::function<std::unique_ptr<SteeringLaw<kDynamic>>(const LawOptions&)> make_dynamic;
  std::vector<LawParameter> parameters;  // the law's own parameters (none for most laws)
  // The law solves with the formulation solver LawOptions::backend names (mpc), so a back-end in
  // its options is its own, not eq. (8)'s for lee.
  bool takes_backend = false;
};
// Appends a law. Throws std::invalid_argument for an empty, non-alphanumeric or duplicate name or
// a missing factory. Register at static-initialisation time or before starting threads.
void RegisterSteeringLaw(SteeringLawDefinition law);
std::vector<std::string> SteeringLawNames();  // in registration order, built-ins first
// The definition of a registered law, or nullptr.
const SteeringLawDefinition* FindSteeringLaw(const std::string& name);
// The value of parameter NAME of law o.law: o.parameters["<law>.<name>"] or the declared default.
// std::invalid_argument if the law does not declare it.
double LawParameterValue(const LawOptions& o, const std::string& name);
// Checks o.parameters: every key "<law>.<name>" names a registered law and one of its declared
// parameters, and every value of o.law's own parameters is finite and in its range. On failure
// writes the reason (naming the law, the parameter, the value and the range) and returns false.
bool CheckLawParameters(const LawOptions& o, std::string* error);
// The Markdown table of every registered law's declared parameters (law, name, default, range,
// unit, meaning), as docs/steering.md#law-parameters prints it (a test compares the two).
std::string LawParameterTable();

// Back-ends for `lee` that solve eq. (8) numerically register themselves here (solvers/ calls
// RegisterSteeringBackend at start-up; the core knows none of them). A back-end that solvers/
// knows but that was not compiled in is registered without factories: its name is then valid in
// case names, and making a law with it throws "not compiled in".
struct SteeringBackend {
  std::string name;
  std::function<std::unique_ptr<SteeringLaw<4>>(const LawOptions&)> make4;
  std::function<std::unique_ptr<SteeringLaw<kDynamic>>(const LawOptions&)> make_dynamic;
  // False for a library that keeps global state (Ipopt 3.11 with the sequential MUMPS): its
  // adapter serialises the library's calls with a process-wide lock, so concurrent use is safe but
  // not parallel; experiments schedule such cases one at a time (experiments/runner/case_pool.hpp).
  bool thread_safe = true;
  bool compiled() const { return static_cast<bool>(make4); }
};
void RegisterSteeringBackend(SteeringBackend backend);
std::vector<std::string> SteeringBackendNames();  // "analytic" first, then the compiled ones
// Every registered back-end name, compiled or not ("analytic" first).
std::vector<std::string> KnownSteeringBackendNames();
// Whether laws of back-end NAME may run in several threads at once ("analytic" and unknown names:
// true).
bool SteeringBackendIsThreadSafe(const std::string& name);

// Helpers shared by the laws (lib/src/steering/common.cpp).
// SVD pseudo-inverse rates γ̇ = F⁺u, finite at singular F (singular values ≤ 1e-9 σ1 dropped).
template <int N>
VecN<N> PseudoInverseRates(const Mat3N<N>& F, const Vec3& u);
// Scales γ̇ so that max |γ̇_i| ≤ limit (limit ≤ 0: no-op). Returns whether it scaled.
template <int N>
bool ApplyRateLimit(double limit, VecN<N>* rates);

}  // namespace cmglab
