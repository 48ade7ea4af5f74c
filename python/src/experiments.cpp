// cmglab.run, cmglab.sweep, cmglab.merge: the experiment runner (experiments/runner, the library
// behind `cmglab run`, `sweep` and `merge`), with the GIL released while it runs.
#include <iostream>

#include "bindings.hpp"
#include "experiment.hpp"
#include "monte_carlo.hpp"

namespace cmglab::py_bind {

namespace {

py::dict Report(const ExperimentReport& r) {
  py::dict d;
  d["kind"] = r.kind;
  d["dir"] = r.dir.string();
  d["notes"] = r.notes;
  d["warnings"] = r.warnings;
  return d;
}

ExperimentContext Context(const std::string& out, bool quick, bool plots, bool verbose) {
  if (out.empty()) throw std::invalid_argument("out: an output directory is required");
  return ExperimentContext{out, quick, plots, verbose ? &std::cerr : nullptr};
}

}  // namespace

void BindExperiments(py::module_& m) {
  m.def(
      "_run",
      [](const std::string& file, const std::string& out, bool quick, bool plots, bool verbose) {
        const ExperimentContext ctx = Context(out, quick, plots, verbose);
        ExperimentReport r;
        {
          py::gil_scoped_release release;
          r = RunExperimentFile(file, ctx);
        }
        return Report(r);
      },
      py::arg("file"), py::arg("out"), py::arg("quick"), py::arg("plots"), py::arg("verbose"),
      "Runs an experiment TOML file into OUT/<kind>/ (cmglab.run is the documented entry point).");
  m.def(
      "_sweep",
      [](const std::string& file, const std::string& out, int threads,
         const std::optional<std::string>& shard, bool quick, bool plots, bool verbose) {
        const ExperimentContext ctx = Context(out, quick, plots, verbose);
        if (threads < 0) throw std::invalid_argument("threads: must be >= 0");
        mc::SweepOptions o;
        o.threads = threads;
        if (shard) o.shard = mc::ParseShardSpec(*shard);
        ExperimentReport r;
        {
          py::gil_scoped_release release;
          r = mc::RunMonteCarloSweep(file, ctx, o);
        }
        return Report(r);
      },
      py::arg("file"), py::arg("out"), py::arg("threads"), py::arg("shard"), py::arg("quick"),
      py::arg("plots"), py::arg("verbose"),
      "Runs a Monte Carlo experiment (cmglab.sweep is the documented entry point).");
  m.def(
      "_merge",
      [](const std::vector<std::string>& shards, const std::string& out, bool plots, bool verbose) {
        const ExperimentContext ctx = Context(out, false, plots, verbose);
        std::vector<std::filesystem::path> dirs(shards.begin(), shards.end());
        ExperimentReport r;
        {
          py::gil_scoped_release release;
          r = mc::MergeMonteCarloShards(dirs, ctx);
        }
        return Report(r);
      },
      py::arg("shards"), py::arg("out"), py::arg("plots"), py::arg("verbose"),
      "Merges Monte Carlo shard folders (cmglab.merge is the documented entry point).");
  m.def("experiment_kinds", &ExperimentKinds,
        "The experiment kinds a TOML file may name with experiment = \"...\".");
}

}  // namespace cmglab::py_bind
