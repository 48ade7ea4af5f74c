#include "evaluation.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/io/csv.hpp"
#include "cmglab/steering/law.hpp"
#include "evaluation_inputs.hpp"
#include "output.hpp"
#include "reproduce.hpp"
#include "steering_benchmarks.hpp"

namespace cmglab {

namespace {

bool IsCode(const std::string& line, bool* in_block) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos) return false;
  if (*in_block) {
    if (line.find("*/") != std::string::npos) *in_block = false;
    return false;
  }
  if (line.compare(i, 2, "//") == 0) return false;
  if (line.compare(i, 2, "/*") == 0) {
    *in_block = line.find("*/", i + 2) == std::string::npos;
    return false;
  }
  return true;
}

std::string Cell(const EvaluationValue& v, int digits = 4) {
  if (!v.value) return v.absent;
  const double x = *v.value;
  if (std::isinf(x)) return "inf";
  std::ostringstream os;
  // Counts (steps, fallbacks) print whole; %g would turn 40000 into 4e+04.
  if (x == std::round(x) && std::abs(x) < 1e9) {
    os << static_cast<long long>(x);
    return os.str();
  }
  os.precision(digits);
  os << x;
  return os.str();
}

EvaluationValue Of(double x) { return {x, ""}; }

// One table, both as Markdown and as rows of the long-format CSV.
struct Table {
  std::string name;
  std::vector<std::string> header;
  size_t key_columns = 1;  // repeated in each part when the Markdown table is split
  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<std::optional<double>>> values;  // numeric cells (nullopt for text)
};

void AddCsv(const Table& t, CsvWriter* csv) {
  for (size_t r = 0; r < t.rows.size(); ++r)
    for (size_t c = 1; c < t.header.size(); ++c)
      csv->RowMixed({t.name, t.rows[r][0], t.header[c],
                     t.values[r][c] ? FormatNumber(*t.values[r][c]) : t.rows[r][c]});
}

// A row: its name, then text cells (given as text) and number cells (given as values).
struct Cells {
  std::vector<std::string> text;
  std::vector<std::optional<double>> values;
  Cells& Text(const std::string& s) {
    text.push_back(s), values.push_back(std::nullopt);
    return *this;
  }
  Cells& Num(const EvaluationValue& v) {
    text.push_back(Cell(v)), values.push_back(v.value);
    return *this;
  }
};

void Push(Table* t, const std::string& first, const Cells& cells) {
  std::vector<std::string> row = {first};
  std::vector<std::optional<double>> vals = {std::nullopt};
  row.insert(row.end(), cells.text.begin(), cells.text.end());
  vals.insert(vals.end(), cells.values.begin(), cells.values.end());
  t->rows.push_back(row);
  t->values.push_back(vals);
}

struct Best {
  std::string who;
  double value = std::numeric_limits<double>::infinity();
  void Offer(const std::string& w, const EvaluationValue& v, bool larger_is_better = false) {
    if (!v.value || !std::isfinite(*v.value)) return;
    const double x = larger_is_better ? -*v.value : *v.value;
    if (x < value) value = x, who = w;
  }
  std::string Say(bool larger_is_better = false, const std::string& unit = "") const {
    if (who.empty()) return "n/a";
    return who + " (" + Cell(Of(larger_is_better ? -value : value)) + unit + ")";
  }
};

// Everything the tables read: the experiments' summaries and the benchmark pass.
struct Inputs {
  ExperimentSummary ic, tg, sc, mc;
  const BenchmarkPass& bench;
  EvaluationValue Tg(const std::string& c, const std::string& col) const { return tg.Get(c, col); }
  EvaluationValue Sc(const std::string& init, const std::string& c, const std::string& col) const {
    return sc.Get(c, col, {{"initial", init}});
  }
};

// The bests the findings quote, gathered while the tables are built.
struct Bests {
  Best err, cond, hess, corr, i1_rate, i1_cond, i2_cond, base_err;
};

// Code lines of the functions of FILE with these signatures; std::runtime_error naming one that is
// not found (a renamed helper would otherwise drop out of the count silently).
int SharedCodeLines(const std::filesystem::path& file, const std::vector<std::string>& signatures) {
  int n = 0;
  for (const std::string& s : signatures) {
    const int lines = CountFunctionLines(file, s);
    if (lines == 0)
      throw std::runtime_error("EVALUATION.md: no function '" + s + "…' in " + file.string());
    n += lines;
  }
  return n;
}

// Table 1: indices × Hessian mode.
Table IndicesTable(const Inputs& in, const std::filesystem::path& src, Bests* best) {
  // The intermediates every σ-based index shares: ComputeSigmaData and the steps it is made of.
  const int sigma_shared =
      SharedCodeLines(src / "intermediates.cpp", {"void SortedEigenpairs(", "void GroupedSigmas(",
                                                  "void AddExactLambdaHessian(",
                                                  "void SigmaHessian(", "void ComputeSigmaData("});
  const int det_shared =
      SharedCodeLines(src / "intermediates.cpp", {"void ComputeDeterminantData("});
  Table t{"indices",
          {"index", "mode", "value ns", "value+grad ns", "value+grad+Hessian ns", "LOC own",
           "LOC shared", "Pearson with cond (4.1)", "Spearman with cond (4.1)",
           "max torque err (4.2)", "RMS torque err (4.2)", "max cond (4.2)", "peak rate I1 (4.3)",
           "peak cond I1", "mean cond I1", "peak rate I2", "peak cond I2", "mean cond I2"},
          2,
          {},
          {}};
  for (const IndexInfo& info : AllIndices()) {
    int own = 0;
    for (const auto& e : std::filesystem::directory_iterator(src)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("v" + std::string(info.name).substr(1) + "_", 0) == 0)
        own = CountCodeLines(e.path());
    }
    const int shared =
        info.family == IndexFamily::kSingularValue ? sigma_shared + det_shared : det_shared;
    for (HessianMode mode : {HessianMode::kPaper, HessianMode::kExact}) {
      if (!info.modes_differ && mode == HessianMode::kExact) continue;  // identical to paper
      const std::string m = ToString(mode);
      const std::string label = info.modes_differ ? m : "paper = exact";
      const std::string key = std::string("index/") + info.name + "/" + m + "/";
      const std::string c =
          std::string("lee-") + info.name + (mode == HessianMode::kExact ? "-exact" : "");
      const EvaluationValue corr_s = in.ic.Get(info.name, "spearman_V1", {}),
                            err = in.Tg(c, "max_torque_error"),
                            cond = in.Tg(c, "max_condition_number"),
                            hess = BenchValue(in.bench, key + "hessian"),
                            i1_rate = in.Sc("I1", c, "max_rate_norm"),
                            i1_cond = in.Sc("I1", c, "max_condition_number"),
                            i2_cond = in.Sc("I2", c, "max_condition_number");
      const std::string who = std::string(info.name) + " (" + label + ")";
      best->err.Offer(who, err);
      best->cond.Offer(who, cond);
      best->hess.Offer(who, hess);
      if (info.id != IndexId::kV1) best->corr.Offer(info.name, corr_s, true);
      best->i1_rate.Offer(who, i1_rate);
      best->i1_cond.Offer(who, i1_cond);
      best->i2_cond.Offer(who, i2_cond);
      Push(&t, info.name,
           Cells()
               .Text(label)
               .Num(BenchValue(in.bench, key + "value"))
               .Num(BenchValue(in.bench, key + "gradient"))
               .Num(hess)
               .Num(Of(own))
               .Num(Of(shared))
               .Num(in.ic.Get(info.name, "pearson_V1", {}))
               .Num(corr_s)
               .Num(err)
               .Num(in.Tg(c, "rms_torque_error"))
               .Num(cond)
               .Num(i1_rate)
               .Num(i1_cond)
               .Num(in.Sc("I1", c, "mean_condition_number"))
               .Num(in.Sc("I2", c, "max_rate_norm"))
               .Num(i2_cond)
               .Num(in.Sc("I2", c, "mean_condition_number")));
    }
  }
  return t;
}

// Table 2: formulations of the steering law (the analytic eq. 7 and each back-end on eq. 8).
Table FormulationsTable(const Inputs& in) {
  Table t{"formulations",
          {"formulation", "index", "steps (4.2)", "step ns", "fallback steps (4.2)",
           "max rate deviation from eq. 7 (4.2)", "max torque err (4.2)", "max cond (4.2)",
           "mean solve us (4.2)"},
          2,
          {},
          {}};
  for (const auto& b : SteeringBackendNames()) {
    for (const char* idx : {"V1", "V2", "V3"}) {
      // The analytic comparison uses the exact Hessian, as the back-ends do (V3: modes agree).
      std::string c = std::string("lee-") + idx + (b == "analytic" ? "-exact" : "-" + b);
      if (b == "analytic" && !in.tg.Configured(c)) c = std::string("lee-") + idx;
      const std::string name = b == "analytic" ? "analytic eq. (7)" : b + " on eq. (8)";
      Push(&t, name,
           Cells()
               .Text(idx)
               .Num(in.Tg(c, "steps"))
               .Num(BenchValue(in.bench, "law/" + c))
               .Num(in.Tg(c, "fallback_steps"))
               .Num(b == "analytic" ? Of(0.0) : in.Tg(c, "max_rate_deviation"))
               .Num(in.Tg(c, "max_torque_error"))
               .Num(in.Tg(c, "max_condition_number"))
               .Num(in.Tg(c, "mean_solve_us")));
    }
  }
  return t;
}

// Table 3: the baselines, every registered law that does not use an index's derivatives.
Table BaselinesTable(const Inputs& in, Bests* best) {
  Table t{"baselines",
          {"law", "step ns", "max torque err (4.2)", "RMS torque err (4.2)", "max cond (4.2)",
           "peak rate I1 (4.3)", "peak cond I1", "peak rate I2", "peak cond I2",
           "Monte Carlo median max torque err"},
          1,
          {},
          {}};
  for (const std::string& law : SteeringLawNames()) {
    if (FindSteeringLaw(law)->uses_index_derivatives || FindSteeringLaw(law)->takes_backend)
      continue;
    best->base_err.Offer(law, in.Tg(law, "max_torque_error"));
    Push(&t, law,
         Cells()
             .Num(BenchValue(in.bench, "law/" + law))
             .Num(in.Tg(law, "max_torque_error"))
             .Num(in.Tg(law, "rms_torque_error"))
             .Num(in.Tg(law, "max_condition_number"))
             .Num(in.Sc("I1", law, "max_rate_norm"))
             .Num(in.Sc("I1", law, "max_condition_number"))
             .Num(in.Sc("I2", law, "max_rate_norm"))
             .Num(in.Sc("I2", law, "max_condition_number"))
             .Num(in.mc.Get(law, "max_torque_error_median")));
  }
  return t;
}

// The findings, generated from the numbers of the tables.
std::string Findings(const Inputs& in, const Bests& b) {
  auto err = [&](const std::string& c) { return Cell(in.Tg(c, "max_torque_error")); };
  std::ostringstream f;
  f << "- Torque generation (4.2), lee law without limiter: lowest maximum torque error "
    << b.err.Say() << "; lowest peak condition number " << b.cond.Say() << ".\n"
    << "- Limiter (eq. 22, Th = 0.1): V2 " << err("lee-V2") << " -> " << err("lee-V2-th0.1")
    << ", V3 " << err("lee-V3") << " -> " << err("lee-V3-th0.1") << " maximum torque error.\n"
    << "- Closest to the condition number over 4.1 (Spearman): " << b.corr.Say(true) << ".\n"
    << "- Cheapest value + gradient + Hessian: " << b.hess.Say(false, " ns") << ".\n"
    << "- Spacecraft control (4.3) from I1: lowest peak gimbal-rate norm " << b.i1_rate.Say()
    << ", lowest peak condition number " << b.i1_cond.Say()
    << "; from I2 lowest peak condition number " << b.i2_cond.Say() << ".\n"
    << "- Baselines: lowest maximum torque error in 4.2 " << b.base_err.Say() << ".\n"
    << "- The paper concludes that V3 is the most suitable index; compare its rows above: max "
       "torque error "
    << err("lee-V3") << " unlimited and " << err("lee-V3-th0.1") << " limited, against V1's "
    << err("lee-V1") << ".\n";
  return f.str();
}

void WriteAtomically(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);  // output.hpp: one rename, no leftovers after a signal
}

}  // namespace

int CountCodeLines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  bool block = false;
  int n = 0;
  while (std::getline(in, line)) n += IsCode(line, &block);
  return n;
}

int CountFunctionLines(const std::filesystem::path& file, const std::string& signature) {
  std::ifstream in(file);
  std::string line;
  bool block = false, started = false;
  int depth = 0, n = 0;
  while (std::getline(in, line)) {
    if (!started) {
      if (line.find(signature) == std::string::npos || line.find(';') != std::string::npos)
        continue;
      started = true;
    }
    n += IsCode(line, &block);
    for (char c : line) depth += (c == '{') - (c == '}');
    if (started && depth == 0 && line.find('}') != std::string::npos) break;
  }
  return n;
}

void WriteEvaluation(const std::filesystem::path& dir, const BenchmarkPass& bench) {
  WriteEvaluation(dir, DataDir() / "experiments", bench);
}

void WriteEvaluation(const std::filesystem::path& dir, const std::filesystem::path& experiments,
                     const BenchmarkPass& bench) {
  const Inputs in{{dir, experiments, "index_comparison", "index"},
                  {dir, experiments, "torque_generation"},
                  {dir, experiments, "spacecraft_control"},
                  {dir, experiments, "monte_carlo"},
                  bench};
  Bests best;
  const Table t1 = IndicesTable(in, DataDir() / "lib" / "src" / "indices", &best);
  const Table t2 = FormulationsTable(in);
  const Table t3 = BaselinesTable(in, &best);
  std::ostringstream md;
  md << "# cmglab evaluation\n\n"
     << "Regenerated by `cmglab reproduce --out results` (every number below is read from the "
        "experiment outputs beside this file or measured by the benchmark pass run inside the "
        "command; none is typed in). Timings: Google Benchmark CPU-time medians of 3 repetitions "
        "on "
     << bench.cpu
     << ", 4-CMG pyramid, fixed-size path; the machine may be noisy, so read them as indicative. "
        "LOC: code lines of the index's own file under lib/src/indices/ and of the shared "
        "intermediates it needs (singular-value derivatives, determinant/adjugate). \"n/a\": the "
        "experiment that provides the number did not run (or the benchmark pass failed); \"—\": "
        "it ran, but its file under experiments/ does not list that case (or the benchmark pass "
        "does not time it).\n\n"
     << "## Findings\n\n"
     << Findings(in, best) << "\n";
  CsvWriter csv({"table", "row", "column", "value"});
  for (const Table* t : {&t1, &t2, &t3}) {
    md << "## "
       << (t == &t1   ? "1. Indices"
           : t == &t2 ? "2. Formulations"
                      : "3. Baselines")
       << "\n\n"
       << MarkdownTable(t->header, t->rows, t->key_columns) << "\n";
    AddCsv(*t, &csv);
  }
  md << "Table 2: the analytic rows are the exact-Hessian cases (as the back-ends use); \"steps\" "
        "is the horizon of each case at dt = 0.001 s (every formulation runs the same horizon "
        "unless torque_generation.toml [backends] shortens one, whose maxima then cover less of "
        "the trajectory); the "
        "rate deviation is max |rates - eq. (7) rates| at the same state.\n\n";
  md << "Case names (law[-index][-exact][-th<Th>][-floor][-<backend>]) are those of "
        "torque_generation/summary.md and spacecraft_control/summary.md; lee without -exact uses "
        "the paper's Hessian approximation.\n";
  md << "\n" << bench::EvaluationSection(dir, &csv);
  md << "\n" << ReproduceTimingSection(dir);
  std::filesystem::create_directories(dir);
  WriteAtomically(dir / "EVALUATION.md", md.str());
  WriteAtomically(dir / "evaluation.csv", csv.text());
}

}  // namespace cmglab
