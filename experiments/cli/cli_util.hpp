// Helpers shared by the cmglab subcommands: argument parsing with one-line errors, JSON numbers.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmglab::cli {

// Bad command-line input: printed as one line on stderr, exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "10,55,45,-10" → numbers; throws UsageError naming the option and the bad element.
std::vector<double> ParseList(const std::string& option, const std::string& text);
double ParseNumber(const std::string& option, const std::string& text);

// JSON has no infinity: +∞ → "inf", −∞ → "-inf" (documented in the README); finite numbers are
// written at full precision (shortest round-trip form).
nlohmann::ordered_json Num(double x);
nlohmann::ordered_json Vector(const Eigen::VectorXd& v);
nlohmann::ordered_json Matrix(const Eigen::MatrixXd& m);

// Angles from --gamma (radians) or --gamma-deg (degrees); exactly one must be given.
Eigen::VectorXd ReadAngles(const std::string& gamma, const std::string& gamma_deg, int expected);

}  // namespace cmglab::cli
