// `rigflow trim` and `rigflow linearize` end to end: a linear plant whose equilibrium and
// matrices are known in closed form, the pendulum of paper 000, and the error paths.
#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tests/support/json_numbers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// dx/dt = A x + B u, y = C x + D u: equilibrium x = -A^-1 B u.
//   A = [[-1, 2], [0, -4]], B = [1, 3]^T: x1 = 3u/4, x0 = u + 2 x1 = 2.5 u.
const char* kLinear = R"(rigflow: 1
name: linear_plant
parameters:
  level: 2
blocks:
  u: {type: constant, value: level}
  plant: {type: state_space, A: [[-1, 2], [0, -4]], B: [[1], [3]], C: [[1, 0], [0, 1]], D: [[0.5], [0]], x0: [0.5, 0]}
wires:
  - u.out -> plant.in
simulation: {t_end: 1}
)";

TEST(TrimCommand, LinearPlantEquilibriumInClosedForm) {
  const std::string file = write_file("trim_linear.yaml", kLinear);
  CommandResult r = run_rigflow("trim " + file + " --block plant --fix in=2*level --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto x = json_numbers(r.out, "x"), u = json_numbers(r.out, "u"), y = json_numbers(r.out, "y");
  ASSERT_EQ(x.size(), 2u) << r.out;
  EXPECT_NEAR(x[0], 2.5 * 4, 1e-12);
  EXPECT_NEAR(x[1], 0.75 * 4, 1e-12);
  EXPECT_EQ(u, std::vector<double>{4.0});
  ASSERT_EQ(y.size(), 2u);
  EXPECT_NEAR(y[0], 10 + 0.5 * 4, 1e-12);
  // The other way round: fix a state, solve for the input.
  r = run_rigflow("trim " + file + " --block plant --fix x1=3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(json_numbers(r.out, "u").at(0), 4.0, 1e-12);
  EXPECT_NEAR(json_numbers(r.out, "x").at(0), 10.0, 1e-12);
  // The human-readable form names states and inputs.
  r = run_rigflow("trim " + file + " --block plant --fix in=4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("x0 = 10"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in = 4"), std::string::npos) << r.out;
}

TEST(LinearizeCommand, LinearPlantReturnsItsMatrices) {
  const std::string file = write_file("linearize_linear.yaml", kLinear);
  for (const std::string at : {"--at initial", "--at trim --fix in=1"}) {
    CommandResult r = run_rigflow("linearize " + file + " --block plant " + at + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<double> A{-1, 2, 0, -4}, B{1, 3}, C{1, 0, 0, 1}, D{0.5, 0};
    auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
      if (got.size() != want.size()) return false;
      for (size_t i = 0; i < got.size(); ++i)
        if (std::abs(got[i] - want[i]) > 1e-9) return false;
      return true;
    };
    EXPECT_TRUE(near(json_numbers(r.out, "A"), A)) << r.out;
    EXPECT_TRUE(near(json_numbers(r.out, "B"), B)) << r.out;
    EXPECT_TRUE(near(json_numbers(r.out, "C"), C)) << r.out;
    EXPECT_TRUE(near(json_numbers(r.out, "D"), D)) << r.out;
    const auto x0 = json_numbers(r.out, "x0"), u0 = json_numbers(r.out, "u0");
    if (at == "--at initial") {
      EXPECT_EQ(x0, (std::vector<double>{0.5, 0}));
      EXPECT_EQ(u0, std::vector<double>{2.0});  // what the constant feeds at t = 0
    } else {
      ASSERT_EQ(x0.size(), 2u);
      EXPECT_NEAR(x0[0], 2.5, 1e-12);
      EXPECT_EQ(u0, std::vector<double>{1.0});
    }
  }
  // Whole diagram, from the constant's value to the plant output: the same A and B.
  CommandResult r = run_rigflow("linearize " + file + " --input u --output plant.out[0] --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto A = json_numbers(r.out, "A"), B = json_numbers(r.out, "B"), D = json_numbers(r.out, "D");
  ASSERT_EQ(A.size(), 4u);
  EXPECT_NEAR(A[1], 2, 1e-9);
  EXPECT_NEAR(A[3], -4, 1e-9);
  ASSERT_EQ(B.size(), 2u);
  EXPECT_NEAR(B[1], 3, 1e-9);
  EXPECT_EQ(D.size(), 1u);
  EXPECT_NEAR(D.at(0), 0.5, 1e-9);
}

// --discrete: the linearised plant (kLinear) discretised, against scipy.signal.cont2discrete of
// the same matrices (tests/framework/control/reference/c2d_dare_reference.py, model cli_linear).
TEST(LinearizeCommand, DiscreteModelMatchesScipy) {
  const std::string file = write_file("linearize_discrete.yaml", kLinear);
  for (const std::string method : {"zoh", "tustin"}) {
    const auto rows = read_reference_csv("tests/framework/control/reference/c2d_cli_linear_" + method + ".csv");
    ASSERT_EQ(rows.size(), 9u);
    const double h = reference_matrix(rows[0])(0, 0);
    std::ostringstream period;
    period.precision(17);
    period << h;
    CommandResult r =
        run_rigflow("linearize " + file + " --block plant --at initial --json --discrete " + period.str() + " --method " + method);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const char* keys[] = {"Ad", "Bd", "Cd", "Dd"};
    for (int i = 0; i < 4; ++i) {
      const Eigen::MatrixXd want = reference_matrix(rows[5 + i]);
      const std::vector<double> got = json_numbers(r.out, keys[i]);
      ASSERT_EQ(got.size(), static_cast<size_t>(want.size())) << keys[i] << " in " << r.out;
      // The linearisation is numerical (exact here to ~1e-10), the discretisation exact.
      for (Eigen::Index j = 0; j < want.size(); ++j)
        EXPECT_NEAR(got[j], want(j / want.cols(), j % want.cols()), 1e-9) << method << " " << keys[i] << j;
    }
    EXPECT_NE(r.out.find("\"sample_period\": 0.1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"method\": \"" + method + "\""), std::string::npos) << r.out;
    // The text form says what it printed.
    r = run_rigflow("linearize " + file + " --block plant --at initial --discrete 0.1 --method " + method);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("discrete model, sample period 0.1 s, " +
                         std::string(method == "zoh" ? "zero-order hold" : "Tustin")),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("Ad (2x2):"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Dd (2x1):"), std::string::npos) << r.out;
  }
  // The text form without --discrete has no discrete model.
  CommandResult r = run_rigflow("linearize " + file + " --block plant --at initial");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("Ad ("), std::string::npos) << r.out;
  r = run_rigflow("linearize " + file + " --block plant --at initial --discrete 0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("period must be positive"), std::string::npos) << r.err;
  r = run_rigflow("linearize " + file + " --block plant --at initial --discrete 0.1 --method matched");
  EXPECT_EQ(r.exit_code, 1);  // the plant has two outputs
  EXPECT_NE(r.err.find("matched pole-zero needs one input and one output"), std::string::npos) << r.err;
  r = run_rigflow("linearize " + file + " --block plant --at initial --discrete 0.1 --prewarp 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--prewarp needs --method tustin"), std::string::npos) << r.err;
}

// --method matched on the one-input, one-output path u -> plant.out[0]: G(s) has the poles -1
// and -4 (A is triangular) and DC gain 2.5 + 0.5 = 3 (x0 = 2.5 u at equilibrium, plus D), so the
// discrete model has the poles e^(-h), e^(-4h) and Gd(1) = 3.
TEST(LinearizeCommand, MatchedPoleZeroKeepsPolesAndDcGain) {
  const std::string file = write_file("linearize_matched.yaml", kLinear);
  const double h = 0.1;
  CommandResult r = run_rigflow("linearize " + file + " --input u --output plant.out[0] --json --discrete 0.1 --method matched");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto Ad = json_numbers(r.out, "Ad"), Bd = json_numbers(r.out, "Bd"), Cd = json_numbers(r.out, "Cd"),
             Dd = json_numbers(r.out, "Dd");
  ASSERT_EQ(Ad.size(), 4u) << r.out;
  ASSERT_EQ(Bd.size(), 2u);
  ASSERT_EQ(Cd.size(), 2u);
  ASSERT_EQ(Dd.size(), 1u);
  const Eigen::Matrix2d A{{Ad[0], Ad[1]}, {Ad[2], Ad[3]}};
  const double trace = A.trace(), det = A.determinant();
  EXPECT_NEAR(trace, std::exp(-h) + std::exp(-4 * h), 1e-8);
  EXPECT_NEAR(det, std::exp(-h) * std::exp(-4 * h), 1e-8);
  const Eigen::Vector2d dc = (Eigen::Matrix2d::Identity() - A).inverse() * Eigen::Vector2d(Bd[0], Bd[1]);
  EXPECT_NEAR(Cd[0] * dc[0] + Cd[1] * dc[1] + Dd[0], 3.0, 1e-8);
  r = run_rigflow("linearize " + file + " --input u --output plant.out[0] --discrete 0.1 --method matched");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sample period 0.1 s, matched pole-zero"), std::string::npos) << r.out;
}

TEST(TrimCommand, ErrorsArePlacedAndExplained) {
  const std::string file = write_file("trim_errors.yaml", kLinear);
  CommandResult r = run_rigflow("trim " + file + " --block plant");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("trim_errors.yaml:7:3: error:"), std::string::npos) << r.err;  // at the block
  EXPECT_NE(r.err.find("fix exactly 1"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block plnt --fix in=1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("did you mean 'plant'"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block plant --fix in=1 furlong");
  EXPECT_NE(r.exit_code, 0);
  r = run_rigflow("trim " + file + " --block plant --fix 'in=3 parsecs'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--fix in=3 parsecs"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block plant --fix speed=1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no state or input called 'speed'"), std::string::npos) << r.err;
  r = run_rigflow("linearize " + file + " --input nothing --output plant.out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no block called 'nothing'"), std::string::npos) << r.err;
  r = run_rigflow("linearize " + file);
  EXPECT_EQ(r.exit_code, 2);  // a bad command line (issue 20), not a bad file
}

// Paper 000's pendulum. Reference: equation (4) with the errata fixed (papers.md), evaluated here
// from Table 1, and the printed operating point theta1 = 0.135607 rad, V0 = 0.4015 V.
TEST(TrimCommand, PendulumOperatingPointOfPaper000) {
  const double m3 = 0.035, m4 = 0.348, l1 = 0.155, l2 = 0.200, g = 9.8, m1 = 0.020, m2 = 0.346;
  const double R = 7.9, Kt = 2.986;
  const double M4 = -g * l1 * (m1 / 2 + m2 + m3 + m4), M5 = -g * l2 * (m3 / 2 + m4);
  const double theta2 = -20.0 * std::numbers::pi / 180.0;
  const double theta1 = std::atan(-M5 * std::sin(theta2) / (M4 + M5 * std::cos(theta2)));
  const double voltage = (R / Kt) * M5 * std::sin(theta1 + theta2);
  EXPECT_NEAR(theta1, 0.135607, 5e-7);
  EXPECT_NEAR(voltage, 0.4015, 5e-5);

  const std::string diagram = source_path("diagrams/tlip_momentum.yaml");
  CommandResult r = run_rigflow("trim " + diagram + " --block plant --fix 'theta2=-20 deg' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto x = json_numbers(r.out, "x"), u = json_numbers(r.out, "u");
  ASSERT_EQ(x.size(), 4u) << r.out;
  EXPECT_NEAR(x[0], theta1, 1e-10);
  EXPECT_NEAR(x[0], 0.135607, 5e-7);
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(x[2], theta2);
  EXPECT_NEAR(x[3], 0.0, 1e-12);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NEAR(u[0], voltage, 1e-10);
  EXPECT_NEAR(u[0], 0.4015, 5e-5);
  // The unit may follow the number without a space (issue 14: it was "unknown name 'deg'").
  const CommandResult no_space = run_rigflow("trim " + diagram + " --block plant --fix theta2=-20deg --json");
  ASSERT_EQ(no_space.exit_code, 0) << no_space.err;
  EXPECT_EQ(no_space.out, r.out);

  // Linearised there: papers.md's exact linearisation A[1][0] = 37.758, A[3][3] = -63.694,
  // B = [0, -10.012, 0, 21.331] (rounded to 3 decimals).
  r = run_rigflow("linearize " + diagram + " --block plant --at trim --fix 'theta2=-20 deg' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto A = json_numbers(r.out, "A"), B = json_numbers(r.out, "B");
  ASSERT_EQ(A.size(), 16u);
  ASSERT_EQ(B.size(), 4u);
  EXPECT_NEAR(A[4], 37.758, 5e-4);
  EXPECT_NEAR(A[15], -63.694, 5e-4);
  EXPECT_NEAR(B[1], -10.012, 5e-4);
  EXPECT_NEAR(B[3], 21.331, 5e-4);
  EXPECT_NEAR(json_numbers(r.out, "x0").at(0), theta1, 1e-10);
}

}  // namespace
}  // namespace rigflow::testing

namespace rigflow::testing {
namespace trim_linearize_test_usage {

// Issue 20: linearize without what to linearise is a bad command line (exit 2), and says why and
// what the diagram offers (tlip_momentum's only block with states is the plant).
TEST(LinearizeCli, NothingToLineariseIsABadCommandLineThatSaysWhatToGive) {
  const CommandResult nothing = run_rigflow("linearize " + source_path("diagrams/tlip_momentum.yaml"));
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_EQ(nothing.err.rfind("error: linearize: nothing to linearise: give --block NAME (one block's model; blocks "
                              "with states here: plant), or --input SIGNAL and --output SIGNAL",
                              0),
            0u)
      << nothing.err;
  const CommandResult half = run_rigflow("linearize " + source_path("diagrams/tlip_momentum.yaml") + " --input controller.u");
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_EQ(half.err.rfind("error: linearize: --input needs --output", 0), 0u) << half.err;
}

}  // namespace trim_linearize_test_usage
}  // namespace rigflow::testing
