// The 4-CMG spacecraft hot path allocates nothing (STYLE.md point 5): one closed-loop evaluation
// (eq. 25 → steering law → eq. 4) and a whole RK4 run without recording, for every analytic law.
// Allocations are counted by interposing malloc (operator new and Eigen both end there). Under
// AddressSanitizer or ThreadSanitizer, which own malloc (TSan's start-up crashes in an interposed
// one), the count is not available and the tests are skipped.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "cmglab/sim/spacecraft_simulation.hpp"

// GCC defines __SANITIZE_ADDRESS__; Clang 14 only answers __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define CMGLAB_UNDER_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(CMGLAB_UNDER_SANITIZER)
#define CMGLAB_COUNT_MALLOC 0
#else
#define CMGLAB_COUNT_MALLOC 1
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* __libc_malloc(size_t);
extern "C" void* malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
#endif

namespace cmglab {
namespace {

struct Counter {
  Counter() {
#if CMGLAB_COUNT_MALLOC
    g_mallocs = 0;
    g_counting = true;
#endif
  }
  long Stop() {
#if CMGLAB_COUNT_MALLOC
    g_counting = false;
    return g_mallocs;
#else
    return 0;
#endif
  }
};

LawOptions Law(const std::string& name, IndexId id = IndexId::kV3) {
  LawOptions o;
  o.law = name;
  o.index = id;
  o.rho = 0.1;
  return o;
}

class HotPath : public ::testing::TestWithParam<LawOptions> {
 protected:
  void SetUp() override {
    if (!CMGLAB_COUNT_MALLOC) GTEST_SKIP() << "malloc is not countable under a sanitizer";
  }
};

TEST_P(HotPath, ClosedLoopEvaluationDoesNotAllocate) {
  const double d = std::numbers::pi / 180;
  for (InertiaModel im : {InertiaModel::kPaper, InertiaModel::kConsistent}) {
    SpacecraftParameters p;
    p.inertia = im;
    const SpacecraftModel<4> m(MakePyramid(4, kDefaultSkew), p);
    const auto law = MakeSteeringLaw<4>(GetParam());
    RateControlOptions ctrl;
    ctrl.tau_i = TauIMode::kFixedPoint;
    ClosedLoopWorkspace<4> ws;
    ClosedLoopEvaluation<4> e;
    const Eigen::Vector4d gamma(0, -85 * d, 0, 95 * d), rates(0.1, -0.2, 0.3, 0.05),
        acc(0.01, 0.0, -0.02, 0.03);
    const Eigen::Vector3d omega(0.01, 0.05, -0.01);
    EvaluateClosedLoop<4>(*law, m, ctrl, 0.0, omega, gamma, rates, acc, &ws, &e);  // warm-up
    Counter c;
    for (int k = 0; k < 100; ++k) {
      ws.steer.diagnostics = k % 2 == 0;
      EvaluateClosedLoop<4>(*law, m, ctrl, 0.1 * k, omega, gamma + 0.01 * k * rates, rates, acc,
                            &ws, &e);
    }
    EXPECT_EQ(c.Stop(), 0) << "allocations in EvaluateClosedLoop<4> for law " << GetParam().law
                           << " (" << ToString(GetParam().index) << "), " << ToString(im);
  }
}

// A whole run without recording allocates only a bounded number of times (the result's
// final_gamma), independent of the number of steps.
TEST_P(HotPath, RunAllocationsDoNotGrowWithSteps) {
  const double d = std::numbers::pi / 180;
  const SpacecraftModel<4> m(MakePyramid(4, kDefaultSkew), SpacecraftParameters{});
  const auto law = MakeSteeringLaw<4>(GetParam());
  const Eigen::Vector4d g0(10 * d, 55 * d, 45 * d, -10 * d);
  const Eigen::Vector3d w0(0.01, 0.05, -0.01);
  SpacecraftRunOptions ro;
  ro.record = false;
  long counts[2];
  for (int j = 0; j < 2; ++j) {
    ro.duration = j == 0 ? 1.0 : 20.0;
    Counter c;
    const SpacecraftRunResult r = RunRateControl<4>(*law, m, g0, w0, ro);
    counts[j] = c.Stop();
    ASSERT_GT(r.stats.steps, 0);
  }
  EXPECT_EQ(counts[0], counts[1]) << "allocations grow with the number of steps";
  EXPECT_LE(counts[1], 2) << "expected at most the result's final_gamma";
}

// The counter itself: a heap vector and a dynamic Eigen vector are seen.
TEST(HotPathCounter, SeesAllocations) {
  if (!CMGLAB_COUNT_MALLOC) GTEST_SKIP() << "malloc is not countable under a sanitizer";
  Counter c;
  std::vector<double> v(10);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
  const long n = c.Stop();
  EXPECT_GE(n, 2) << "the malloc interposition does not work";
  EXPECT_EQ(v.size() + x.size(), 20u);
}

INSTANTIATE_TEST_SUITE_P(Laws, HotPath,
                         ::testing::Values(Law("pinv"), Law("lee", IndexId::kV1),
                                           Law("lee", IndexId::kV2), Law("lee", IndexId::kV3),
                                           Law("lee", IndexId::kV4), Law("lee", IndexId::kV5),
                                           Law("lee", IndexId::kV6), Law("lee", IndexId::kV7),
                                           Law("sr"), Law("gsr"), Law("sda"), Law("lg")),
                         [](const auto& info) {
                           return info.param.law +
                                  (info.param.law == "lee" ? ToString(info.param.index) : "");
                         });

}  // namespace
}  // namespace cmglab
