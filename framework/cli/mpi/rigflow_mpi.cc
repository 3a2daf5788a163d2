// rigflow-mpi: `rigflow sweep` spread over MPI ranks. `mpirun -np N rigflow sweep ...` starts
// this program (rigflow hands over to it when it finds itself under mpirun), so the plain
// rigflow binary never needs MPI. Rank 0 hands out run indices one at a time (dynamic load
// balancing) and gathers the rows; every rank simulates, rank 0 too: its main thread hands out
// work (polling, so it does not spin a core) while a second thread of it simulates, so
// `-np N` puts N processes to work. Work goes out in batches that shrink as the sweep nears its
// end (guided self-scheduling), and each worker keeps one batch in hand while it works on
// another, so it never waits for rank 0's reply: with one run per message and a round trip
// after each, 2 ranks reached 78 % of twice one rank's rate (bench/sweep_scaling.sh). Only
// rank 0's main thread calls MPI (MPI_THREAD_FUNNELED).
// The results file is the same as the threaded one: same rows, same order, same provenance.
// The C API only: OpenMPI's deprecated C++ bindings would need another library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "hwio/register.h"  // the registry of every command (framework/cli/command_registry.h)
#include "framework/sweep/sweep_runner.h"

namespace {

using rigflow::sweep::RunPoint;

enum Tag { kReady = 1, kResult = 2, kWork = 3, kFailure = 4 };

constexpr int kLargestBatch = 32;

// Every message a worker sends gets exactly one batch in reply (empty when nothing is left); a
// worker has this many requests open at a time: one batch to work on, one on its way.
constexpr int kRequestsInFlight = 2;

// A worker: asks for work, simulates each batch it receives, sends the batch's rows back in one
// message (one line each, in the order given), which asks for the next batch. Stops when every
// request has been answered and the answers have run dry.
void serve(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& runs) {
  for (int i = 0; i < kRequestsInFlight; ++i) MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  int open_requests = kRequestsInFlight;
  bool failed = false;
  std::vector<long> batch(kLargestBatch);
  rigflow::sweep::SweepWorker worker(spec, rigflow::hwio::standard_and_hwio_registry());  // reused across batches
  while (open_requests > 0) {
    MPI_Status status;
    MPI_Recv(batch.data(), kLargestBatch, MPI_LONG, 0, kWork, MPI_COMM_WORLD, &status);
    --open_requests;
    int count = 0;
    MPI_Get_count(&status, MPI_LONG, &count);
    if (count == 0) continue;  // nothing left: no new request
    std::string rows = "an earlier run on this rank failed";
    int tag = kFailure;
    try {
      if (!failed) {
        rows.clear();
        for (int i = 0; i < count; ++i) {
          const RunPoint& point = runs[static_cast<size_t>(batch[i])];
          rows += rigflow::sweep::format_row(point, worker.run(point));
          rows += '\n';
        }
        tag = kResult;
      }
    } catch (const std::exception& e) {
      rows = e.what();
      failed = true;
    }
    MPI_Send(rows.data(), static_cast<int>(rows.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
    ++open_requests;
  }
}

// Splits a worker's message back into its rows.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(text.substr(start, end - start));
  return lines;
}

// Rank 0: hands out the runs not yet journalled, journals each row, writes the file at the end.
int coordinate(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& runs, const std::string& out,
               bool resume, int ranks) {
  const auto started = std::chrono::steady_clock::now();
  const std::string journal_path = out + ".partial";
  std::vector<std::pair<long, std::string>> rows;
  std::vector<char> done(runs.size(), 0);
  if (resume) rows = rigflow::sweep::read_journal(journal_path);
  else std::filesystem::remove(journal_path);
  for (const auto& [index, text] : rows)
    if (index >= 0 && index < static_cast<long>(runs.size())) done[index] = 1;
  const size_t done_before = static_cast<size_t>(std::count(done.begin(), done.end(), 1));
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
  // Up to `most` of the next runs to do; none when there are none left (or a run threw).
  auto take = [&](size_t most) {
    std::lock_guard<std::mutex> guard(lock);
    std::vector<long> batch;
    while (failure.empty() && !pending.empty() && batch.size() < most) {
      batch.push_back(pending.back());
      pending.pop_back();
    }
    return batch;
  };
  // Guided self-scheduling: a share of what is left, so the last batches are single runs.
  auto batch_size = [&]() -> size_t {
    std::lock_guard<std::mutex> guard(lock);
    return std::clamp<size_t>(pending.size() / (2 * kRequestsInFlight * static_cast<size_t>(ranks)), 1, kLargestBatch);
  };
  // Rank 0's own simulations, in a thread beside the coordinating loop (no MPI calls in it).
  auto simulate_here = [&]() {
    rigflow::sweep::SweepWorker worker(spec, rigflow::hwio::standard_and_hwio_registry());
    for (std::vector<long> one = take(1); !one.empty(); one = take(1)) {
      const long index = one.front();
      std::string row, error;
      try {
        row = rigflow::sweep::format_row(runs[index], worker.run(runs[index]));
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
  // Per worker, the batches sent and not yet answered, oldest first (MPI keeps the order of the
  // messages between two ranks, so answers come back in this order).
  std::vector<std::deque<std::vector<long>>> working_on(static_cast<size_t>(ranks));
  long open_requests = static_cast<long>(ranks - 1) * kRequestsInFlight;
  while (open_requests > 0) {
    // Poll with a short sleep: a blocking probe busy-waits in OpenMPI and would take a core
    // from the simulations. A worker has its next batch in hand, so the delay costs nothing.
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string message(static_cast<size_t>(length), '\0');
    MPI_Recv(message.data(), length, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    auto& queue = working_on[static_cast<size_t>(status.MPI_SOURCE)];
    if (status.MPI_TAG == kResult || status.MPI_TAG == kFailure) {
      std::lock_guard<std::mutex> guard(lock);
      const std::vector<long> batch = std::move(queue.front());
      queue.pop_front();
      if (status.MPI_TAG == kResult) {
        const std::vector<std::string> lines = lines_of(message);
        if (lines.size() != batch.size() && failure.empty())
          failure = "rank " + std::to_string(status.MPI_SOURCE) + " returned " + std::to_string(lines.size()) +
                    " rows for " + std::to_string(batch.size()) + " runs";
        for (size_t i = 0; i < std::min(lines.size(), batch.size()); ++i) record(batch[i], lines[i]);
      }
      if (status.MPI_TAG == kFailure && failure.empty()) failure = message;
    }
    std::vector<long> next = take(batch_size());
    MPI_Send(next.data(), static_cast<int>(next.size()), MPI_LONG, status.MPI_SOURCE, kWork, MPI_COMM_WORLD);
    if (next.empty()) --open_requests;  // the worker makes no new request for an empty batch
    else queue.push_back(std::move(next));
  }
  local.join();
  journal.close();
  if (!failure.empty()) {
    std::cerr << failure << "\n";
    return 1;
  }
  rigflow::sweep::write_results(out, spec, rows);
  std::filesystem::remove(journal_path);
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - started;
  std::cout << "wrote " << out << ": " << runs.size() << " runs on " << ranks << " MPI ranks\n";
  std::cout << rigflow::sweep::timing_line(static_cast<long>(runs.size() - done_before), took.count());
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
    const auto spec = rigflow::sweep::load_sweep_file(file, &rigflow::hwio::standard_and_hwio_registry());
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
