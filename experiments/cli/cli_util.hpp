// Shared by the cmglab subcommands: the usage-error type, JSON numbers, printing results.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "../runner/experiment.hpp"

namespace cmglab::cli {

// Bad command-line input found after parsing (a wrong number of angles, …): printed as one line
// "cmglab: error: …" on stderr, exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// JSON has no infinity: +∞ → "inf", −∞ → "-inf" (documented in docs/cli.md); finite numbers are
// written at full precision (shortest round-trip form).
nlohmann::ordered_json Num(double x);
nlohmann::ordered_json Vector(const Eigen::VectorXd& v);
nlohmann::ordered_json Matrix(const Eigen::MatrixXd& m);

// The result of eval, steer, singular, envelope: one line of JSON on stdout.
void PrintJson(const nlohmann::ordered_json& j);

// The action (commands.hpp) of such a subcommand: -1 if `cmd` was not chosen, else prints
// make_json() and returns 0.
template <class MakeJson>
std::function<int()> JsonAction(const CLI::App* cmd, MakeJson make_json) {
  return [cmd, make_json]() -> int {
    if (!*cmd) return -1;
    PrintJson(make_json());
    return 0;
  };
}

// "cmglab: <kind>: wrote DIR" and its notes, on stderr (run, sweep, merge).
void PrintReport(const ExperimentReport& rep);

}  // namespace cmglab::cli
