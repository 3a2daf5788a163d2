// rigflow rig-emulator --rig RIG --plant PLANT: pretends to be the rig. Simulates the plant
// diagram in real time (integrating to wall-clock time), speaks the firmware's protocol with
// its watchdog, logs the true plant state, and injects faults on request (--fault).
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/cli/rig_common.h"
#include "framework/realtime/csv_log.h"
#include "hwio/rig_link.h"

namespace rigflow::cli {
namespace {

struct EmulatorOptions {
  std::string rig, plant, log, faults, pseudo_terminal;
  double duration = 0;
  bool no_realtime = false;
};

int run_emulator(const EmulatorOptions& o) {
  block_stop_signals();  // first: every thread started from here on (links, log writer) inherits the mask
  const hwio::RigSpec rig = hwio::load_rig_file(o.rig);
  const hwio::FaultSpec faults = hwio::parse_faults(o.faults);
  auto compiled = compile_for_emulator(o.plant, rig);
  realtime::RealtimeOptions options = realtime_options(rig, 0, o.duration, -1, o.no_realtime);
  options.max_consecutive_overruns = 1 << 30;  // the plant keeps running, late or not
  std::unique_ptr<hwio::Transport> transport;
  if (rig.transport.type == "serial" && !o.pseudo_terminal.empty()) {
    transport = hwio::SerialTransport::open_pseudo_terminal(o.pseudo_terminal);
  } else if (rig.transport.type == "serial") {
    throw UserError("rig-emulator: a serial rig needs --pty PATH (the emulator creates the device)");
  } else {
    transport = hwio::open_transport(rig.transport, /*firmware_side=*/true);
  }
  hwio::FirmwareLink link(rig, *compiled, *transport, faults);
  std::unique_ptr<realtime::CsvLog> log;
  if (!o.log.empty()) log = std::make_unique<realtime::CsvLog>(o.log);
  realtime::RealtimeExecutor executor(*compiled, options, &link, log.get());
  executor.start();
  std::cerr << "rig-emulator: " << transport->describe() << ", plant " << o.plant << ", period "
            << options.period * 1e6 << " us\n";
  wait_running(executor);
  executor.wait();
  std::cout << executor.statistics().report(options.period);
  std::cout << "firmware: " << link.commands_received() << " commands, " << link.watchdog_trips()
            << " watchdog trips, " << link.crc_errors() << " bad CRCs received; injected: " << link.frames_dropped()
            << " dropped, " << link.frames_corrupted() << " corrupted, " << link.frames_duplicated() << " duplicated, "
            << link.holds() << " held back (delay-every), " << link.cuts() << " link cut(s)\n";
  std::cout << "heartbeats: " << link.heartbeats_sent() << " heartbeats sent (no host), " << link.heartbeats_received()
            << " received\n";
  return 0;
}

}  // namespace

Action add_rig_emulator_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("rig-emulator", "Emulate a rig's firmware and plant (see docs/rig.md)");
  auto o = std::make_shared<EmulatorOptions>();
  cmd->add_option("--rig", o->rig, "rig file")->required();
  cmd->add_option("--plant", o->plant, "plant diagram")->required();
  cmd->add_option("--duration", o->duration, "seconds to run (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--log", o->log, "CSV log of the true plant state, every tick");
  cmd->add_option("--fault", o->faults,
                  "faults to inject: drop=P,corrupt=P,duplicate=P,delay=S,delay-every=MEAN:LENGTH,stuck=CHANNEL:VALUE[@T],"
                  "gap=T:LENGTH,cut=T[:LENGTH],cut-every=MEAN:LENGTH,seed=N (see docs/rig.md)");
  cmd->add_option("--pty", o->pseudo_terminal,
                  "serial rigs: create a pseudo-terminal and link its other end at PATH (the rig file's device)");
  cmd->add_flag("--no-realtime", o->no_realtime, "do not ask for SCHED_FIFO and mlockall");
  return [o]() { return run_emulator(*o); };
}

}  // namespace rigflow::cli
