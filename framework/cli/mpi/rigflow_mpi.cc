// rigflow-mpi: `rigflow sweep` spread over MPI ranks. `mpirun -np N rigflow sweep ...` starts
// this program (rigflow hands over to it when it finds itself under mpirun), so the plain
// rigflow binary never needs MPI. Rank 0 hands out run indices one at a time (dynamic load
// balancing) and gathers the rows; every rank simulates, rank 0 too: its main thread hands out
// work (polling, so it does not spin a core) while a second thread of it simulates, so
// `-np N` puts N processes to work. Only rank 0's main thread calls MPI (MPI_THREAD_FUNNELED).
// The results file is the same as the threaded one: same rows, same order, same provenance.
// The C API only: OpenMPI's deprecated C++ bindings would need another library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "blocks/standard_blocks.h"
#include "framework/sweep/sweep_runner.h"

namespace {

using rigflow::sweep::RunPoint;

enum Tag { kReady = 1, kResult = 2, kWork = 3, kFailure = 4 };

// A worker: asks for work, simulates, sends the row back; stops on index -1.
void serve(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& runs) {
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  for (;;) {
    long index = -1;
    MPI_Recv(&index, 1, MPI_LONG, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) return;
    std::string row;
    int tag = kResult;
    try {
      row = rigflow::sweep::format_row(runs[index], rigflow::sweep::run_one(spec, runs[index], rigflow::standard_registry()));
    } catch (const std::exception& e) {
      row = e.what();
      tag = kFailure;
    }
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
  }
}

// Rank 0: hands out the runs not yet journalled, journals each row, writes the file at the end.
int coordinate(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& runs, const std::string& out,
               bool resume, int ranks) {
  const std::string journal_path = out + ".partial";
  std::vector<std::pair<long, std::string>> rows;
  std::vector<char> done(runs.size(), 0);
  if (resume) rows = rigflow::sweep::read_journal(journal_path);
  else std::filesystem::remove(journal_path);
  for (const auto& [index, text] : rows)
    if (index >= 0 && index < static_cast<long>(runs.size())) done[index] = 1;
  std::ofstream journal(journal_path, std::ios::app);
  std::vector<long> pending;
  for (size_t i = runs.size(); i-- > 0;)
    if (!done[i]) pending.push_back(static_cast<long>(i));
  std::string failure;
  std::mutex lock;  // guards pending, journal, rows and failure between rank 0's two threads
  auto record = [&](long index, const std::string& row) {
    journal << row << "\n" << std::flush;
    rows.emplace_back(index, row);
  };
  // The next run to do, or -1 when there is none left (or a run threw).
  auto take = [&]() -> long {
    std::lock_guard<std::mutex> guard(lock);
    if (pending.empty() || !failure.empty()) return -1;
    const long next = pending.back();
    pending.pop_back();
    return next;
  };
  // Rank 0's own simulations, in a thread beside the coordinating loop (no MPI calls in it).
  auto simulate_here = [&]() {
    for (long index = take(); index >= 0; index = take()) {
      std::string row, error;
      try {
        row = rigflow::sweep::format_row(runs[index], rigflow::sweep::run_one(spec, runs[index], rigflow::standard_registry()));
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard<std::mutex> guard(lock);
      if (!error.empty()) {
        if (failure.empty()) failure = error;
        return;
      }
      record(index, row);
    }
  };
  std::thread local(simulate_here);
  std::vector<long> working_on(ranks, -1);
  int active = ranks - 1;
  while (active > 0) {
    // Poll with a short sleep: a blocking probe busy-waits in OpenMPI and would take a core
    // from the simulations. 100 us is small beside one run (milliseconds).
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      continue;
    }
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string message(static_cast<size_t>(length), '\0');
    MPI_Recv(message.data(), length, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    {
      std::lock_guard<std::mutex> guard(lock);
      if (status.MPI_TAG == kResult) record(working_on[status.MPI_SOURCE], message);
      if (status.MPI_TAG == kFailure && failure.empty()) failure = message;
    }
    const long next = take();
    working_on[status.MPI_SOURCE] = next;
    MPI_Send(&next, 1, MPI_LONG, status.MPI_SOURCE, kWork, MPI_COMM_WORLD);
    if (next < 0) --active;
  }
  local.join();
  journal.close();
  if (!failure.empty()) {
    std::cerr << failure << "\n";
    return 1;
  }
  rigflow::sweep::write_results(out, spec, rows);
  std::filesystem::remove(journal_path);
  std::cout << "wrote " << out << ": " << runs.size() << " runs on " << ranks << " MPI ranks\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // rank 0's second thread makes no MPI calls
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  CLI::App app{"rigflow sweep under MPI"};
  std::string file, out = "sweep.csv";
  bool resume = false;
  int threads = 1;
  auto* sweep = app.add_subcommand("sweep", "run a sweep across MPI ranks");
  sweep->add_option("SWEEP", file, "sweep file")->required();
  sweep->add_option("--out", out, "results CSV");
  sweep->add_option("--threads", threads, "ignored under MPI: one run per rank at a time");
  sweep->add_flag("--resume", resume, "keep the runs in OUT.partial");
  app.require_subcommand(1);
  int code = 0;
  try {
    app.parse(argc, argv);
    const auto spec = rigflow::sweep::load_sweep_file(file);
    const auto runs = rigflow::sweep::expand_runs(spec);
    if (rank == 0) {
      code = coordinate(spec, runs, out, resume, ranks);
    } else {
      serve(spec, runs);
    }
  } catch (const CLI::ParseError& e) {
    if (rank == 0) app.exit(e);
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
