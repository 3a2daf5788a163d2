// The block-level `tunable:` list: what it accepts, the default ranges, and the placed errors
// for unknown, non-numeric and non-tunable parameters and bad ranges.
#include <gtest/gtest.h>

#include "blocks/control/lqr.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::string servo(const std::string& gain_block) {
  return "rigflow: 1\n"
         "blocks:\n"
         "  r: {type: constant, value: [1, -2]}\n"
         "  " + gain_block + "\n"
         "wires: [r.out -> g.in]\n";
}

TEST(Tunable, MarksWithRangesGivenOrDefault) {
  auto compiled = compile_text(
      "rigflow: 1\n"
      "parameters: {top: 40}\n"
      "blocks:\n"
      "  r: {type: constant, value: [1, -2, 0], tunable: [value]}\n"
      "  g: {type: gain, k: 5, tunable: [{k: [0, top]}]}\n"
      "  s: {type: step, before: 0, after: 3, tunable: [after]}\n"
      "wires: [r.out -> g.in]\n");
  const auto& marks = compiled->diagram().tunables;
  ASSERT_EQ(marks.size(), 3u);
  EXPECT_EQ(marks[0].label, "r.value");
  EXPECT_EQ(marks[0].size, 3);
  // [min(0, 2v), max(0, 2v)], and [-1, 1] for v = 0.
  EXPECT_EQ(marks[0].min, (std::vector<double>{0, -4, -1}));
  EXPECT_EQ(marks[0].max, (std::vector<double>{2, 0, 1}));
  EXPECT_EQ(marks[1].label, "g.k");
  EXPECT_EQ(marks[1].min, (std::vector<double>{0}));
  EXPECT_EQ(marks[1].max, (std::vector<double>{40}));
  EXPECT_EQ(marks[2].label, "s.after");
  EXPECT_EQ(marks[2].initial, (std::vector<double>{3}));
  EXPECT_EQ(marks[2].where.line, 6);
}

TEST(Tunable, AChangedWorkspaceSlotChangesWhatTheBlockComputesInThatWorkspaceOnly) {
  auto compiled = compile_text(servo("g: {type: gain, k: [[1, 2], [3, 4]], tunable: [k]}"));
  const Diagram& diagram = compiled->diagram();
  const int g = diagram.block_index("g");
  Workspace ws = compiled->make_workspace(), other = compiled->make_workspace();
  compiled->calc_outputs(ws, 0.0);
  const int out = compiled->output_offset(g, 0);
  EXPECT_EQ(ws.signals[out], 1 * 1 + 2 * -2);
  ws.parameters[compiled->parameter_offset(g, 0) + 1] = 10.0;  // row-major: k(0, 1)
  compiled->calc_outputs(ws, 0.0);
  EXPECT_EQ(ws.signals[out], 1 * 1 + 10 * -2);
  EXPECT_EQ(ws.signals[out + 1], 3 * 1 + 4 * -2);
  // The block object and every other workspace keep the value written in the file.
  compiled->calc_outputs(other, 0.0);
  EXPECT_EQ(other.signals[out], 1 * 1 + 2 * -2);
  EXPECT_EQ(diagram.block(g).declared_parameters()[0].value[1], 2.0);
  // A reset starts the next run from the diagram's value again.
  compiled->reset(ws);
  compiled->calc_outputs(ws, 0.0);
  EXPECT_EQ(ws.signals[out], 1 * 1 + 2 * -2);
}

TEST(Tunable, LqrOffersItsDesignedGainAndOperatingPoint) {
  auto compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"));
  const Diagram& diagram = compiled->diagram();
  const auto& lqr = state_feedback(diagram, "controller");
  bool found_k = false;
  for (const auto& mark : diagram.tunables) {
    if (mark.label != "controller.K") continue;
    found_k = true;
    ASSERT_EQ(mark.size, 4);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(mark.initial[i], lqr.K(0, i));
  }
  EXPECT_TRUE(found_k);
}

TEST(Tunable, ErrorsArePlacedAtTheEntry) {
  EXPECT_EQ(load_error(servo("g: {type: gain, k: 5, tunable: [kk]}")),
            "test.yaml:4:35: error: block 'g': 'tunable' names 'kk', which is not a parameter of gain (did you mean "
            "'k'?)");
  const std::string lqr_text =
      "rigflow: 1\n"
      "blocks:\n"
      "  x: {type: constant, value: [0, 0]}\n"
      "  c: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 1], R: 1, tunable: [";
  const std::string wires = "]}\nwires: [x.out -> c.x]\n";
  const std::string tlip =
      "rigflow: 1\nblocks:\n  plant: {type: tlip}\n"
      "  c: {type: lqr, plant: plant, fix: {theta2: -20 deg}, Q: [10, 0.1, 10, 0.1], R: 1, tunable: [plant]}\n"
      "wires: [plant.x -> c.x, c.u -> plant.V]\n";
  EXPECT_NE(load_error(tlip).find("'tunable' names 'plant', which is not numeric (string)"), std::string::npos)
      << load_error(tlip);
  EXPECT_NE(load_error(tlip).find("test.yaml:4:"), std::string::npos) << load_error(tlip);
  EXPECT_NE(load_error(lqr_text + "Q" + wires).find("parameter 'Q' of lqr cannot be changed while running (tunable: K, x0, u0)"),
            std::string::npos)
      << load_error(lqr_text + "Q" + wires);
  EXPECT_NE(load_error(lqr_text + "K, K" + wires).find("'K' is listed twice"), std::string::npos);
  EXPECT_NE(load_error(lqr_text + "{x0: [1]}" + wires).find("must be [min, max]"), std::string::npos);
  EXPECT_NE(load_error(lqr_text + "{x0: [1, 0]}" + wires).find("min < max"), std::string::npos);
  EXPECT_NE(load_error(lqr_text + "{x0: [1, 2]}" + wires).find("'x0'[0] = 0.000000 lies outside its range"),
            std::string::npos)
      << load_error(lqr_text + "{x0: [1, 2]}" + wires);
  EXPECT_NE(load_error(servo("g: {type: gain, k: 5, tunable: k}")).find("'tunable' must be a list"),
            std::string::npos);
  EXPECT_NE(load_error(servo("g: {type: gain, k: 5, tunable: [[k]]}")).find("a parameter name or {name: [min, max]}"),
            std::string::npos);
  EXPECT_NE(load_error(servo("g: {type: gain, k: 5, tunable: [{k: [0, nope]}]}")).find("test.yaml:4:"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
