#include "cli_util.hpp"

#include <cmath>
#include <iostream>

namespace cmglab::cli {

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

void PrintJson(const nlohmann::ordered_json& j) { std::cout << j.dump() << std::endl; }

void PrintReport(const ExperimentReport& rep) {
  std::cerr << "cmglab: " << rep.kind << ": wrote " << rep.dir.string() << std::endl;
  for (const auto& n : rep.notes)
    std::cerr << "cmglab: " << rep.kind << ": note: " << n << std::endl;
  for (const auto& w : rep.warnings)
    std::cerr << "cmglab: " << rep.kind << ": warning: " << w << std::endl;
}

}  // namespace cmglab::cli
