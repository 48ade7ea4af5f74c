#include "cli_util.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

namespace cmglab::cli {

double ParseNumber(const std::string& option, const std::string& text) {
  std::string s = text;
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (!s.empty() && s.front() == '+') s.erase(s.begin());
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(option + ": '" + text + "' is not a finite number");
  return v;
}

std::vector<double> ParseList(const std::string& option, const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(ParseNumber(option, item));
  if (v.empty() || (!text.empty() && text.back() == ','))
    throw UsageError(option + ": expected a comma-separated list of numbers, got '" + text + "'");
  return v;
}

nlohmann::ordered_json Num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::ordered_json Vector(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}

nlohmann::ordered_json Matrix(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < m.rows(); ++i) a.push_back(Vector(m.row(i).transpose()));
  return a;
}

Eigen::VectorXd ReadAngles(const std::string& gamma, const std::string& gamma_deg, int expected) {
  if (gamma.empty() == gamma_deg.empty())
    throw UsageError("give the gimbal angles with exactly one of --gamma (rad) or --gamma-deg");
  const bool deg = !gamma_deg.empty();
  const std::string opt = deg ? "--gamma-deg" : "--gamma";
  const auto v = ParseList(opt, deg ? gamma_deg : gamma);
  if (static_cast<int>(v.size()) != expected)
    throw UsageError(opt + ": expected " + std::to_string(expected) + " angles, got " +
                     std::to_string(v.size()));
  Eigen::VectorXd g(v.size());
  for (size_t i = 0; i < v.size(); ++i) g[i] = deg ? v[i] * std::numbers::pi / 180 : v[i];
  return g;
}

}  // namespace cmglab::cli
