// The published escape laws against their authors' own code: DSEA (Valk, Berry & Vallery, JGCD
// 41(5) 2018) and Wie's 2005 logic (their "o-DSR"), replayed on the reference series that the
// authors' MATLAB simulation wrote in GNU Octave (tests/reference/valk2018/README.md: commit,
// Octave version, the de2bi shim, the regeneration command). At every controller sample (10 ms)
// the series give the gimbal angles the law saw, its torque reference τ_r and its command γ̇_c;
// cmglab's law, fed the same angles and u = τ_r / h (h = 10 N m s), in sequence with one workspace
// (DSEA's direction memory is run state), must give the same command. The replay is open-loop: the
// authors' plant (spacecraft dynamics, a 25 ms gimbal servo, RK4 at 1 ms) is theirs, so the check
// is of the law alone, sample by sample, discrete sign choices included.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "cmglab/io/csv.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {
namespace {

constexpr double kValkMomentum = 10.0;  // N m s: J_Wh Omega = 0.02 x 500 in their code

std::filesystem::path ReferenceFile(const std::string& name) {
  return std::filesystem::path(CMGLAB_TEST_SOURCE_DIR) / "tests" / "reference" / "valk2018" / name;
}

struct ReplayStats {
  long rows = 0;
  double max_error = 0;  // max over samples and gimbals of |γ̇_cmglab − γ̇_authors| (rad/s)
  double max_rate = 0;   // max |γ̇_authors|, for scale
  long sign_flips = 0;   // samples whose command differs by more than 1e-6 rad/s
  double first_flip_t = -1;  // the time of the first one
  long ambiguous = 0;  // samples skipped: σ2 = σ3, so u_3 (the damping direction) is not unique
};

ReplayStats Replay(const std::string& file, const LawOptions& o) {
  const CsvTable t = ReadCsvTable(ReferenceFile(file));
  EXPECT_TRUE(t.ok) << file;
  auto col = [&](const std::string& c) {
    const int k = t.Column(c);
    EXPECT_GE(k, 0) << file << ": no column " << c;
    return static_cast<size_t>(k);
  };
  // Their array is Wie's pyramid at beta = acos 0.6, the axes of cmglab's pyramid4 (checked by
  // the first sample: any other convention would differ there already).
  const ArrayModel<4> model(MakePyramid(4, std::acos(0.6)));
  const auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  ws.diagnostics = false;
  SteerResult<4> r;
  ReplayStats s;
  for (size_t row = 0; row < t.rows.size(); ++row) {
    Eigen::Vector4d gamma, ref;
    Eigen::Vector3d tau;
    for (int i = 0; i < 4; ++i) {
      gamma[i] = t.NumberAt(row, col("gamma_" + std::to_string(i + 1)));
      ref[i] = t.NumberAt(row, col("gamma_dot_c_" + std::to_string(i + 1)));
    }
    for (int i = 0; i < 3; ++i) tau[i] = t.NumberAt(row, col("tau_r_" + std::to_string(i + 1)));
    law->Compute(model, gamma, tau / kValkMomentum, t.NumberAt(row, col("t")), &ws, &r);
    // At a state with σ2 = σ3 (γ = 0 of the pyramid: 0.8485 twice) the law's α u_3 u_3ᵀ depends
    // on which unit vector of that plane the SVD returns (LAPACK's there, Eigen's here), so the
    // law itself is not defined to round-off: such samples are counted, not compared.
    const Eigen::Vector3d sv =
        Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>>(ws.index.kin.F).singularValues();
    if (sv[1] - sv[2] < 1e-9 * sv[0]) {
      ++s.ambiguous, ++s.rows;
      continue;
    }
    const double e = (r.rates - ref).cwiseAbs().maxCoeff();
    s.max_error = std::max(s.max_error, e);
    s.max_rate = std::max(s.max_rate, ref.cwiseAbs().maxCoeff());
    if (e > 1e-6 && s.sign_flips++ == 0) s.first_flip_t = t.NumberAt(row, col("t"));
    ++s.rows;
  }
  return s;
}

struct ReplayCase {
  const char* file;
  const char* law;
  Eigen::Vector4d w;  // Wie's weights W_i (their FIG5 configuration: 0.001, 0.1, 0.1, 0.1)
  long rows;
  long ambiguous;  // samples at σ2 = σ3 (the start at γ = 0 of Figs. 4 and 5)
};

class EscapeLawReplay : public ::testing::TestWithParam<ReplayCase> {};

TEST_P(EscapeLawReplay, EveryControllerSampleGivesTheAuthorsCommand) {
  const ReplayCase& c = GetParam();
  LawOptions o;
  o.law = c.law;
  o.W = c.w.asDiagonal();
  const ReplayStats s = Replay(c.file, o);
  EXPECT_EQ(s.rows, c.rows) << c.file;
  EXPECT_EQ(s.ambiguous, c.ambiguous) << c.file;
  EXPECT_EQ(s.sign_flips, 0) << c.file << ": samples whose command differs, the first at t = "
                             << s.first_flip_t << " s";
  // Round-off only: the SVD (theirs, LAPACK) against cmglab's symmetric eigen-solve of F Fᵀ and
  // the solves in a different order, on rates up to s.max_rate.
  EXPECT_LT(s.max_error, 1e-9 * std::max(1.0, s.max_rate))
      << c.file << ": max |difference| " << s.max_error << " rad/s, max |rate| " << s.max_rate;
}

const Eigen::Vector4d kOnes = Eigen::Vector4d::Ones();
INSTANTIATE_TEST_SUITE_P(Valk2018, EscapeLawReplay,
                         ::testing::Values(ReplayCase{"fig4_dsea.csv", "dsea", kOnes, 501, 1},
                                           ReplayCase{"fig5_dsea.csv", "dsea", kOnes, 601, 1},
                                           ReplayCase{"fig6_dsea.csv", "dsea", kOnes, 1001, 0},
                                           ReplayCase{"fig5_odsr.csv", "wie2005",
                                                      Eigen::Vector4d(1e-3, 0.1, 0.1, 0.1), 601, 1},
                                           ReplayCase{"fig6_odsr.csv", "wie2005", kOnes, 1001, 0}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

// The replay must be able to fail: a DSEA whose perturbation is switched off (d0 = 0, i.e. the
// SDA law with the same damping) or scaled (d0 = 3.3 instead of 3), and Wie's law with the
// weights of the wrong figure, do not reproduce the authors' commands.
TEST(EscapeLawReplayControls, AChangedParameterIsCaught) {
  LawOptions o;
  o.law = "dsea";
  o.parameters["dsea.d0"] = 0.0;
  EXPECT_GT(Replay("fig6_dsea.csv", o).sign_flips, 100);
  o.parameters = {{"dsea.d0", 3.3}};
  EXPECT_GT(Replay("fig5_dsea.csv", o).max_error, 1e-3);
  LawOptions w;
  w.law = "wie2005";  // W = I, but Fig. 5 ran with W = diag(0.001, 0.1, 0.1, 0.1)
  EXPECT_GT(Replay("fig5_odsr.csv", w).max_error, 1e-2);
}

// Hand-derived values at the first sample of Fig. 6 (γ = (−90°, 180°, 90°, 0), u = (−1, 0, 0)):
// σ = (1.6492, 1.1314, 0), the four gimbals all anti-saturated, |γ̇_s| = (1.08, 3, 1.08, 3),
// the minimising direction (+1, −1, +1, −1) applied negated on first activation (Algorithm 2's
// tie), so γ̇_s = (−1.08, 3, −1.08, 3) — the paper's "θ2 = θ4 = 1, θ1 = θ3 = −1"; α = 0.116765.
TEST(EscapeLaws, DseaFirstStepOfFigure6ByHand) {
  const ArrayModel<4> model(MakePyramid(4, std::acos(0.6)));
  LawOptions o;
  o.law = "dsea";
  const auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  const double d = std::numbers::pi / 180;
  law->Compute(model, Eigen::Vector4d(-90 * d, 180 * d, 90 * d, 0), Eigen::Vector3d(-1, 0, 0), 0,
               &ws, &r);
  EXPECT_NEAR(r.diagnostics.sr_lambda, 0.0625 * std::exp(10 * 0.0625), 1e-12)
      << "alpha at sigma_3 = 0";
  const Eigen::Vector4d expect(-1.609412, 2.682353, -1.609412, 2.682353);
  EXPECT_LT((r.rates - expect).cwiseAbs().maxCoeff(), 1e-6) << r.rates.transpose();
}

// docs/steering.md#law-parameters prints LawParameterTable() between its markers: the table of the
// declared parameters is derived from the declarations, not written twice.
TEST(LawParameters, DocsTableIsTheDeclarations) {
  const std::string doc = [] {
    std::ifstream in(std::filesystem::path(CMGLAB_TEST_SOURCE_DIR) / "docs" / "steering.md");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  const std::string begin = "<!-- law-parameters: begin (LawParameterTable) -->\n",
                    end = "<!-- law-parameters: end -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), LawParameterTable())
      << "regenerate the table in docs/steering.md from LawParameterTable()";
}

}  // namespace
}  // namespace cmglab
