// EVALUATION.md (experiments/runner/evaluation.cpp, evaluation_inputs.cpp): every number comes
// from the experiments' summaries, an absent number says why ("n/a": the experiment did not run;
// "—": its TOML does not list the case), and a case that the TOML lists but the summary lacks is
// an error naming it — never a silent "n/a" — with nothing written.
#include "evaluation.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {
namespace fs = std::filesystem;

const fs::path kSource = CMGLAB_TEST_SOURCE_DIR;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A results tree holding copies of the four committed summaries the evaluation reads.
struct Results {
  fs::path dir = fs::temp_directory_path() / ("cmglab_evaluation_" + std::to_string(::getpid()));
  Results() {
    fs::remove_all(dir);
    for (const char* e :
         {"index_comparison", "torque_generation", "spacecraft_control", "monte_carlo"}) {
      fs::create_directories(dir / e);
      fs::copy_file(kSource / "results" / e / "summary.csv", dir / e / "summary.csv");
    }
  }
  ~Results() { fs::remove_all(dir); }
  fs::path Summary(const std::string& e) const { return dir / e / "summary.csv"; }
  // Removes every line of E's summary that contains NEEDLE; returns how many were removed.
  int DropLines(const std::string& e, const std::string& needle) const {
    std::istringstream in(Read(Summary(e)));
    std::string out, line;
    int n = 0;
    while (std::getline(in, line)) {
      if (line.find(needle) != std::string::npos) {
        ++n;
        continue;
      }
      out += line + "\n";
    }
    Write(Summary(e), out);
    return n;
  }
};

// The Markdown row whose first cells are CELLS ("| V3 | paper = exact |" …), or "".
std::string Row(const std::string& md, const std::string& start) {
  const size_t i = md.find("\n" + start);
  if (i == std::string::npos) return "";
  return md.substr(i + 1, md.find('\n', i + 1) - i - 1);
}

TEST(Evaluation, NumbersComeFromTheSummariesAndAbsentOnesSayWhy) {
  Results r;
  cmglab::WriteEvaluation(r.dir, kSource / "experiments", cmglab::BenchmarkPass{});
  const std::string md = Read(r.dir / "EVALUATION.md");
  // lee-V3's maximum torque error, as torque_generation/summary.csv has it (4 digits).
  const std::string tg = Read(r.Summary("torque_generation"));
  ASSERT_NE(tg.find("\nlee-V3,"), std::string::npos);
  EXPECT_NE(Row(md, "| V3 | paper = exact |").find("| 943.7 |"), std::string::npos) << md;
  // spacecraft_control.toml runs only the paper's Hessian mode: V1 exact is "—", not "n/a",
  // and the split table repeats the mode column, so the row says which mode it is.
  const std::string v1_exact =
      Row(md.substr(md.find("| index | mode | peak rate I1")), "| V1 | exact |");
  EXPECT_EQ(v1_exact, "| V1 | exact | — | — | — | — | — | — |") << md;
  // monte_carlo.toml has no gsr case.
  EXPECT_NE(Row(md, "| gsr |").find("| — |"), std::string::npos);
  // No benchmark pass: timings are "n/a".
  EXPECT_NE(Row(md, "| pinv |").rfind("| pinv | n/a |", 0), std::string::npos)
      << Row(md, "| pinv |");
}

TEST(Evaluation, AnExperimentThatDidNotRunIsNotApplicable) {
  Results r;
  fs::remove_all(r.dir / "monte_carlo");
  cmglab::WriteEvaluation(r.dir, kSource / "experiments", cmglab::BenchmarkPass{});
  const std::string pinv = Row(Read(r.dir / "EVALUATION.md"), "| pinv |");
  EXPECT_EQ(pinv.substr(pinv.rfind("| ", pinv.size() - 3)), "| n/a |") << pinv;
}

TEST(Evaluation, AListedCaseMissingFromItsSummaryIsAnErrorNamingIt) {
  Results r;
  ASSERT_EQ(r.DropLines("torque_generation", "lee-V2-th0.1,"), 1);
  try {
    cmglab::WriteEvaluation(r.dir, kSource / "experiments", cmglab::BenchmarkPass{});
    FAIL() << "a missing listed case was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("lee-V2-th0.1"), std::string::npos) << what;
    EXPECT_NE(what.find("torque_generation/summary.csv"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(r.dir / "EVALUATION.md"));
  EXPECT_FALSE(fs::exists(r.dir / "evaluation.csv"));
}

TEST(Evaluation, AMissingIndexRowOrColumnIsAnErrorNamingIt) {
  Results r;
  ASSERT_EQ(r.DropLines("index_comparison", "V5,"), 1);
  EXPECT_THROW(
      {
        try {
          cmglab::WriteEvaluation(r.dir, kSource / "experiments", cmglab::BenchmarkPass{});
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("index = V5"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
  Results r2;
  std::string sc = Read(r2.Summary("spacecraft_control"));
  sc.replace(sc.find("max_rate_norm"), 13, "peak_rate_norm");
  Write(r2.Summary("spacecraft_control"), sc);
  try {
    cmglab::WriteEvaluation(r2.dir, kSource / "experiments", cmglab::BenchmarkPass{});
    FAIL() << "a renamed column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'max_rate_norm'"), std::string::npos) << e.what();
  }
}

TEST(Evaluation, ACaseTheTomlDoesNotListIsADash) {
  Results r;
  ASSERT_EQ(r.DropLines("torque_generation", "lee-V2-th0.1,"), 1);
  // The same experiments folder, but torque_generation.toml without lee-V2-th0.1.
  const fs::path exp = r.dir / "experiments";
  fs::create_directories(exp);
  for (const char* e : {"index_comparison", "spacecraft_control", "monte_carlo"})
    fs::copy_file(kSource / "experiments" / (std::string(e) + ".toml"),
                  exp / (std::string(e) + ".toml"));
  std::string tg = Read(kSource / "experiments" / "torque_generation.toml");
  const size_t at = tg.find("\"lee-V2-th0.1\",");
  ASSERT_NE(at, std::string::npos);
  tg.erase(at, std::string("\"lee-V2-th0.1\",").size());
  Write(exp / "torque_generation.toml", tg);
  cmglab::WriteEvaluation(r.dir, exp, cmglab::BenchmarkPass{});
  const std::string md = Read(r.dir / "EVALUATION.md");
  EXPECT_NE(md.find("V2 107.4 -> —"), std::string::npos) << md.substr(0, 2000);
}

}  // namespace
