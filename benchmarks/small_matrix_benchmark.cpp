// Small dense kernels of the hot paths, against Eigen's general ones:
//   SmallCholesky<n> (cmglab/small_cholesky.hpp) vs Eigen LLT / LDLT, factor + solve of an n×m
//   right-hand side (3×3 with m = 1: pinv's FFᵀ; 4×4 with m = 4: lee's B⁻¹[Fᵀ n]);
//   SymmetricEigen3 (cmglab/symmetric_eigen3.hpp) vs SelfAdjointEigenSolver (iterative and
//   computeDirect) on 3×3 Gram matrices A = FFᵀ of the paper's pyramid, and the eigenvalues alone:
//   SymmetricEigenvalues3 vs computeDirect(A, EigenvaluesOnly), which it replaced in
//   ComputeConditioning.
// Each iteration takes the next matrix of a ring of 256 random SPD matrices.
//   build/benchmarks/small_matrix_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

#include "cmglab/kinematics.hpp"
#include "cmglab/small_cholesky.hpp"
#include "cmglab/symmetric_eigen3.hpp"

namespace {

template <int n>
struct Ring {
  using Mat = Eigen::Matrix<double, n, n>;
  std::vector<Mat> A;
  std::vector<Eigen::Matrix<double, n, n == 3 ? 1 : 4>> b;
  Ring() {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g;
    for (int k = 0; k < 256; ++k) {
      Mat M;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) M(i, j) = g(rng);
      A.push_back(M * M.transpose() + 0.1 * Mat::Identity());
      b.emplace_back(decltype(b)::value_type::Random());
    }
  }
};

template <int n>
void BM_SmallCholesky(benchmark::State& state) {
  static const Ring<n> r;
  cmglab::SmallCholesky<n> chol;
  size_t i = 0;
  for (auto _ : state) {
    auto x = r.b[i & 255];
    if (chol.Compute(r.A[i & 255])) chol.SolveInPlace(&x);
    benchmark::DoNotOptimize(x.data());
    ++i;
  }
}

template <int n, typename Solver>
void BM_EigenFactor(benchmark::State& state) {
  static const Ring<n> r;
  size_t i = 0;
  for (auto _ : state) {
    Solver s(r.A[i & 255]);
    auto x = s.solve(r.b[i & 255]).eval();
    benchmark::DoNotOptimize(x.data());
    ++i;
  }
}

const std::vector<cmglab::Mat3>& GramRing() {
  static const std::vector<cmglab::Mat3> ring = [] {
    const cmglab::ArrayModel<4> model(cmglab::MakePyramid(4, cmglab::kDefaultSkew));
    std::mt19937_64 rng(20140101);
    std::uniform_real_distribution<double> u(-3.14159, 3.14159);
    std::vector<cmglab::Mat3> v;
    cmglab::Kinematics<4> k;
    for (int i = 0; i < 256; ++i) {
      cmglab::ComputeKinematics(model, cmglab::VecN<4>(u(rng), u(rng), u(rng), u(rng)), &k);
      v.push_back(k.A);
    }
    return v;
  }();
  return ring;
}

void BM_SymmetricEigen3(benchmark::State& state) {
  const auto& ring = GramRing();
  cmglab::SymmetricEigen3 es;
  size_t i = 0;
  for (auto _ : state) {
    es.Compute(ring[i++ & 255]);
    benchmark::DoNotOptimize(es.vectors().data());
  }
}

void BM_EigenIterative(benchmark::State& state) {
  const auto& ring = GramRing();
  Eigen::SelfAdjointEigenSolver<cmglab::Mat3> es;
  size_t i = 0;
  for (auto _ : state) {
    es.compute(ring[i++ & 255]);
    benchmark::DoNotOptimize(es.eigenvectors().data());
  }
}

void BM_EigenComputeDirect(benchmark::State& state) {
  const auto& ring = GramRing();
  Eigen::SelfAdjointEigenSolver<cmglab::Mat3> es;
  size_t i = 0;
  for (auto _ : state) {
    es.computeDirect(ring[i++ & 255]);
    benchmark::DoNotOptimize(es.eigenvectors().data());
  }
}

void BM_SymmetricEigenvalues3(benchmark::State& state) {
  const auto& ring = GramRing();
  size_t i = 0;
  for (auto _ : state) {
    Eigen::Vector3d v = cmglab::SymmetricEigenvalues3(ring[i++ & 255]);
    benchmark::DoNotOptimize(v.data());
  }
}

void BM_EigenComputeDirectValues(benchmark::State& state) {
  const auto& ring = GramRing();
  Eigen::SelfAdjointEigenSolver<cmglab::Mat3> es;
  size_t i = 0;
  for (auto _ : state) {
    es.computeDirect(ring[i++ & 255], Eigen::EigenvaluesOnly);
    benchmark::DoNotOptimize(es.eigenvalues().data());
  }
}

BENCHMARK_TEMPLATE(BM_SmallCholesky, 3);
BENCHMARK_TEMPLATE(BM_EigenFactor, 3, Eigen::LLT<Eigen::Matrix3d>);
BENCHMARK_TEMPLATE(BM_EigenFactor, 3, Eigen::LDLT<Eigen::Matrix3d>);
BENCHMARK_TEMPLATE(BM_SmallCholesky, 4);
BENCHMARK_TEMPLATE(BM_EigenFactor, 4, Eigen::LLT<Eigen::Matrix4d>);
BENCHMARK_TEMPLATE(BM_EigenFactor, 4, Eigen::LDLT<Eigen::Matrix4d>);
BENCHMARK(BM_SymmetricEigen3);
BENCHMARK(BM_EigenIterative);
BENCHMARK(BM_EigenComputeDirect);
BENCHMARK(BM_SymmetricEigenvalues3);
BENCHMARK(BM_EigenComputeDirectValues);

}  // namespace

BENCHMARK_MAIN();
