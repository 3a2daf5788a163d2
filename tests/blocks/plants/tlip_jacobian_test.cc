// The tlip block's hand-written Jacobian (blocks/plants/tlip_jacobian.cc) against forward
// differences of the block's own equations (framework/jacobian_check.h), away from the
// equilibrium (every Coriolis and gravity term alive), in every contact of the hard stops:
// free, tilt held, joint held, both held, on either side. The pendulum of paper 000 in a loop
// (diagrams/tlip_momentum.yaml) then gets its df/dx by the chain rule, no differences at all.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "blocks/plants/hard_stop.h"
#include "framework/analytic_jacobian.h"
#include "framework/jacobian_check.h"
#include "framework/jacobian_pattern.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace tlip_jacobian_test {

// Damping and back-EMF on (every term of C), a voltage that moves with time.
const char* kPendulum =
    "rigflow: 1\nname: tlip_jacobian\nblocks:\n"
    "  motor: {type: sine, amplitude: 2, frequency: 0.7, bias: 0.3}\n"
    "  plant: {type: tlip, B: 0.002, tilt_stops: [-0.4, 0.5], joint_stops: [-1.2, 0.9],"
    " initial: [0.3, -0.7, -0.4, 1.1]}\n"
    "wires:\n  - motor.out -> plant.V\n";

TEST(TlipJacobian, MatchesFiniteDifferencesInEveryContact) {
  std::unique_ptr<CompiledDiagram> compiled = compile_text(kPendulum, "tlip_jacobian.yaml");
  const int plant = compiled->diagram().block_index("plant");
  ASSERT_TRUE(compiled->diagram().block(plant).has_analytic_jacobian());
  Workspace ws = compiled->make_workspace();
  const int modes = compiled->layout(plant).mode_offset;
  const StopContact contacts[3] = {StopContact::kFree, StopContact::kAtLower, StopContact::kAtUpper};
  int checked = 0;
  for (StopContact tilt : contacts)
    for (StopContact joint : contacts) {
      SCOPED_TRACE("tilt contact " + std::to_string(static_cast<int>(tilt)) + ", joint contact " +
                   std::to_string(static_cast<int>(joint)));
      ws.modes[modes] = static_cast<int>(tilt);
      ws.modes[modes + 1] = static_cast<int>(joint);
      for (double t : {0.1, 0.9}) {
        compiled->calc_outputs(ws, t);
        for (const std::string& problem : check_block_analytic_jacobians(*compiled, ws, t, 1e-6))
          ADD_FAILURE() << problem;
        for (const std::string& problem : check_block_jacobian_patterns(*compiled, ws, t)) ADD_FAILURE() << problem;
        ++checked;
      }
    }
  EXPECT_EQ(checked, 18);
}

// In the paper's loop every block knows its own Jacobian, so the sparse solver assembles df/dx
// by the chain rule; that df/dx matches the dense differences of the whole diagram.
TEST(TlipJacobian, PendulumLoopIsAssembledAnalytically) {
  std::unique_ptr<CompiledDiagram> compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"));
  ASSERT_TRUE(AnalyticJacobian::available(*compiled));
  Workspace ws = compiled->make_workspace();
  compiled->settle_modes(ws, 0.0);
  const JacobianPattern storage = diagram_jacobian_pattern(*compiled).with_diagonal();
  AnalyticJacobian analytic(*compiled, storage);
  std::vector<double> values(static_cast<size_t>(storage.nonzeros()));
  analytic.evaluate(ws, values.data());
  const Eigen::MatrixXd reference = finite_difference_jacobian(*compiled, ws, 0.0);
  Eigen::MatrixXd assembled = Eigen::MatrixXd::Zero(reference.rows(), reference.cols());
  for (int j = 0; j < storage.size; ++j)
    for (int p = storage.column_starts[j]; p < storage.column_starts[j + 1]; ++p)
      assembled(storage.row_indices[p], j) = values[static_cast<size_t>(p)];
  for (int i = 0; i < reference.rows(); ++i)
    for (int j = 0; j < reference.cols(); ++j)
      EXPECT_NEAR(assembled(i, j), reference(i, j), 1e-5 * (1 + std::abs(reference(i, j)))) << i << ", " << j;
  EXPECT_GT(assembled.cwiseAbs().maxCoeff(), 1.0);  // not an empty comparison
}

}  // namespace tlip_jacobian_test
}  // namespace rigflow::testing
