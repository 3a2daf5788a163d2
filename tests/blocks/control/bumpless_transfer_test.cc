// bumpless_transfer: the command is continuous at a switch (exactly, evaluated at one instant),
// the carried-over difference decays as exp(-t / tau) (closed form, simulated), tau = 0 is a
// plain switch, bad mode values and parameters are errors, and evaluation does not allocate.
#include "blocks/control/bumpless_transfer.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "framework/error.h"
#include "tests/blocks/allocation_counter.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Inputs stacked as [mode, in0 (2), in1 (2)].
Eigen::VectorXd stacked(double mode, double a0, double a1, double b0, double b1) {
  return vec({mode, a0, a1, b0, b1});
}

TEST(BumplessTransfer, CarriesTheOutgoingCommandOverAtTheSwitch) {
  BumplessTransfer block(2, 2, 0.5);
  BlockEvaluator evaluator(block);
  evaluator.set_inputs(stacked(0, 1.0, -2.0, 30.0, 7.0));
  evaluator.update_modes();  // the run starts in mode 0: no offset
  EXPECT_EQ(evaluator.output(0), vec({1.0, -2.0}));
  EXPECT_EQ(evaluator.derivatives(), vec({0.0, 0.0}));
  // The mode input changes: the output is the same before and after the switch.
  evaluator.set_inputs(stacked(1, 1.5, -2.5, 30.0, 7.0));
  const Eigen::VectorXd before = evaluator.output(0);
  EXPECT_EQ(before, vec({1.5, -2.5}));  // not switched until update_modes
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 2);
  EXPECT_EQ(evaluator.state(), vec({1.5 - 30.0, -2.5 - 7.0}));
  EXPECT_EQ(evaluator.output(0), before);
  // The offset decays with the time constant.
  const Eigen::VectorXd rate = evaluator.derivatives();
  EXPECT_DOUBLE_EQ(rate[0], -(1.5 - 30.0) / 0.5);
  EXPECT_DOUBLE_EQ(rate[1], -(-2.5 - 7.0) / 0.5);
  // Settling again with the same mode changes nothing.
  evaluator.update_modes();
  EXPECT_EQ(evaluator.state(), vec({1.5 - 30.0, -2.5 - 7.0}));
}

TEST(BumplessTransfer, ZeroTimeConstantIsAPlainSwitch) {
  BumplessTransfer block(2, 2, 0.0);
  BlockEvaluator evaluator(block);
  evaluator.set_inputs(stacked(0, 1.0, -2.0, 30.0, 7.0));
  evaluator.update_modes();
  evaluator.set_inputs(stacked(1, 1.0, -2.0, 30.0, 7.0));
  evaluator.output(0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({30.0, 7.0}));
  EXPECT_EQ(evaluator.state(), vec({0.0, 0.0}));
}

// A step switches the mode from 0 to 1 at t = 1; the commands are constants 2 and 10.
std::string step_diagram(const std::string& time_constant) {
  return "rigflow: 1\nname: transfer\nblocks:\n  switch_time: {type: step, time: 1}\n"
         "  low: {type: constant, value: 2}\n  high: {type: constant, value: 10}\n"
         "  transfer: {type: bumpless_transfer, time_constant: " + time_constant + "}\n"
         "wires:\n  - switch_time.out -> transfer.mode\n  - low.out -> transfer.in0\n  - high.out -> transfer.in1\n"
         "log: [transfer.out]\nsimulation:\n  t_end: 3\n  dt_out: 0.01\n  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}\n";
}

TEST(BumplessTransfer, SimulatedTransferFollowsTheClosedForm) {
  const double tau = 0.4;
  ResultTable table = simulate_text(step_diagram("0.4"));
  ASSERT_GT(table.rows(), 250);
  const auto out = table.series("transfer.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double expected = t < 1.0 ? 2.0 : 10.0 + (2.0 - 10.0) * std::exp(-(t - 1.0) / tau);
    EXPECT_NEAR(out[r], expected, 1e-7) << "t = " << t;
  }
  // Without the transfer the command jumps by the whole difference.
  ResultTable plain = simulate_text(step_diagram("0"));
  const auto jumped = plain.series("transfer.out[0]");
  for (int r = 0; r < plain.rows(); ++r) {
    const double t = plain.times()[r];
    if (std::abs(t - 1.0) < 1e-9) continue;
    EXPECT_EQ(jumped[r], t < 1.0 ? 2.0 : 10.0) << "t = " << t;
  }
}

TEST(BumplessTransfer, ModeOutsideTheCommandsIsAnError) {
  BumplessTransfer block(2, 1, 0.1);
  block.set_name("transfer");
  BlockEvaluator evaluator(block);
  evaluator.set_inputs(vec({2, 0, 0}));
  try {
    evaluator.update_modes();
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("'transfer'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 1]"), std::string::npos) << e.what();
  }
  evaluator.set_inputs(vec({std::nan(""), 0, 0}));
  EXPECT_THROW(evaluator.output(0), SimulationError);
}

TEST(BumplessTransfer, BadParametersArePlacedErrors) {
  const std::string head = "rigflow: 1\nname: x\nblocks:\n  t: {type: bumpless_transfer, ";
  EXPECT_NE(load_error(head + "time_constant: -1}\n").find("test.yaml:4"), std::string::npos);
  EXPECT_NE(load_error(head + "inputs: 1, time_constant: 1}\n").find("'inputs'"), std::string::npos);
  EXPECT_NE(load_error(head + "width: 0, time_constant: 1}\n").find("'width'"), std::string::npos);
  EXPECT_NE(load_error(head + "inputs: 2}\n").find("time_constant"), std::string::npos);
}

TEST(BumplessTransfer, EvaluationDoesNotAllocate) {
  BumplessTransfer block(3, 2, 0.5);
  BlockEvaluator evaluator(block);
  Context context = evaluator.context();
  evaluator.set_inputs(vec({0, 1, 2, 3, 4, 5, 6}));
  evaluator.update_modes();
  evaluator.set_inputs(vec({2, 1, 2, 3, 4, 5, 6}));
  const long allocations = allocations_during([&] {
    block.calc_outputs(context);
    block.update_modes(context);
    block.calc_outputs(context);
    block.calc_derivatives(context);
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(evaluator.modes()[0], 3);  // the switch did happen inside the counted region
}

}  // namespace
}  // namespace rigflow::testing
