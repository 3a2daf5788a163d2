// linearize_diagram differences the state columns a column group at a time (the diagram's
// Jacobian pattern, framework/jacobian_pattern.h). On a chain of lags the linear model is known
// exactly; on a mixing network with matrix gains every entry of A must still be found.
#include <gtest/gtest.h>

#include <sstream>

#include "framework/control/linearize.h"
#include "tests/support/test_support.h"

namespace rigflow::control {
namespace linearize_pattern_test {

// A chain of `n` lags tau = 0.05 after a gain on the input r; the output is the last stage.
std::string lag_chain(int n) {
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: chain\nblocks:\n  r: {type: constant, value: 0}\n  k: {type: gain, k: 1}\n";
  for (int i = 0; i < n; ++i) yaml << "  lag" << i << ": {type: transfer_function, num: [1], den: [0.05, 1]}\n";
  yaml << "wires:\n  - r.out -> k.in\n  - k.out -> lag0.in\n";
  for (int i = 1; i < n; ++i) yaml << "  - lag" << i - 1 << ".out -> lag" << i << ".in\n";
  return yaml.str();
}

// Each lag in controllable canonical form: x' = -20 x + v, output 20 x. So x_i' = -20 x_i +
// 20 x_{i-1}, x_0' = -20 x_0 + u, y = 20 x_{n-1}: exact, sparse.
TEST(LinearizeWithPattern, ChainOfLagsGivesTheExactBidiagonalModel) {
  const int n = 60;
  auto compiled = rigflow::testing::compile_text(lag_chain(n));
  const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(n, -0.3, 0.4);
  const LinearModel model = linearize_diagram(*compiled, x0, {"k.out"}, {"lag59.out"});
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = -20.0;
    if (i > 0) A(i, i - 1) = 20.0;
  }
  EXPECT_LT((model.A - A).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(model.B(0, 0), 1.0, 1e-8);
  EXPECT_LT(model.B.bottomRows(n - 1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(model.C(0, n - 1), 20.0, 1e-8);
  EXPECT_LT(model.C.leftCols(n - 1).cwiseAbs().maxCoeff(), 1e-12);
}

// Two integrators mixed by a full matrix gain: A = K, every entry nonzero (no group may merge
// two columns here), and two independent copies side by side (groups merge across them).
TEST(LinearizeWithPattern, MixingNetworkMatchesItsMatrix) {
  const std::string one = "  x{c}: {type: integrator, x0: [0.1, -0.2]}\n  k{c}: {type: gain, k: [[-1, 2], [0.5, -3]]}\n";
  std::string blocks, wires;
  for (const char* c : {"a", "b"}) {
    std::string text = one;
    for (size_t at; (at = text.find("{c}")) != std::string::npos;) text.replace(at, 3, c);
    blocks += text;
    wires += std::string("  - x") + c + ".out -> k" + c + ".in\n  - k" + c + ".out -> x" + c + ".in\n";
  }
  auto compiled = rigflow::testing::compile_text("rigflow: 1\nname: mix\nblocks:\n" + blocks + "wires:\n" + wires);
  const LinearModel model = linearize_diagram(*compiled, Eigen::Vector4d(0.1, -0.2, 0.3, 0.4), {}, {"xb.out"});
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topLeftCorner(2, 2) << -1, 2, 0.5, -3;
  A.bottomRightCorner(2, 2) << -1, 2, 0.5, -3;
  EXPECT_LT((model.A - A).cwiseAbs().maxCoeff(), 1e-9) << model.A;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 4);
  C(0, 2) = C(1, 3) = 1.0;
  EXPECT_LT((model.C - C).cwiseAbs().maxCoeff(), 1e-10) << model.C;
}

}  // namespace linearize_pattern_test
}  // namespace rigflow::control
