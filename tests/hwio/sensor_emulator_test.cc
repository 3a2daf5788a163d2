// The emulator reuses the hwio sensor models: when a sensor block of the plant diagram reads the
// port a rig sensor channel names, FirmwareLink streams that block's measurement, not the true
// value (hwio/rig_binding.h, sensor_model_block). The plant runs tick by tick in this process
// with FirmwareLink on a transport that records the frames; the same gyro block, built here
// offline with the same parameters and fed the same input sequence, must give the same counts.
// A plant with two sensor blocks on one port, or a channel whose scale is not the block's count,
// is refused at the channel, by FirmwareLink and by `rigflow rig-emulator`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>
#include <vector>

#include "framework/block_evaluator.h"
#include "framework/loader.h"
#include "hwio/rate_gyro_input.h"
#include "hwio/register.h"
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"
#include "tests/hwio/hwio_block_support.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace sensor_emulator_test {

// The host's end, as the firmware sees it: one heartbeat (so that the firmware streams), then
// silence; every sensor frame the firmware sends is kept.
class RecordingHost : public Transport {
 public:
  bool send(const std::uint8_t* data, std::size_t size) override {
    for (std::size_t i = 0; i < size; ++i)
      if (parser_.push(data[i]) && parser_.frame().type == FrameType::kSensors) frames.push_back(parser_.frame());
    return true;
  }
  long receive(std::uint8_t* buffer, std::size_t) override {
    if (greeted_) return 0;
    greeted_ = true;
    Frame heartbeat;
    heartbeat.type = FrameType::kHeartbeat;
    heartbeat.sequence = 1;
    return static_cast<long>(encode(heartbeat, buffer));
  }
  std::string describe() const override { return "recording host"; }
  std::vector<Frame> frames;

 private:
  FrameParser parser_;
  bool greeted_ = false;
};

const char* kGyro = "{type: rate_gyro_input, scale: 0.001, range: 3, period: 1 ms, noise: 0.5, noise_density: 0.004, "
                    "bias: 0.05, bias_drift: 0.02, delay: 3, seed: 42}";

std::string plant_text(const std::string& sensors, const std::string& wires = "") {
  return "rigflow: 1\nname: gyro_plant\nblocks:\n  rate: {type: sine, frequency: 2, amplitude: 1.5}\n" + sensors +
         "  motor: {type: constant, value: 0}\n  load: {type: gain, k: 1}\n"
         "wires: [rate.out -> gyro.rate, motor.out -> load.in" + wires + "]\n";
}

std::string rig_text(const std::string& scale) {
  return "rigflow_rig: 1\nname: gyro rig\ntransport: {type: udp, address: 127.0.0.1, port: 47911, host_port: 47912}\n"
         "period: 1 ms\nreplaces: [rate]\nsensors:\n  - {channel: 0, port: rate.out, scale: " +
         scale + "}\nactuators:\n  - {channel: 0, port: load.in, scale: 1e-4, limits: [-12, 12], safe: 0}\n"
                 "watchdog: 60 s\nsensor_timeout: 60 s\n";
}

realtime::RealtimeOptions offline_options() {
  realtime::RealtimeOptions options;
  options.period = 1e-3;
  options.realtime_priority = false;
  options.warn = [](const std::string&) {};
  return options;
}

TEST(SensorEmulator, StreamsThePlantsSensorModelAsTheOfflineBlockComputesIt) {
  const RigSpec rig = load_rig_text(rig_text("0.001"), "gyro.rig.yaml");
  Diagram diagram = build_diagram(load_diagram_text(plant_text("  gyro: " + std::string(kGyro) + "\n"), "plant.yaml"),
                                  standard_and_hwio_registry());
  CompileOptions compile;
  compile.replaced_blocks = command_source_blocks(rig, diagram);
  CompiledDiagram plant(std::move(diagram), compile);
  RecordingHost host;
  FirmwareLink firmware(rig, plant, host, FaultSpec{});
  realtime::RealtimeExecutor executor(plant, offline_options(), &firmware);
  const int true_rate = output_signal_offset(plant, rig.sensors[0]);

  SensorModel model;
  model.noise_density = 0.004;
  model.bias = 0.05;
  model.bias_drift = 0.02;
  model.delay = 3;
  RateGyroInput offline(0.001, 0, 3, 1e-3, 0.5, 42, Placement::kModel, model);
  BlockEvaluator reference(offline);

  executor.begin_offline();
  const int ticks = 2000;
  long differs_from_truth = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    executor.offline_tick(tick);
    const double rate = executor.workspace().signals[true_rate];
    const double expected = hit(reference, rate);
    ASSERT_EQ(host.frames.size(), static_cast<std::size_t>(tick + 1));
    const std::int32_t streamed = host.frames.back().values[0];
    ASSERT_EQ(streamed, std::lround(expected / 0.001)) << "tick " << tick;
    differs_from_truth += streamed != std::lround(rate / 0.001);
  }
  // The stream is the model's, not the true rate's (bias 50 counts, noise, three samples late).
  EXPECT_GT(differs_from_truth, ticks * 9 / 10);
}

TEST(SensorEmulator, RefusesTwoSensorsOnOnePortAndAScaleThatIsNotTheCount) {
  const auto firmware_for = [](const std::string& sensors, const std::string& scale, const std::string& wires = "") {
    const RigSpec rig = load_rig_text(rig_text(scale), "gyro.rig.yaml");
    Diagram diagram =
        build_diagram(load_diagram_text(plant_text(sensors, wires), "plant.yaml"), standard_and_hwio_registry());
    CompileOptions compile;
    compile.replaced_blocks = command_source_blocks(rig, diagram);
    CompiledDiagram plant(std::move(diagram), compile);
    RecordingHost host;
    FirmwareLink firmware(rig, plant, host, FaultSpec{});
  };
  const std::string gyro = "  gyro: " + std::string(kGyro) + "\n";
  try {
    firmware_for(gyro + "  gyro2: " + kGyro + "\n", "0.001", ", rate.out -> gyro2.rate");
    ADD_FAILURE() << "two sensor blocks on one port were accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("gyro.rig.yaml:7:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("two sensor blocks, 'gyro' and 'gyro2', read rate.out[0]"), std::string::npos)
        << e.what();
  }
  try {
    firmware_for(gyro, "0.002");
    ADD_FAILURE() << "a scale of two counts was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("gyro.rig.yaml:7:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'scale' 0.002 differs from the count 0.001 of sensor block 'gyro'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SensorEmulator, RigEmulatorRefusesAMismatchedSensorChannelAtTheChannel) {
  const std::filesystem::path folder =
      std::filesystem::path(::testing::TempDir()) / ("sensor_emulator_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string rig = (folder / "gyro.rig.yaml").string(), plant = (folder / "plant.yaml").string();
  std::ofstream(rig) << rig_text("0.002");
  std::ofstream(plant) << plant_text("  gyro: " + std::string(kGyro) + "\n");
  const testing::CommandResult result =
      testing::run_rigflow("rig-emulator --rig " + rig + " --plant " + plant + " --duration 0.1 --no-realtime");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find(rig + ":7:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("error: 'scale' 0.002 differs from the count 0.001 of sensor block 'gyro'"),
            std::string::npos)
      << result.err;
  std::filesystem::remove_all(folder);
}

}  // namespace sensor_emulator_test
}  // namespace rigflow::hwio
