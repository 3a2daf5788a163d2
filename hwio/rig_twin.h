// The model running beside the rig (`rigflow rt --twin`, docs/rig.md "The twin"). The blocks the
// rig replaces stay in the diagram, so the model costs nothing new: a second compiled copy of
// the diagram simulates those blocks and only those (every other block is replaced there), and
// the commands the host sent, after the envelope (the safe values while unarmed), are written
// where the controller's outputs would be. A second executor advances it every tick with the
// loop's own integrator and step, through its offline ticks, which the loop thread calls (they
// allocate nothing). Per sensor channel the twin keeps the modelled value and the residual
// measured - modelled, their RMS and worst, and raises the rig file's alarms (`twin.alarms`).
// `twin.command_delay` makes the model act on each command that many ticks after it was sent.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_file.h"

namespace rigflow::hwio {

class RigTwin {
 public:
  // `model`: the diagram compiled with every block replaced but the rig's (cli::compile_twin).
  // Throws UserError at `twin.resync` when a replaced block's state is not fully measured.
  RigTwin(const RigSpec& rig, std::unique_ptr<CompiledDiagram> model, double period);
  ~RigTwin();
  RigTwin(const RigTwin&) = delete;
  RigTwin& operator=(const RigTwin&) = delete;

  // Runs `ticks` ticks under the safe commands, three times; the worst CPU time one took (the
  // least of its three), in s. Then starts over.
  double preflight(int ticks);
  // On the loop thread, each tick after the commands were decided: advances the model to this
  // tick under the last tick's commands, takes these (`applied`, one per actuator), and compares
  // its sensor outputs with `measured` (one per sensor). Alarms count `armed` ticks only: before
  // arming a hand may hold the rig where the model falls. False: an alarm with `stop: true`.
  bool step(std::int64_t tick, const double* measured, const double* applied, bool armed);
  const char* stop_message() const { return stop_message_; }
  // A warning alarm raised since the last call (for the non-real-time side to print), or null.
  const char* take_warning();

  // twin.modelled.CHANNEL and twin.residual.CHANNEL per sensor (the measured value is
  // rig.sensor.CHANNEL), as HostLink logs them.
  std::vector<std::string> log_columns() const;
  void fill_log_columns(double* values) const;
  // The residual of each sensor, updated every tick (what the live monitor plots).
  const std::vector<double>& residuals() const { return residual_; }
  // Per channel: "twin: encoder.out[0]: residual RMS 2.1e-05, worst 8.4e-05 at tick 1234 (30000 ticks)".
  std::string report() const;

 private:
  class ModelIo;
  void resynchronise(const double* measured);
  void check_alarms(std::int64_t tick, bool armed);

  const RigSpec& rig_;
  std::unique_ptr<CompiledDiagram> model_;
  std::unique_ptr<ModelIo> io_;
  std::unique_ptr<realtime::RealtimeExecutor> executor_;
  double period_;
  // Resynchronising: state element -> sensor, for every replaced block's state.
  std::vector<int> state_offsets_, state_sensors_;
  std::int64_t resync_ticks_ = 0, next_resync_ = 0;
  // The last command_delay + 1 ticks' commands, oldest first from `sent_next_` (twin.command_delay).
  std::vector<double> sent_;
  std::size_t sent_next_ = 0;
  std::vector<double> residual_, squares_, worst_;
  std::vector<std::int64_t> worst_tick_, counted_;
  std::vector<std::int64_t> alarm_since_;  // per alarm: tick it went above, or -1
  std::vector<char> alarm_raised_;
  std::vector<std::string> alarm_messages_;  // prepared: the loop builds no strings
  std::atomic<int> pending_warning_{-1};
  const char* stop_message_ = "";
  bool started_ = false;
};

}  // namespace rigflow::hwio
