// The interlocks on the whole rig path in one process, tick by tick: rt's side (the pendulum's
// controller, diagrams/tlip_momentum.yaml, with HostLink) and the emulator's (the plant,
// diagrams/rigs/tlip_plant.yaml, with FirmwareLink) run as executors' offline ticks over an
// in-memory datagram pipe, the firmware's tick k before the host's tick k. No wall clock
// decides anything, so the tick where the plant crosses a limit (read here from the plant's own
// state) and the tick where the host stopped can be compared exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "framework/loader.h"
#include "hwio/register.h"
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"
#include "tests/hwio/pipe_transport.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace rig_interlock_loop_test {

using rigflow::testing::file_text;
using rigflow::testing::source_path;

// What each tick left behind, read from the plant's side.
struct TickRecord {
  double state[4];  // the plant's state as the firmware sent it
  double applied;   // the motor voltage the firmware applied in this tick
  bool host_armed;
};

realtime::RealtimeOptions offline_options(double period) {
  realtime::RealtimeOptions options;
  options.period = period;
  options.realtime_priority = false;
  options.warn = [](const std::string&) {};
  return options;
}

class InterlockLoop : public ::testing::Test {
 protected:
  // `rig_text`: a rig file for the pendulum; `initial`: the plant's initial state.
  void build(const std::string& rig_text, const std::string& initial = "[0.1370, -0.0015, -0.3517, 0.0]") {
    rig_ = load_rig_text(rig_text, "loop.rig.yaml");
    // Offline ticks follow each other within microseconds, but a loaded machine may pause the
    // test for longer than the real rig's time-outs, which are not what these tests are about.
    rig_.sensor_timeout = rig_.watchdog = 60;
    rig_.heartbeat = 1;
    BuildOptions on_rig;
    on_rig.on_rig = true;
    Diagram host = build_diagram(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")),
                                 standard_and_hwio_registry(), on_rig);
    CompileOptions host_compile;
    host_compile.replaced_blocks = bind_rig(rig_, host, "tlip_momentum.yaml");
    host_ = std::make_unique<CompiledDiagram>(std::move(host), host_compile);
    LoadOptions plant_options;
    plant_options.overrides["plant.initial"] = initial;
    Diagram plant = build_diagram(load_diagram_file(source_path("diagrams/rigs/tlip_plant.yaml"), plant_options),
                                  standard_and_hwio_registry());
    CompileOptions plant_compile;
    plant_compile.replaced_blocks = command_source_blocks(rig_, plant);
    plant_ = std::make_unique<CompiledDiagram>(std::move(plant), plant_compile);
    link_ = std::make_unique<HostLink>(rig_, *host_, host_end_, rig_.period);
    firmware_ = std::make_unique<FirmwareLink>(rig_, *plant_, firmware_end_, FaultSpec{});
    host_executor_ = std::make_unique<realtime::RealtimeExecutor>(*host_, offline_options(rig_.period), link_.get());
    plant_executor_ = std::make_unique<realtime::RealtimeExecutor>(*plant_, offline_options(rig_.period), firmware_.get());
    for (int s = 0; s < 4; ++s) state_offsets_[s] = output_signal_offset(*plant_, rig_.sensors[s]);
    applied_offset_ = input_source_offset(*plant_, rig_.actuators[0]);
  }

  // Ticks 0 .. last; `before` may push the plant before its tick. Returns the tick at which the
  // host stopped (its IO failed; it then sends safe values, as the loop does), or -1.
  std::int64_t run(std::int64_t last, const std::function<void(std::int64_t, Workspace&)>& before = {}) {
    host_executor_->begin_offline();
    plant_executor_->begin_offline();
    link_->write_safe_outputs();  // what rt sends while it waits for the rig: the firmware hears a host
    for (std::int64_t tick = 0; tick <= last; ++tick) {
      if (before) before(tick, plant_executor_->observed_workspace());
      plant_executor_->offline_tick(tick);
      const Eigen::VectorXd& signals = plant_executor_->workspace().signals;
      TickRecord record{};
      for (int s = 0; s < 4; ++s) record.state[s] = signals[state_offsets_[s]];
      record.applied = signals[applied_offset_];
      const bool ok = host_executor_->offline_tick(tick);
      record.host_armed = link_->interlocks().armed();
      records_.push_back(record);
      if (!ok) {
        link_->write_safe_outputs();
        plant_executor_->offline_tick(tick + 1);  // the firmware receives the safe commands
        after_stop_applied_ = plant_executor_->workspace().signals[applied_offset_];
        return tick;
      }
    }
    return -1;
  }

  // The shipped rig file with one line replaced (none if `from` is empty).
  static std::string shipped_rig(const std::string& from = "", const std::string& to = "") {
    std::string text = file_text(source_path("diagrams/rigs/tlip_udp.yaml"));
    if (!from.empty()) {
      const auto at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    return text;
  }

  RigSpec rig_;
  Pipe pipe_;
  PipeEnd host_end_{pipe_, true}, firmware_end_{pipe_, false};
  std::unique_ptr<CompiledDiagram> host_, plant_;
  std::unique_ptr<HostLink> link_;
  std::unique_ptr<FirmwareLink> firmware_;
  std::unique_ptr<realtime::RealtimeExecutor> host_executor_, plant_executor_;
  int state_offsets_[4] = {};
  int applied_offset_ = 0;
  std::vector<TickRecord> records_;
  double after_stop_applied_ = NAN;
};

// The scenario: the pendulum lies fallen when rt starts. The shipped rig file's
// arm_when never holds, so the host never arms: the motor only ever gets its safe 0 V, and the
// arm time-out ends the run at its tick with the failing term and its value.
TEST_F(InterlockLoop, AFallenPendulumIsNeverArmedAndTheArmTimeOutStopsTheRun) {
  build(shipped_rig(), "[1.2, 0.0, -0.3517, 0.0]");
  link_->interlocks().set_arm_timeout(0.5);
  const std::int64_t stopped = run(2000);
  EXPECT_EQ(stopped, 500);
  for (std::size_t k = 0; k < records_.size(); ++k) {
    EXPECT_FALSE(records_[k].host_armed) << "tick " << k;
    ASSERT_EQ(records_[k].applied, 0.0) << "tick " << k;
    EXPECT_GT(std::abs(records_[k].state[0] - 0.1356), 0.03) << "the pendulum came into the window at tick " << k;
  }
  const std::string message = link_->failure_message();
  EXPECT_EQ(message.rfind("not armed within the arm time-out of 0.5 s: at tick 500 (0.5 s) arm_when '", 0), 0u) << message;
  // The term named is the one with the most negative margin, from the values the plant sent at
  // the last tick (the shipped arm_when's terms, written out here).
  double sent[4];
  for (int s = 0; s < 4; ++s) sent[s] = std::round(records_.back().state[s] * 1e6) * 1e-6;
  const struct {
    const char* text;
    double value, bound;
  } terms[] = {{"abs(theta1 - 0.1356)", std::abs(sent[0] - 0.1356), 0.03},
               {"abs(theta1_rate)", std::abs(sent[1]), 0.3},
               {"abs(theta2 + 0.349)", std::abs(sent[2] + 0.349), 0.05},
               {"abs(theta2_rate)", std::abs(sent[3]), 0.5}};
  const auto* weakest = &terms[0];
  for (const auto& term : terms)
    if (term.bound - term.value < weakest->bound - weakest->value) weakest = &term;
  char expected[128];
  std::snprintf(expected, sizeof expected, "fails: %s = %.9g, not < %.9g", weakest->text, weakest->value, weakest->bound);
  EXPECT_NE(message.find(expected), std::string::npos) << message << "\nexpected " << expected;
  EXPECT_EQ(link_->interlocks().armed_ticks(), 0);
}

// Upright from Table 2's first row it arms once arm_when has held for its dwell; pushed hard
// while armed (theta1' +0.2 rad/s at tick 1000, beyond what the 12 V motor recovers from), it
// falls and stops on the very tick whose sensor frame is
// first outside a limit, and the motor gets its safe value at once.
TEST_F(InterlockLoop, APushPastALimitStopsWithinOnePeriodOfTheCrossing) {
  build(shipped_rig());
  const std::int64_t stopped = run(3000, [](std::int64_t tick, Workspace& plant) {
    if (tick == 1000) plant.states[1] += 0.2;
  });
  ASSERT_GT(stopped, 1000) << link_->failure_message();
  // The dwell: armed on the tick 20 ticks (20 ms) after the first one inside the window.
  const std::int64_t armed_at = link_->interlocks().armed_at_tick();
  EXPECT_GE(armed_at, 20);
  EXPECT_LT(armed_at, 100);
  EXPECT_FALSE(records_[armed_at - 1].host_armed);
  EXPECT_TRUE(records_[armed_at].host_armed);
  // The first tick where any sensor, as the plant sent it, lies outside its limits.
  std::int64_t crossed = -1;
  std::size_t channel = 0;
  for (std::size_t k = 0; k < records_.size() && crossed < 0; ++k)
    for (std::size_t s = 0; s < 4; ++s) {
      const double sent = std::round(records_[k].state[s] * 1e6) * 1e-6;
      if (sent < rig_.sensors[s].lowest || sent > rig_.sensors[s].highest) {
        crossed = static_cast<std::int64_t>(k);
        channel = s;
        break;
      }
    }
  ASSERT_GT(crossed, 1000);
  EXPECT_EQ(channel, 0u) << "theta1 falls past its limit first";
  EXPECT_GE(stopped, crossed);
  EXPECT_LE(stopped, crossed + 1);  // within one period
  const std::string message = link_->failure_message();
  EXPECT_EQ(message.rfind("sensor limit: channel " + std::to_string(rig_.sensors[channel].channel) + " (" +
                              channel_name(rig_.sensors[channel]) + ", ",
                          0),
            0u)
      << message;
  EXPECT_NE(message.find("at tick " + std::to_string(stopped) + " "), std::string::npos) << message;
  EXPECT_EQ(after_stop_applied_, 0.0);
}

// Without a push the shipped file's interlocks let the pendulum balance: armed after the dwell,
// no stop, and the motor never clipped.
TEST_F(InterlockLoop, AnUprightPendulumBalancesWithTheShippedInterlocks) {
  build(shipped_rig());
  EXPECT_EQ(run(3000), -1) << link_->failure_message();
  EXPECT_TRUE(link_->interlocks().armed());
  EXPECT_NEAR(records_.back().state[0], 0.135607, 0.01);
  EXPECT_EQ(link_->interlocks().saturation()[0].clipped_ticks, 0);
  EXPECT_EQ(link_->interlocks().armed_ticks(), 3001 - link_->interlocks().armed_at_tick());
}

// A motor limit of 0.6 V: pushed, the controller asks for far more, the envelope clips it, and
// a run of clipped commands longer than max_saturated (200 ms) stops. The firmware applies each
// command one tick after the host computed it, so its run at the limit starts a tick later.
TEST_F(InterlockLoop, ACommandClippedLongerThanMaxSaturatedStops) {
  build(shipped_rig("limits: [-12, 12]", "limits: [-0.6, 0.6]"));
  ASSERT_EQ(rig_.max_saturated, 0.2);
  const std::int64_t stopped = run(3000, [](std::int64_t tick, Workspace& plant) {
    if (tick == 1000) plant.states[1] += 0.3;
  });
  ASSERT_GT(stopped, 1000) << link_->failure_message();
  const std::string message = link_->failure_message();
  ASSERT_EQ(message.rfind("saturated: the envelope clipped plant.V[0] (channel 0) for 201 ticks in a row", 0), 0u)
      << message;
  // The plant's side: at the limit on the 200 ticks before the stop (the 201st clipped command
  // was not sent), not on the tick before them.
  for (std::int64_t k = stopped - 199; k <= stopped; ++k) EXPECT_EQ(std::abs(records_[k].applied), 0.6) << "tick " << k;
  EXPECT_LT(std::abs(records_[stopped - 200].applied), 0.6);
  EXPECT_EQ(link_->interlocks().saturation()[0].longest_run, 201);
  EXPECT_EQ(after_stop_applied_, 0.0);
}

// A push at tick 1000 (theta1' +0.05 rad/s) that takes the pendulum out of the arm window but
// not past a limit. The shipped file does not disarm on that: the controller balances it out.
// With disarm_when_lost it stops on the first tick whose sensor frame lies outside the window.
void push_out_of_the_window(std::int64_t tick, Workspace& plant) {
  if (tick == 1000) plant.states[1] += 0.05;
}

TEST_F(InterlockLoop, WithoutDisarmWhenLostAPushOutOfTheWindowIsBalancedOut) {
  build(shipped_rig());
  EXPECT_EQ(run(4000, push_out_of_the_window), -1) << link_->failure_message();
  double farthest = 0;
  for (const TickRecord& r : records_) farthest = std::max(farthest, std::abs(r.state[0] - 0.1356));
  EXPECT_GT(farthest, 0.03) << "the push did not leave the window";
  EXPECT_NEAR(records_.back().state[0], 0.135607, 0.01);
}

TEST_F(InterlockLoop, DisarmWhenLostStopsOnTheFirstTickOutsideTheWindow) {
  build(shipped_rig("disarm_when_lost: false", "disarm_when_lost: true"));
  const std::int64_t stopped = run(3000, push_out_of_the_window);
  // The first tick after arming whose values, as sent, fail one of the window's terms (the
  // shipped file's arm_when, written out here).
  std::int64_t left = -1;
  for (auto k = static_cast<std::size_t>(link_->interlocks().armed_at_tick()); k < records_.size(); ++k) {
    double v[4];
    for (int s = 0; s < 4; ++s) v[s] = std::round(records_[k].state[s] * 1e6) * 1e-6;
    const bool inside = std::abs(v[0] - 0.1356) < 0.03 && std::abs(v[1]) < 0.3 && std::abs(v[2] + 0.349) < 0.05 &&
                        std::abs(v[3]) < 0.5;
    if (!inside) {
      left = static_cast<std::int64_t>(k);
      break;
    }
  }
  ASSERT_GE(left, 1000);
  EXPECT_EQ(stopped, left) << link_->failure_message();
  EXPECT_NE(std::string(link_->failure_message()).find("no longer holds at tick " + std::to_string(left) + " "),
            std::string::npos)
      << link_->failure_message();
  EXPECT_EQ(after_stop_applied_, 0.0);
}

}  // namespace rig_interlock_loop_test
}  // namespace rigflow::hwio
