// Runs one hot path a given number of times, for instruction counts under callgrind or perf
// (a plain program, not a timing). The instructions of one call are the difference of two runs
// divided by the difference of their counts, which cancels start-up and set-up:
//
//   d=build/benchmarks/hot_path_driver
//   for n in 10000 20000; do
//     valgrind --tool=callgrind --callgrind-out-file=/dev/null $d lee_V3 $n 2>&1 | grep refs
//   done
//
// Rows (the same states as the Google Benchmark programs: seeds and rings of 256):
//   classify_singular | classify_near | classify_random       ClassifySingularity<4>
//   V1|V2|V4|V6_value, V1|V2|V4|V6_hessian (exact mode)      EvaluateIndex<4>
//   pinv | lee_V3                                            SteeringLaw<4>::Compute, rates only
//   kinematics                                               ComputeKinematics<4>
//   conditioning                                ComputeConditioning<4> (σ, κ, det) on the
//                                               kinematics' A, determinant data included
//   torque_evaluate | torque_sequence                        a Monte Carlo-like torque profile
//                                      (3 channels × 2 sinusoids) at t = k·dt: TorqueProfile's
//                                      Evaluate (libm sin) or its Sequence (recurrence)
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/singularity/classify.hpp"
#include "cmglab/singularity/surfaces.hpp"
#include "cmglab/steering/law.hpp"

namespace {

using namespace cmglab;

double g_sink = 0;  // keeps the results alive

std::vector<Eigen::Vector4d> ClassifyRing(const std::string& which) {
  const Array a = MakePyramid(4, kDefaultSkew);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::vector<Eigen::Vector4d> ring;
  for (int k = 0; k < 256; ++k) {
    Eigen::Vector4d g;
    if (which == "random") {
      for (int i = 0; i < 4; ++i) g[i] = angle(rng);
    } else {
      Eigen::VectorXi eps(4);
      for (int i = 0; i < 4; ++i) eps[i] = (rng() & 1) ? 1 : -1;
      g = SingularGimbalAngles(a, Vec3(nd(rng), nd(rng), nd(rng)), eps);
      if (which == "near") {
        for (int i = 0; i < 4; ++i) g[i] += 1e-6 * nd(rng);
      }
    }
    ring.push_back(g);
  }
  return ring;
}

void Classify(const std::string& which, long count) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const auto ring = ClassifyRing(which);
  const SingularityOptions options;
  for (long i = 0; i < count; ++i) {
    g_sink += ClassifySingularity<4>(model, ring[i & 255], options).sigma3;
  }
}

void Index(IndexId id, Order order, long count) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  std::mt19937_64 rng(20140101);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  std::vector<VecN<4>> ring;
  for (int k = 0; k < 256; ++k) ring.emplace_back(u(rng), u(rng), u(rng), u(rng));
  IndexWorkspace<4> ws;
  IndexResult<4> r;
  for (long i = 0; i < count; ++i) {
    EvaluateIndex<4>(id, {HessianMode::kExact, 0.0}, model, ring[i & 255], order, &ws, &r);
    g_sink += r.value;
  }
}

void Law(const std::string& name, long count) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> a(-3.14159, 3.14159), t(-1, 1);
  std::vector<Eigen::Vector4d> gammas;
  std::vector<Eigen::Vector3d> torques;
  for (int i = 0; i < 256; ++i) {
    gammas.emplace_back(a(rng), a(rng), a(rng), a(rng));
    torques.emplace_back(t(rng), t(rng), t(rng));
  }
  LawOptions o;
  o.law = name;
  o.index = IndexId::kV3;
  o.hessian = HessianMode::kPaper;
  auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  ws.diagnostics = false;
  SteerResult<4> r;
  for (long i = 0; i < count; ++i) {
    law->Compute(model, gammas[i & 255], torques[i & 255], 0.001 * i, &ws, &r);
    g_sink += r.rates[0];
  }
}

void Kin(long count) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  std::vector<VecN<4>> ring;
  for (int k = 0; k < 256; ++k) ring.emplace_back(u(rng), u(rng), u(rng), u(rng));
  Kinematics<4> k;
  for (long i = 0; i < count; ++i) {
    ComputeKinematics(model, ring[i & 255], &k);
    g_sink += k.A(0, 0);
  }
}

void Conditioning(long count) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  std::vector<IndexWorkspace<4>> ring(256);
  for (auto& ws : ring) ComputeKinematics(model, VecN<4>(u(rng), u(rng), u(rng), u(rng)), &ws.kin);
  IndexResult<4> r;
  for (long i = 0; i < count; ++i) {
    ComputeConditioning<4>(&ring[i & 255], &r);
    g_sink += r.condition_number;
  }
}

void Torque(bool sequence, long count) {
  TorqueProfile p = TorqueProfile::Constant(Vec3::Zero());
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> a(0.2, 0.6), w(1, 3), phi(-3.14, 3.14);
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j < 2; ++j) p.AddSinusoid(c, a(rng), w(rng), phi(rng));
  const double dt = 0.001;
  TorqueProfile::Sequence seq(p, dt);
  double out[3];
  for (long k = 0; k < count; ++k) {
    if (sequence) {
      seq.Evaluate(k, out);
    } else {
      p.Evaluate(k * dt, out);
    }
    g_sink += out[0] + out[1] + out[2];
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: hot_path_driver ROW COUNT\n");
    return 2;
  }
  const std::string row = argv[1];
  const long count = std::atol(argv[2]);
  const std::string idx = row.substr(0, 2), what = row.size() > 3 ? row.substr(3) : "";
  if (row.rfind("classify_", 0) == 0) {
    Classify(row.substr(9), count);
  } else if (row == "pinv") {
    Law("pinv", count);
  } else if (row == "lee_V3") {
    Law("lee", count);
  } else if (row == "kinematics") {
    Kin(count);
  } else if (row == "conditioning") {
    Conditioning(count);
  } else if (row == "torque_evaluate" || row == "torque_sequence") {
    Torque(row == "torque_sequence", count);
  } else if ((what == "value" || what == "hessian") &&
             (idx == "V1" || idx == "V2" || idx == "V4" || idx == "V6")) {
    Index(IndexIdFromString(idx), what == "value" ? Order::kValue : Order::kHessian, count);
  } else {
    std::fprintf(stderr, "hot_path_driver: unknown row '%s'\n", row.c_str());
    return 2;
  }
  std::printf("%g\n", g_sink);
  return 0;
}
