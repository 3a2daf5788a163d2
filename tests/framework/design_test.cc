// The design stage (framework/design.h): designs run after the blocks they read whatever the
// order of the file, a cycle is a placed error naming its blocks, one name-lookup rule serves
// every block (docs/yaml.md, "Names"), and the results are immutable objects others read.
#include <Eigen/Eigenvalues>

#include "framework/control/peak_response.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// A double integrator x'' = u as a state-space plant, an LQR on it and a supervisor whose
// coefficients come from the LQR's closed loop. `supervisor_first` writes the supervisor above
// the LQR in the file.
std::string plant_lqr_supervisor(bool supervisor_first) {
  const std::string supervisor =
      "  watch: {type: switch_supervisor, inputs: {x: [p, v]}, coefficients_from: controller, "
      "coefficients_row: 0, threshold: 1, modes: [a, b], transitions: [{from: a, to: b, guard: "
      "'c1*abs(p) + c2*abs(v) > threshold'}]}\n";
  const std::string rest =
      "  plant: {type: state_space, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0], [0, 1]], "
      "x0: [0.1, 0]}\n"
      "  controller: {type: lqr, plant: plant, Q: [1, 1], R: 1}\n";
  return "rigflow: 1\nblocks:\n" + (supervisor_first ? supervisor + rest : rest + supervisor) +
         "wires: [plant.out -> controller.x, controller.u -> plant.in, plant.out -> watch.x]\n"
         "simulation: {t_end: 1}\n";
}

TEST(DesignStage, RunsEachDesignAfterTheDesignsItReadsWhateverTheFileOrder) {
  for (bool supervisor_first : {false, true}) {
    auto compiled = compile_text(plant_lqr_supervisor(supervisor_first));
    const Diagram& d = compiled->diagram();
    const StateFeedbackDesign& lqr = state_feedback(d, "controller");
    // For x'' = u with Q = I, R = 1 the Riccati equation gives K = [1, sqrt(3)] in closed form.
    ASSERT_EQ(lqr.K.cols(), 2);
    EXPECT_NEAR(lqr.K(0, 0), 1.0, 1e-9);
    EXPECT_NEAR(lqr.K(0, 1), std::sqrt(3.0), 1e-9);
    const auto* switching = dynamic_cast<const SwitchingDesign*>(d.design(d.block_index("watch")));
    ASSERT_NE(switching, nullptr);
    // A second method for the coefficients: the peak computation on the closed loop written out.
    Eigen::Matrix2d closed;
    closed << 0, 1, -1, -std::sqrt(3.0);
    const control::PeakCoefficients peaks = control::peak_coefficients(closed, 0);
    ASSERT_EQ(switching->coefficients.size(), 2);
    EXPECT_NEAR(switching->coefficients[0], peaks.coefficients[0], 1e-9);
    EXPECT_NEAR(switching->coefficients[1], peaks.coefficients[1], 1e-9);
    EXPECT_EQ(switching->threshold, 1.0);
  }
}

TEST(DesignStage, TheDesignedGainIsWhatTheBlockComputesWith) {
  auto compiled = compile_text(plant_lqr_supervisor(false));
  const Diagram& d = compiled->diagram();
  const int controller = d.block_index("controller");
  Workspace ws = compiled->make_workspace();
  compiled->calc_outputs(ws, 0.0);
  // u = u0 - K (x - x0) with x = [0.1, 0], x0 = u0 = 0 (the trim of x'' = u at rest).
  EXPECT_NEAR(ws.signals[compiled->output_offset(controller, 0)], -0.1 * 1.0, 1e-12);
}

TEST(DesignStage, ACycleOfDesignsIsAPlacedErrorNamingItsBlocks) {
  const std::string error = load_error(R"(rigflow: 1
blocks:
  x: {type: constant, value: [0, 0]}
  first: {type: lqr, plant: second, Q: [1, 1], R: 1, u0: [0, 0]}
  second: {type: lqr, plant: first, Q: [1, 1], R: 1, u0: [0, 0]}
wires: [x.out -> first.x, x.out -> second.x]
)");
  EXPECT_NE(error.find("design dependency cycle: "), std::string::npos) << error;
  EXPECT_NE(error.find("first -> second -> first"), std::string::npos) << error;
  EXPECT_EQ(error.rfind("test.yaml:4:", 0), 0u) << error;
}

TEST(DesignStage, AnUnknownDependencyIsPlacedAtTheBlockWithASuggestion) {
  const std::string error = load_error(R"(rigflow: 1
blocks:
  plant: {type: state_space, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0], [0, 1]]}
  controller: {type: lqr, plant: plnt, Q: [1, 1], R: 1}
wires: [plant.out -> controller.x, controller.u -> plant.in]
)");
  EXPECT_EQ(error.rfind("test.yaml:4:", 0), 0u) << error;
  EXPECT_NE(error.find("'plant': no block named 'plnt' in the diagram (did you mean 'plant'?)"), std::string::npos)
      << error;
}

TEST(DesignStage, ANameIsLookedUpInsideTheSubsystemFirstThenOutwards) {
  // Two plants called `plant`: the top-level one (x'' = u) and one inside `inner`
  // (x'' = 4 u, so the designed gain differs). `inner/controller` must design on `inner/plant`;
  // `inner/deep/controller` finds no `plant` in `deep`, so it takes the next one out: `inner/plant`.
  // `outer` at the top level takes the top-level plant.
  const std::string plant_a1 = "{type: state_space, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0], [0, 1]]}";
  const std::string plant_a4 = "{type: state_space, A: [[0, 1], [0, 0]], B: [[0], [4]], C: [[1, 0], [0, 1]]}";
  auto compiled = compile_text(
      "rigflow: 1\nblocks:\n"
      "  plant: " + plant_a1 + "\n"
      "  outer: {type: lqr, plant: plant, Q: [1, 1], R: 1}\n"
      "  inner:\n"
      "    type: subsystem\n"
      "    ports: {outputs: [u, w]}\n"
      "    blocks:\n"
      "      plant: " + plant_a4 + "\n"
      "      controller: {type: lqr, plant: plant, Q: [1, 1], R: 1}\n"
      "      deep:\n"
      "        type: subsystem\n"
      "        ports: {inputs: [x], outputs: [u]}\n"
      "        blocks:\n"
      "          controller: {type: lqr, plant: plant, Q: [1, 1], R: 1}\n"
      "        wires: [x -> controller.x, controller.u -> u]\n"
      "    wires: [plant.out -> controller.x, controller.u -> plant.in, plant.out -> deep.x, controller.u -> u, deep.u -> w]\n"
      "  sink: {type: gain, k: 1}\n"
      "  sink2: {type: gain, k: 1}\n"
      "wires: [plant.out -> outer.x, outer.u -> plant.in, inner.u -> sink.in, inner.w -> sink2.in]\n"
      "simulation: {t_end: 0.1}\n");
  const Diagram& d = compiled->diagram();
  // x'' = b u, Q = I, R = 1: the Riccati equation gives P12 = 1/b, P22 = sqrt(2/b + 1)/b, so
  // K = b [P12, P22] = [1, sqrt(2/b + 1)]: sqrt(3) for b = 1, sqrt(1.5) for b = 4.
  EXPECT_NEAR(state_feedback(d, "outer").K(0, 1), std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(state_feedback(d, "inner/controller").K(0, 1), std::sqrt(1.5), 1e-9);
  EXPECT_NEAR(state_feedback(d, "inner/deep/controller").K(0, 1), std::sqrt(1.5), 1e-9);
}

TEST(DesignStage, ADiagramAssembledInCIsDesignedWhenCompiled) {
  auto compiled = compile_text(plant_lqr_supervisor(false));
  EXPECT_TRUE(compiled->diagram().designed());
}

}  // namespace
}  // namespace rigflow::testing
