// rigflow rt DIAGRAM --rig RIG: runs a diagram's controller in real time against the rig (or
// the rig emulator). Arms (pre-flight, actuators at their safe values, first sensor frame),
// runs, disarms. Ctrl-C or SIGTERM: safe values sent, log flushed, statistics printed, exit 0.
// A lost link or a sensor time-out: safe state, a clear error, exit 1, the log complete. The
// rig file's interlocks (hwio/interlocks.h) hold the commands safe until arm_when has held for
// its dwell, and stop the same way on a sensor limit, a lost arm_when or a long saturation.
#include <csignal>
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/cli/rig_common.h"
#include "framework/cli/rt_monitor.h"
#include "framework/cli/rt_log.h"
#include "framework/realtime/csv_log.h"
#include "hwio/rig_link.h"

namespace rigflow::cli {
namespace {

struct RtOptions {
  std::string diagram, rig, log;
  std::vector<std::string> overlays;
  double duration = 0, period = 0, connect_timeout = 2.0, arm_timeout = -1;
  int cpu = -1;
  bool no_realtime = false, no_block_timing = false, twin = false;
  MonitorCliOptions monitor;  // --monitor (rt_monitor.h)
};

int run_rt(const RtOptions& o) {
  block_stop_signals();  // first: every thread started from here on (monitor, links, log writer) inherits the mask
  const hwio::RigSpec rig = hwio::load_rig_file(o.rig);
  auto compiled = compile_for_rig(o.diagram, rig, o.overlays);
  realtime::RealtimeOptions options = realtime_options(rig, o.period, o.duration, o.cpu, o.no_realtime);
  options.time_blocks = !o.no_block_timing;
  auto monitor = RtMonitor::create(o.monitor, *compiled, options);  // null without --monitor
  auto transport = hwio::open_transport(rig.transport, /*firmware_side=*/false);
  hwio::HostLink link(rig, *compiled, *transport, options.period);
  link.interlocks().set_arm_timeout(o.arm_timeout);
  std::unique_ptr<hwio::RigTwin> twin;
  if (o.twin) {
    twin = std::make_unique<hwio::RigTwin>(rig, compile_twin(o.diagram, rig, o.overlays), options.period);
    link.attach_twin(twin.get());
    if (monitor) monitor->add_twin_residuals(*twin, rig);
  }
  std::unique_ptr<realtime::CsvLog> log;
  if (!o.log.empty()) log = std::make_unique<realtime::CsvLog>(o.log, replay_preamble(o.diagram, o.rig, options.period));
  realtime::RealtimeExecutor executor(*compiled, options, &link, log.get());
  if (monitor) monitor->start(executor);
  std::cerr << "rt: pre-flight...\n";
  const double worst = executor.preflight();
  std::cerr << "rt: worst compute " << worst * 1e6 << " us at a period of " << options.period * 1e6 << " us";
  if (twin) {
    const double twin_worst = twin->preflight(options.preflight_ticks);
    std::cerr << ", the twin " << twin_worst * 1e6 << " us more";
    if (worst + twin_worst > options.preflight_budget * options.period) {
      std::cerr << "\nerror: --twin: the controller's worst tick takes " << worst * 1e6 << " us and the twin's "
                << twin_worst * 1e6 << " us; together they exceed " << options.preflight_budget * 100 << " % of the "
                << options.period * 1e6 << " us period. Run without --twin, or with a longer --period\n";
      return 1;
    }
  }
  std::cerr << "; waiting for the rig on " << transport->describe() << "\n";
  if (!link.wait_for_rig(o.connect_timeout)) {
    std::cerr << "error: no sensor frame from the rig on " << transport->describe() << " within "
              << o.connect_timeout << " s"
              << (link.heartbeats_received() > 0 ? " (its heartbeats arrive: it does not hear the host)" : "") << "\n";
    return 1;
  }
  const hwio::Interlocks& interlocks = link.interlocks();
  if (interlocks.has_condition())
    std::cerr << "rt: connected; commands stay safe until arm_when '" << rig.arm_when.condition << "' holds for "
              << rig.arm_when.dwell << " s\n";
  // Until the loop's first command, heartbeats keep the firmware streaming (docs/rig-protocol.md).
  link.start_heartbeats();
  realtime::LoopHooks hooks;
  hooks.loop_begin = [&link] { link.stop_heartbeats(); };
  executor.start(hooks);
  bool told_armed = false;
  const auto tell_armed = [&] {
    if (twin)
      if (const char* warning = twin->take_warning()) std::cerr << "warning: " << warning << "\n";
    if (told_armed || !interlocks.armed()) return;
    told_armed = true;
    std::cerr << "rt: armed at tick " << interlocks.armed_at_tick() << "\n";
  };
  const bool interrupted = wait_running(executor, tell_armed);
  const realtime::StopReason reason = executor.wait();
  tell_armed();
  std::cout << executor.statistics().report(options.period);
  std::cout << interlocks.saturation_report();
  if (twin) std::cout << twin->report();
  std::cout << "link: " << link.frames_received() << " sensor frames, " << link.frames_lost() << " lost, "
            << link.duplicates() << " duplicated or late, " << link.crc_errors() << " with a bad CRC; "
            << link.heartbeats_sent() << " heartbeats sent, " << link.heartbeats_received() << " received\n";
  if (reason == realtime::StopReason::kIoFailure) {
    std::cerr << "error: " << link.failure_message() << "; actuators set to their safe values\n";
    return 1;
  }
  if (reason == realtime::StopReason::kOverruns) {
    std::cerr << "error: " << options.max_consecutive_overruns
              << " consecutive overruns; actuators set to their safe values\n";
    return 1;
  }
  if (interlocks.has_condition() && interlocks.armed_at_tick() < 0 && !interrupted) {
    std::cerr << "error: never armed in the run's " << o.duration << " s: " << interlocks.unmet_condition()
              << "; actuators kept at their safe values\n";
    return 1;
  }
  std::cerr << "rt: disarmed (" << (interrupted ? "signal" : realtime::to_string(reason)) << ")\n";
  return 0;
}

}  // namespace

Action add_rt_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("rt", "Run a diagram in real time against a rig (see docs/rig.md)");
  auto o = std::make_shared<RtOptions>();
  cmd->add_option("DIAGRAM", o->diagram, "diagram file")->required();
  cmd->add_option("--rig", o->rig, "rig file")->required();
  cmd->add_option("--duration", o->duration, "seconds to run (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--log", o->log, "CSV log of every tick");
  add_overlay_option(cmd, o->overlays);
  cmd->add_option("--period", o->period, "period in seconds (default: the rig file's)")->check(CLI::PositiveNumber);
  cmd->add_option("--cpu", o->cpu, "pin the loop thread to this CPU");
  cmd->add_option("--connect-timeout", o->connect_timeout, "seconds to wait for the rig's first frame");
  cmd->add_option("--arm-timeout", o->arm_timeout,
                  "seconds the rig file's arm_when may take to hold for its dwell; then safe state, exit 1 "
                  "(default: wait)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-realtime", o->no_realtime, "do not ask for SCHED_FIFO and mlockall");
  cmd->add_flag("--no-block-timing", o->no_block_timing,
                "do not time each block (saves two clock reads per block per tick; the report then has no per-block table)");
  cmd->add_flag("--twin", o->twin,
                "simulate the blocks the rig replaces beside it, fed the commands sent; log and report each sensor's "
                "modelled value and residual (the rig file's 'twin:' section: resync, alarms)");
  add_monitor_options(cmd, o->monitor);
  return [o]() { return run_rt(*o); };
}

}  // namespace rigflow::cli
