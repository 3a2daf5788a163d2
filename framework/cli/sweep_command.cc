// rigflow sweep SWEEP.yaml [--threads N] [--out FILE] [--resume]: many runs of one diagram.
#include <csignal>
#include <iostream>

#include "blocks/standard_blocks.h"
#include "framework/cli/commands.h"
#include "framework/sweep/sweep_runner.h"

namespace rigflow::cli {

namespace {

std::atomic<bool> interrupt_requested{false};
extern "C" void request_interrupt(int) { interrupt_requested = true; }

}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("sweep", "Run a diagram many times over varied parameters (docs/sweep.md)");
  auto file = std::make_shared<std::string>();
  auto options = std::make_shared<sweep::SweepOptions>();
  cmd->add_option("SWEEP", *file, "sweep file")->required();
  cmd->add_option("--threads", options->threads, "worker threads (default 1)")->check(CLI::Range(1, 1024));
  cmd->add_option("--out", options->out, "results CSV (default sweep.csv)");
  cmd->add_flag("--resume", options->resume, "keep the runs already in OUT.partial and do the rest");
  return [file, options]() {
    const sweep::SweepSpec spec = sweep::load_sweep_file(*file);
    std::signal(SIGINT, request_interrupt);
    std::signal(SIGTERM, request_interrupt);
    options->stop = &interrupt_requested;
    const sweep::SweepSummary summary = sweep::run_sweep(spec, standard_registry(), *options);
    if (summary.interrupted) {
      std::cerr << "interrupted: " << summary.finished + summary.skipped << " of " << summary.total
                << " runs are kept in " << options->out << ".partial; run again with --resume\n";
      return 1;
    }
    std::cout << "wrote " << options->out << ": " << summary.total << " runs (" << summary.failed << " failed, "
              << summary.skipped << " resumed)\n";
    return 0;
  };
}

}  // namespace rigflow::cli
