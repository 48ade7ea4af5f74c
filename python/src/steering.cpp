// cmglab.SteeringLaw: one steering law on one array; .rates and .step on the same dynamic-size
// path as `cmglab steer` (same bits), the 4-CMG fixed-size law for the simulations (sim.cpp).
#include <algorithm>
#include <set>

#include "bindings.hpp"
#include "case_name.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab::py_bind {

LawHandle::LawHandle(const LawOptions& o, Array a) : options(o), array(std::move(a)), model(array) {
  if (options.W.size() > 0 && options.W.rows() != array.size())
    throw std::invalid_argument("W: expected " + std::to_string(array.size()) +
                                " entries (one per CMG of array '" + array.name() + "'), got " +
                                std::to_string(options.W.rows()));
  dynamic_law = MakeSteeringLaw<kDynamic>(options);
  if (array.size() == 4) law4 = MakeSteeringLaw<4>(options);
}

namespace {

const std::set<std::string>& KnownOptions() {
  static const std::set<std::string> k = {
      "W",       "b_eigenvalue_floor", "b_floor",          "lambda0",
      "mu",      "dither_amplitude",   "dither_frequency", "dither_phase",
      "lg_gain", "rate_limit",         "problem",          "rate_bounded"};
  return k;
}

// **law_options of SteeringLaw(...) into LawOptions; unknown keys are errors.
void ApplyLawOptions(const py::kwargs& kw, LawOptions* o) {
  for (const auto& [key_obj, value] : kw) {
    const std::string key = py::str(key_obj);
    // A parameter the law declares for itself (LawParameter): checked by MakeSteeringLaw.
    const SteeringLawDefinition* d = FindSteeringLaw(o->law);
    const bool declared = d && std::any_of(d->parameters.begin(), d->parameters.end(),
                                           [&](const LawParameter& p) { return p.name == key; });
    if (declared) {
      o->parameters[o->law + "." + key] = py::cast<double>(value);
      continue;
    }
    if (!KnownOptions().count(key)) {
      std::string known;
      for (const auto& k : KnownOptions()) known += (known.empty() ? "" : ", ") + k;
      if (d)
        for (const auto& p : d->parameters) known += ", " + p.name + " (" + o->law + ")";
      throw std::invalid_argument("unknown law option '" + key + "' (known: " + known + ")");
    }
    if (key == "W") {
      const DoubleArray w = py::cast<DoubleArray>(value);
      if (w.ndim() == 1) {
        const Eigen::VectorXd d = ToVector(w, "W");
        o->W = d.asDiagonal();
      } else {
        o->W = ToMatrix(w, "W", -1, -1);
        if (o->W.rows() != o->W.cols()) throw std::invalid_argument("W: expected a square matrix");
      }
    } else if (key == "b_eigenvalue_floor") {
      o->b_eigenvalue_floor = py::cast<bool>(value);
    } else if (key == "dither_phase") {
      o->dither_phase = ToVec3(py::cast<DoubleArray>(value), "dither_phase");
    } else if (key == "problem") {
      o->problem = py::cast<std::string>(value);
    } else if (key == "rate_bounded") {
      o->rate_bounded = py::cast<bool>(value);
    } else {
      const double x = py::cast<double>(value);
      if (key == "b_floor") o->b_floor = x;
      if (key == "lambda0") o->lambda0 = x;
      if (key == "mu") o->mu = x;
      if (key == "dither_amplitude") o->dither_amplitude = x;
      if (key == "dither_frequency") o->dither_frequency = x;
      if (key == "lg_gain") o->lg_gain = x;
      if (key == "rate_limit") o->rate_limit = x;
    }
  }
}

struct StepResult {
  Eigen::VectorXd rates, torque;
  double index_value = 0, condition_number = 0;
  py::dict diagnostics;
};

py::dict Diagnostics(const SteerDiagnostics& d, const LawOptions& eff) {
  py::dict j;
  j["b_indefinite"] = d.b_indefinite;
  j["b_modified"] = d.b_modified;
  j["epsilon"] = d.epsilon;
  j["sr_lambda"] = d.sr_lambda;
  j["fallback"] = d.fallback;
  j["rate_limited"] = d.rate_limited;
  j["singular"] = d.singular;
  if (d.solver_used) {
    const SolverSummary& s = d.solver;
    py::dict sv;
    sv["backend"] = eff.backend;
    sv["problem"] = eff.problem;
    sv["status"] = ToString(s.termination);
    sv["iterations"] = s.iterations;
    sv["objective"] = s.objective;
    sv["constraint_residual"] = s.constraint_residual;
    sv["time_us"] = s.time_us;
    sv["fallback"] = s.fallback;
    j["solver"] = sv;
  }
  return j;
}

StepResult Step(LawHandle& h, const DoubleArray& gamma_in, const DoubleArray& torque_in, double t) {
  const Eigen::VectorXd gamma = ToVector(gamma_in, "gamma");
  const Vec3 u = ToVec3(torque_in, "torque");
  SteerResult<kDynamic> r;
  h.dynamic_law->Compute(h.model, gamma, u, t, &h.workspace, &r);
  StepResult s;
  s.rates = r.rates;
  s.torque = r.torque;
  s.index_value = r.index_value;
  s.condition_number = r.condition_number;
  s.diagnostics = Diagnostics(r.diagnostics, h.dynamic_law->options());
  return s;
}

py::dict OptionsDict(const LawOptions& o) {
  py::dict d;
  d["law"] = o.law;
  d["index"] = ToString(o.index);
  d["hessian"] = ToString(o.hessian);
  d["c"] = o.c;
  d["rho"] = o.rho;
  d["W"] = o.W.size() ? py::object(ToNumpy(o.W)) : py::object(py::none());
  d["limiter_threshold"] = o.limiter_threshold;
  d["b_eigenvalue_floor"] = o.b_eigenvalue_floor;
  d["b_floor"] = o.b_floor;
  d["lambda0"] = o.lambda0;
  d["mu"] = o.mu;
  d["dither_amplitude"] = o.dither_amplitude;
  d["dither_frequency"] = o.dither_frequency;
  d["dither_phase"] = ToNumpy(Eigen::VectorXd(o.dither_phase));
  d["lg_gain"] = o.lg_gain;
  d["rate_limit"] = o.rate_limit;
  d["backend"] = o.backend;
  d["problem"] = o.problem;
  d["rate_bounded"] = o.rate_bounded;
  return d;
}

constexpr const char* kLawDoc = R"doc(
A steering law: commanded torque u (normalised by I_wh Omega) -> gimbal rates.

SteeringLaw(law, *, index="V3", hessian="paper", c=0.001, rho=1.0, limiter_threshold=0.0,
            backend="analytic", array="pyramid4", beta_deg=None, **law_options)

law: pinv, lee (eq. 7), sr, gsr, sda, lg. index, hessian, c, rho: the index V of eqs. (7)-(8),
its Hessian mode ('paper' = the paper's approximation, as the paper ran lee), the look-ahead c
and the null-motion gain rho. limiter_threshold: Th of eq. (22) (0 = off). backend: 'analytic'
(eq. 7) or a compiled solver back-end solving eq. (8) each step (see backend_names()).
array / beta_deg: a preset name (with skew angle in degrees) or a cmglab.Array.
law_options: W (diagonal (N,) or (N, N) weight of eq. (8)), b_eigenvalue_floor (bool) and
b_floor, lambda0 and mu (sr, gsr, sda), dither_amplitude, dither_frequency, dither_phase (gsr),
lg_gain, rate_limit (|rate_i| <= r, 0 = off), problem ('full' | 'model', solver back-ends),
rate_bounded (bool: a solver back-end meets rate_limit as box constraints of eq. 8), and a law's
declared parameters by name (lee: torque_weight, 0 = the torque an equality; mpc: K, h, ...).
SteeringLaw.from_case('lee-V2-th0.1') builds a law from an experiment case name.
Raises ValueError (the messages of `cmglab steer`) for unknown names or invalid values.
)doc";

}  // namespace

void BindSteering(py::module_& m) {
  py::class_<StepResult>(m, "StepResult",
                         "One steering step: rates, torque = F(gamma) rates, index value, "
                         "condition number and the law's diagnostics (a dict).")
      .def_property_readonly(
          "rates", [](const StepResult& s) { return ToNumpy(s.rates); }, "gimbal rates, (N,).")
      .def_property_readonly(
          "torque", [](const StepResult& s) { return ToNumpy(s.torque); }, "F(gamma) rates, (3,).")
      .def_readonly("index_value", &StepResult::index_value, "V of the law's index at gamma.")
      .def_readonly("condition_number", &StepResult::condition_number, "sigma1/sigma3 at gamma.")
      .def_readonly("diagnostics", &StepResult::diagnostics,
                    "dict: b_indefinite, b_modified, epsilon, sr_lambda, fallback, rate_limited, "
                    "singular, and 'solver' (backend, problem, status, iterations, objective, "
                    "constraint_residual, time_us, fallback) for a solver back-end.");

  py::class_<LawHandle>(m, "SteeringLaw", kLawDoc)
      .def(
          py::init([](const std::string& law, const std::string& index, const std::string& hessian,
                      double c, double rho, double limiter_threshold, const std::string& backend,
                      const ArrayArg& array, std::optional<double> beta_deg, const py::kwargs& kw) {
            LawOptions o;
            o.law = law;
            o.index = IndexIdFromString(index);
            o.hessian = HessianModeFromString(hessian);
            o.c = c;
            o.rho = rho;
            o.limiter_threshold = limiter_threshold;
            o.backend = backend;
            ApplyLawOptions(kw, &o);
            return std::make_unique<LawHandle>(o, ResolveArray(array, beta_deg));
          }),
          py::arg("law"), py::kw_only(), py::arg("index") = "V3", py::arg("hessian") = "paper",
          py::arg("c") = 0.001, py::arg("rho") = 1.0, py::arg("limiter_threshold") = 0.0,
          py::arg("backend") = "analytic", py::arg("array") = "pyramid4",
          py::arg("beta_deg") = py::none())
      .def_static(
          "from_case",
          [](const std::string& name, const ArrayArg& array, std::optional<double> beta_deg,
             const py::kwargs& kw) {
            LawOptions defaults;
            defaults.law = name.substr(0, name.find('-'));  // whose declared parameters kw may set
            ApplyLawOptions(kw, &defaults);
            return std::make_unique<LawHandle>(ParseCaseName(name, defaults),
                                               ResolveArray(array, beta_deg));
          },
          py::arg("case"), py::kw_only(), py::arg("array") = "pyramid4",
          py::arg("beta_deg") = py::none(),
          "A law from an experiment case name law[-index][-exact][-th<Th>][-floor][-rl<rate>]"
          "[-<backend>], e.g. 'lee-V3', 'lee-V2-th0.1', 'gsr'; law_options as for SteeringLaw "
          "give the parameters the name does not set.")
      .def(
          "rates",
          [](LawHandle& h, const DoubleArray& gamma, const DoubleArray& torque, double t) {
            return ToNumpy(Step(h, gamma, torque, t).rates);
          },
          py::arg("gamma"), py::arg("torque"), py::arg("t") = 0.0,
          "Gimbal rates (ndarray (N,)) at angles gamma (radians, (N,)) for torque u ((3,)) at "
          "time t (gsr's dither). Bit-identical to `cmglab steer`.")
      .def("step", &Step, py::arg("gamma"), py::arg("torque"), py::arg("t") = 0.0,
           "Like rates(), returning a StepResult with torque, index value, condition number and "
           "diagnostics.")
      .def_property_readonly(
          "array", [](const LawHandle& h) { return h.array; }, "The cmglab.Array.")
      .def_property_readonly(
          "options", [](const LawHandle& h) { return OptionsDict(h.dynamic_law->options()); },
          "All options as a dict (those in effect: a solver back-end uses the exact Hessian).")
      .def_property_readonly(
          "law", [](const LawHandle& h) { return h.options.law; }, "Law name.")
      .def("__repr__", [](const LawHandle& h) {
        const LawOptions& o = h.dynamic_law->options();
        return "cmglab.SteeringLaw('" + o.law + "', index='" + ToString(o.index) + "', hessian='" +
               ToString(o.hessian) + "', backend='" + o.backend + "', array='" + h.array.name() +
               "')";
      });

  m.def("law_names", &SteeringLawNames, "The steering-law names SteeringLaw accepts.");
  m.def("backend_names", &SteeringBackendNames,
        "Back-ends of `lee`: 'analytic' (eq. 7) and the compiled solver back-ends (eq. 8).");
}

}  // namespace cmglab::py_bind
