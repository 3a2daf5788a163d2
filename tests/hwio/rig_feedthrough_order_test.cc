// On the rig an hwio block passes its input straight through, and it is built knowing that
// (BuildOptions::on_rig), so it declares the direct feedthrough and the schedule computes it
// after its source. The command sent at tick k is then the controller's output of tick k
// whatever the order of the blocks in the file; with the feedthrough undeclared, a file that
// lists motor_voltage_output before the controller sent the controller's output of tick k-1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framework/loader.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/motor_voltage_output.h"
#include "hwio/register.h"
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"

namespace rigflow::hwio {
namespace {

constexpr double kPeriod = 0.001;
constexpr double kGain = -2.5;

// The plant (replaced by the rig) -> encoder -> controller -> motor drive -> the plant. The
// plant is 1/s from volts to radians; as an integrator it would carry the drive's volts on
// (V*s), which the encoder, expecting radians, refuses (framework/signal_units.h).
const std::vector<std::string> kBlocks = {
    "  plant: {type: transfer_function, num: [1], den: [1, 0]}\n",
    "  encoder: {type: encoder_input, counts_per_revolution: 4096, period: 1 ms}\n",
    "  controller: {type: gain, k: -2.5}\n",
    "  drive: {type: motor_voltage_output, limit: 12, period: 1 ms}\n",
};

std::string diagram_text(const std::vector<int>& order) {
  std::string text = "rigflow: 1\nname: feedthrough_order\nblocks:\n";
  for (int i : order) text += kBlocks[i];
  return text +
         "wires: [plant.out -> encoder.angle, encoder.out -> controller.in, controller.out -> drive.command,"
         " drive.applied -> plant.in]\n";
}

RigSpec rig_spec() {
  RigSpec rig;
  rig.file = "rig.yaml";
  rig.replaces = {"plant"};
  RigChannelSpec sensor;
  sensor.block = "plant";
  sensor.port = "out";
  RigChannelSpec actuator;
  actuator.block = "plant";
  actuator.port = "in";
  actuator.lower = -12;
  actuator.upper = 12;
  rig.sensors = {sensor};
  rig.actuators = {actuator};
  return rig;
}

// The rig's side as the executor sees it: before each tick it writes the plant's measured angle
// (a different value every tick), after it takes the command HostLink would send, from the
// signal that feeds the actuator's port.
class LoggingRig : public realtime::RealtimeIo {
 public:
  LoggingRig(const CompiledDiagram& compiled, const RigSpec& rig)
      : angle_(output_signal_offset(compiled, rig.sensors[0])), command_(input_source_offset(compiled, rig.actuators[0])) {}
  static double angle(std::int64_t tick) { return 0.01 * std::sin(0.7 * static_cast<double>(tick)) + 0.001 * tick; }
  void bind(Workspace& workspace) override { signals_ = workspace.signals.data(); }
  bool read_inputs(std::int64_t tick, double) override {
    signals_[angle_] = angle(tick);
    return true;
  }
  bool write_outputs(std::int64_t, double) override {
    sent.push_back(signals_[command_]);
    return true;
  }
  void write_safe_outputs() override {}
  std::vector<double> sent;

 private:
  int angle_, command_;
  double* signals_ = nullptr;
};

TEST(RigFeedthroughOrder, TheCommandSentAtTickKIsTheControllersOutputAtTickK) {
  const RigSpec rig = rig_spec();
  std::vector<int> order = {0, 1, 2, 3};
  int orderings = 0;
  do {
    const std::string text = diagram_text(order);
    SCOPED_TRACE(text);
    BuildOptions build;
    build.on_rig = true;
    Diagram diagram = build_diagram(load_diagram_text(text, "order.yaml"), standard_and_hwio_registry(), build);
    CompileOptions compile;
    compile.replaced_blocks = bind_rig(rig, diagram, "order.yaml");
    const CompiledDiagram compiled(std::move(diagram), compile);
    LoggingRig io(compiled, rig);
    realtime::RealtimeOptions options;
    options.period = kPeriod;
    options.warn = [](const std::string&) {};
    realtime::RealtimeExecutor executor(compiled, options, &io);
    executor.begin_offline();
    for (std::int64_t tick = 0; tick < 20; ++tick) ASSERT_TRUE(executor.offline_tick(tick));
    ASSERT_EQ(io.sent.size(), 20u);
    // On the rig the encoder and the drive pass through: command(k) = gain * angle(k).
    for (std::int64_t tick = 0; tick < 20; ++tick)
      EXPECT_EQ(io.sent[tick], kGain * LoggingRig::angle(tick)) << "tick " << tick;
    ++orderings;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(orderings, 24);
}

TEST(RigFeedthroughOrder, AnHwioBlockDeclaresFeedthroughOnlyOnTheRig) {
  const MotorVoltageOutput offline(12.0, 1000, kPeriod);
  const MotorVoltageOutput on_rig(12.0, 1000, kPeriod, Placement::kOnRig);
  EXPECT_FALSE(offline.has_direct_feedthrough(0, 0));  // a sample late: breaks loops offline
  EXPECT_TRUE(on_rig.has_direct_feedthrough(0, 0));
  EXPECT_FALSE(offline.on_rig());
  EXPECT_TRUE(on_rig.on_rig());
}

}  // namespace
}  // namespace rigflow::hwio
