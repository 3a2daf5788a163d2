// rigflow sweep SWEEP.yaml [--threads N] [--out FILE] [--resume]: many runs of one diagram.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "blocks/standard_blocks.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/progress.h"
#include "framework/sweep/sweep_runner.h"

namespace rigflow::cli {

namespace {

std::atomic<bool> interrupt_requested{false};
extern "C" void request_interrupt(int) { interrupt_requested = true; }

}  // namespace

void hand_sweep_to_mpi_if_under_mpirun(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "sweep") != 0) return;
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) return;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string driver = (self.parent_path() / "rigflow-mpi").string();
  execv(driver.c_str(), argv);
  std::cerr << "error: rigflow runs under mpirun but cannot start " << driver << ": " << std::strerror(errno)
            << "\n";
  std::exit(1);
}

Action add_sweep_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("sweep", "Run a diagram many times over varied parameters (docs/sweep.md)");
  auto file = std::make_shared<std::string>();
  auto options = std::make_shared<sweep::SweepOptions>();
  cmd->add_option("SWEEP", *file, "sweep file")->required();
  cmd->add_option("--threads", options->threads, "worker threads (default 1)")->check(CLI::Range(1, 1024));
  cmd->add_option("--out", options->out, "results CSV (default sweep.csv)");
  cmd->add_flag("--resume", options->resume, "keep the runs already in OUT.partial and do the rest");
  return [file, options]() {
    const sweep::SweepSpec spec = sweep::load_sweep_file(*file, &command_registry());
    std::signal(SIGINT, request_interrupt);
    std::signal(SIGTERM, request_interrupt);
    options->stop = &interrupt_requested;
    // every sweep shows its progress on a terminal (the runner calls this under its lock)
    ProgressBar::Options shown_at_once;
    shown_at_once.delay = 0;
    auto progress = std::make_shared<ProgressBar>("sweep", 0, "runs", shown_at_once);
    options->progress = [progress](long done, long total) {
      progress->set_total(static_cast<double>(total));
      progress->update(static_cast<double>(done));
    };
    const auto started = std::chrono::steady_clock::now();
    const sweep::SweepSummary summary = sweep::run_sweep(spec, command_registry(), *options);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - started;
    progress->finish();
    if (summary.interrupted) {
      std::cerr << "interrupted: " << summary.finished + summary.skipped << " of " << summary.total
                << " runs are kept in " << options->out << ".partial; run again with --resume\n";
      return 1;
    }
    std::cout << "wrote " << options->out << ": " << summary.total << " runs (" << summary.failed << " failed, "
              << summary.skipped << " resumed)\n";
    std::cout << sweep::timing_line(summary.finished, took.count());
    return 0;
  };
}

}  // namespace rigflow::cli
