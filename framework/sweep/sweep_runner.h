// Running a sweep: a SweepWorker per thread builds and compiles the diagram once and reuses it
// for every run that changes only initial states; a run that changes other numbers rebuilds it,
// re-designing only the designs those numbers reach (framework/design.h). Each run is
// simulated and its logged signals reduced to the sweep's metrics. Runs are spread over a
// pool of threads; every finished run is journalled at once, so an interrupted sweep keeps its
// results and can resume.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/diagram.h"
#include "framework/registry.h"
#include "framework/simulator.h"
#include "framework/sweep/sweep_spec.h"

namespace rigflow::sweep {

struct RunResult {
  long index = 0;
  bool ok = false;
  std::string reason;            // why a run failed
  std::vector<double> metrics;   // one per metric (NaN where it could not be computed)
};

// Runs the runs of one thread (or MPI rank), one after another.
class SweepWorker {
 public:
  SweepWorker(const SweepSpec& spec, const BlockRegistry& registry);
  ~SweepWorker();
  SweepWorker(const SweepWorker&) = delete;
  SweepWorker& operator=(const SweepWorker&) = delete;

  // Simulates one run. Never throws for a failing simulation: the failure becomes the result.
  // Throws UserError when the sweep's settings do not fit the diagram (that fails every run).
  RunResult run(const RunPoint& point);
  long builds() const { return builds_; }  // diagrams built so far
  long designs_reused() const;             // designs taken over from an earlier build

 private:
  void build(const std::map<std::string, std::string>& overrides);

  const SweepSpec& spec_;
  const BlockRegistry& registry_;
  DesignReuse reuse_;
  std::unique_ptr<CompiledDiagram> compiled_;
  std::unique_ptr<Simulator> simulator_;
  std::map<std::string, std::string> built_structure_;  // the overrides other than initial states
  std::vector<int> initial_blocks_;  // per setting: the block whose initial state it sets, or -1
  bool reusable_ = false;
  long builds_ = 0;
};

// One run on a worker of its own (nothing reused).
RunResult run_one(const SweepSpec& spec, const RunPoint& point, const BlockRegistry& registry);

// The results file's provenance lines ("# key: value") and column header.
std::string results_preamble(const SweepSpec& spec);
// One results row; the same text whichever thread or MPI rank produced it.
std::string format_row(const RunPoint& point, const RunResult& result);

struct SweepOptions {
  int threads = 1;
  std::string out = "sweep.csv";
  bool resume = false;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT) to stop after the current runs
  std::function<void(long done, long total)> progress;
};

struct SweepSummary {
  long total = 0, finished = 0, failed = 0, skipped = 0;  // skipped: found in the journal
  bool interrupted = false;
};

// Runs every run not yet in the journal (OUT.partial) on `threads` threads, then writes OUT
// sorted by run index and removes the journal.
SweepSummary run_sweep(const SweepSpec& spec, const BlockRegistry& registry, const SweepOptions& options);

// "sweep: N runs in T s (R runs/s), not counting start-up\n": the time from the first run handed
// out to the results file written, printed by the threaded and the MPI sweep alike (under
// mpirun the launch of the ranks takes a constant few tenths of a second more).
std::string timing_line(long runs, double seconds);

// Indices already in a journal file (for resuming), with their row text.
std::vector<std::pair<long, std::string>> read_journal(const std::string& path);
// Writes the final results file from row texts (sorted by index here).
void write_results(const std::string& path, const SweepSpec& spec, std::vector<std::pair<long, std::string>> rows);

}  // namespace rigflow::sweep
