// Experiment "monte_carlo" (monte_carlo.hpp): the entry points — one process, a shard, a merge.
// The pieces are in monte_carlo_internal.hpp.
//
// Data flow:
//   one process: runs (any thread count) → (case, run) array → Tables, runs.csv → files
//   shards:      runs of shard i → (case, run) array → the shard's runs.csv
//   merge:       every shard's runs.csv → read back (cmglab/io/csv.hpp) → (case, run) array →
//                Tables, runs.csv → files
// runs.csv writes each number as its shortest round-trip decimal, which reads back as the same
// double, so a merge fills exactly the array one process computes.
#include "monte_carlo.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab {
namespace mc {

ShardSpec ParseShardSpec(const std::string& text) {
  auto bad = [&](const std::string& why) -> ShardSpec {
    throw std::invalid_argument("--shard '" + text + "': " + why);
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return bad("expected i/n (shard i of n, 1-based), e.g. 1/3");
  auto integer = [&](std::string_view s, long long* v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
    return !s.empty() && ec == std::errc() && p == s.data() + s.size();
  };
  long long i = 0, n = 0;
  const std::string_view all(text);
  if (!integer(all.substr(0, slash), &i) || !integer(all.substr(slash + 1), &n))
    return bad("expected i/n with integers i and n, e.g. 1/3");
  if (n < 1 || n > 1000000) return bad("the shard count n must be in [1, 1000000]");
  if (i < 1 || i > n) return bad("the shard index i must be in [1, " + std::to_string(n) + "]");
  return {static_cast<int>(i), static_cast<int>(n)};
}

// ---------------------------------------------------------------------------------------------
// The experiment

namespace {

using internal::CheckComplete;
using internal::Compute;
using internal::EmptyTable;
using internal::ParseRuns;
using internal::Read;
using internal::RunsCsv;
using internal::Settings;
using internal::Table;
using internal::WriteResults;

ExperimentReport Sweep(const Settings& s, const std::string& toml_text,
                       const ExperimentContext& ctx, const SweepOptions& o) {
  if (o.threads < 0) throw std::invalid_argument("--threads must be >= 1");
  if (o.shard && (o.shard->count < 1 || o.shard->index < 1 || o.shard->index > o.shard->count))
    throw std::invalid_argument("bad shard " + std::to_string(o.shard->index) + "/" +
                                std::to_string(o.shard->count));
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<long> mine;
  for (long r = 0; r < s.runs; ++r)
    if (!o.shard || InShard(r, *o.shard)) mine.push_back(r);
  std::ostringstream line;
  line << "monte_carlo: " << mine.size() << " runs";
  if (o.shard)
    line << " (shard " << o.shard->index << "/" << o.shard->count << " of " << s.runs << ")";
  line << " × " << s.cases.size() << " cases, " << FormatNumber(s.sim.duration)
       << " s at dt = " << FormatNumber(s.sim.dt) << ", on " << threads << " thread"
       << (threads > 1 ? "s" : "");
  Log(ctx, line.str());
  const Table t = Compute(s, mine, threads, ctx);

  if (o.shard) {
    const std::string name = "monte_carlo_shard_" + std::to_string(o.shard->index) + "_of_" +
                             std::to_string(o.shard->count);
    StagedDirectory out(ctx.out_dir, name);
    out.WriteText("runs.csv", RunsCsv(s, t, mine));
    out.WriteText("experiment.toml", toml_text);
    out.WriteText("shard.toml",
                  "# Written by `cmglab sweep --shard`: this folder holds the runs r of "
                  "experiment.toml with r mod shards + 1 = shard.\n"
                  "shard = " +
                      std::to_string(o.shard->index) +
                      "\nshards = " + std::to_string(o.shard->count) +
                      "\nquick = " + (s.quick ? "true" : "false") + "\n");
    ExperimentReport rep{"monte_carlo", out.final_path(), {}, {}};
    for (const auto& k : s.skipped) rep.notes.push_back("skipped case " + k);
    out.Commit();
    return rep;
  }
  // One process: the tables come from the computed array (runs.csv is written, not read back).
  return WriteResults(s, t, ctx);
}

std::string ReadText(const std::filesystem::path& p, bool* ok) {
  std::ifstream in(p, std::ios::binary);
  *ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

ExperimentReport RunMonteCarloSweep(const std::string& file, const ExperimentContext& ctx,
                                    const SweepOptions& options) {
  bool ok = false;
  const std::string text = ReadText(file, &ok);
  if (!ok) throw ConfigError(file + ": cannot open experiment file");
  const Config cfg = Config::Parse(text, file);
  const Settings s = Read(cfg, ctx.quick);
  return Sweep(s, text, ctx, options);
}

ExperimentReport MergeMonteCarloShards(const std::vector<std::filesystem::path>& dirs,
                                       const ExperimentContext& ctx) {
  if (dirs.empty()) throw std::invalid_argument("merge: no shard folders given");
  struct Part {
    std::filesystem::path dir;
    ShardSpec spec;
    bool quick = false;
    std::string toml, runs;
  };
  std::vector<Part> parts;
  for (const auto& d : dirs) {
    Part p;
    p.dir = d;
    if (!std::filesystem::is_directory(d))
      throw std::invalid_argument("merge: " + d.string() + ": not a folder");
    bool ok_meta = false, ok_toml = false, ok_runs = false;
    const std::string meta = ReadText(d / "shard.toml", &ok_meta);
    p.toml = ReadText(d / "experiment.toml", &ok_toml);
    p.runs = ReadText(d / "runs.csv", &ok_runs);
    if (!ok_meta || !ok_toml || !ok_runs)
      throw std::invalid_argument("merge: " + d.string() +
                                  ": not a Monte Carlo shard folder (needs shard.toml, "
                                  "experiment.toml and runs.csv from `cmglab sweep --shard`)");
    const Config mc = Config::Parse(meta, (d / "shard.toml").string());
    const ConfigTable root = mc.Root();
    p.spec.count = static_cast<int>(root.Integer("shards", std::nullopt, 1, 1000000));
    p.spec.index = static_cast<int>(root.Integer("shard", std::nullopt, 1, p.spec.count));
    p.quick = root.Bool("quick");
    mc.Finish();
    parts.push_back(std::move(p));
  }
  const Part& first = parts.front();
  auto spec = [](const Part& p) {
    return std::to_string(p.spec.index) + "/" + std::to_string(p.spec.count);
  };
  std::vector<const Part*> owner(first.spec.count, nullptr);
  for (const Part& p : parts) {
    if (p.toml != first.toml)
      throw std::invalid_argument(
          "merge: " + p.dir.string() + " and " + first.dir.string() +
          " come from different experiment files (experiment.toml differs)");
    if (p.spec.count != first.spec.count)
      throw std::invalid_argument("merge: " + p.dir.string() + " is shard " + spec(p) + " but " +
                                  first.dir.string() + " is shard " + spec(first) +
                                  ": different shard counts");
    if (p.quick != first.quick)
      throw std::invalid_argument("merge: " + p.dir.string() + " and " + first.dir.string() +
                                  " differ in --quick");
    const Part*& o = owner[p.spec.index - 1];
    if (o)
      throw std::invalid_argument("merge: shard " + spec(p) + " is given twice (" +
                                  o->dir.string() + " and " + p.dir.string() + ")");
    o = &p;
  }
  std::string missing;
  for (int i = 0; i < first.spec.count; ++i)
    if (!owner[i])
      missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1) + "/" +
                 std::to_string(first.spec.count);
  if (!missing.empty()) throw std::invalid_argument("merge: missing shard " + missing);

  const Config cfg = Config::Parse(first.toml, (first.dir / "experiment.toml").string());
  const Settings s = Read(cfg, first.quick);
  Table t = EmptyTable(s);
  std::vector<char> seen(s.cases.size() * s.runs, 0);
  for (const Part* p : owner) {
    const ShardSpec sp = p->spec;
    ParseRuns(
        p->runs, (p->dir / "runs.csv").string(), s, [sp](long r) { return InShard(r, sp); }, &t,
        &seen);
  }
  CheckComplete(s, seen, "merge");
  Log(ctx, "monte_carlo: merged " + std::to_string(parts.size()) + " shards, " +
               std::to_string(s.runs) + " runs × " + std::to_string(s.cases.size()) + " cases");
  return WriteResults(s, t, ctx);
}

void CheckShardRuns(const std::string& toml_text, const std::string& runs_text,
                    const ShardSpec& shard, bool quick) {
  const Config cfg = Config::Parse(toml_text, "experiment.toml");
  const Settings s = Read(cfg, quick);
  Table t = EmptyTable(s);
  std::vector<char> seen(s.cases.size() * s.runs, 0);
  ParseRuns(
      runs_text, "runs.csv", s, [shard](long r) { return InShard(r, shard); }, &t, &seen);
}

}  // namespace mc

ExperimentReport RunMonteCarloExperiment(const Config& cfg, const ExperimentContext& ctx) {
  const mc::Settings s = mc::Read(cfg, ctx.quick);
  return mc::Sweep(s, "", ctx, mc::SweepOptions{});
}

}  // namespace cmglab
