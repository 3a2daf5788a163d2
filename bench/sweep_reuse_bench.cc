// Sweep runs against simulating the same diagram once, already compiled (issue 13, part 3).
//
// The region sweep (diagrams/sweeps/tlip_region.yaml) changes only the pendulum's initial
// state. Measured in the same run, on one thread, over the same points:
//   baseline  the diagram built and compiled once, each point simulated by one Simulator after
//             setting its initial state: the cost of the simulation alone;
//   worker    sweep::SweepWorker::run, what `rigflow sweep` does on each thread (the metrics
//             included): target at most 1.2 x the baseline per run;
//   rebuild   sweep::run_one, a fresh load, build, design and compile per run (how every run
//             was done before this worker).
// Each is timed over the same points, interleaved; the best of the trials is kept.
//
// sweep_reuse_bench [SWEEP_FILE (default: diagrams/sweeps/tlip_region.yaml)] [EVERY (default 21:
//                   every 21st point, 21 of the region's 441)] [TRIALS (default 2)]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/timing.h"
#include "blocks/standard_blocks.h"
#include "framework/error.h"
#include "framework/loader.h"
#include "framework/simulator.h"
#include "framework/sweep/sweep_runner.h"

namespace {

using rigflow::sweep::RunPoint;

// The compiled diagram and one simulator, initial states set from the sweep's `set:` entries.
double simulate_only(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& points) {
  rigflow::LoadOptions options;
  options.overrides = rigflow::sweep::overrides_for(spec, points.front());
  rigflow::Diagram diagram = rigflow::build_diagram(
      rigflow::load_diagram_text(spec.diagram_text, spec.diagram_path, options), rigflow::standard_registry());
  if (spec.t_end > 0) diagram.simulation.t_end = spec.t_end;
  const rigflow::SimulationSpec settings = diagram.simulation;
  rigflow::CompiledDiagram compiled(std::move(diagram));
  rigflow::Simulator simulator(compiled, settings);
  std::vector<int> blocks;
  for (const auto& s : spec.settings)
    blocks.push_back(compiled.diagram().block_index(s.target.substr(0, s.target.rfind('.'))));
  return rigflow::bench::time_of([&] {
           for (const RunPoint& point : points) {
             const auto values = rigflow::sweep::setting_values(spec, point);
             for (size_t k = 0; k < values.size(); ++k)
               simulator.set_initial_state(blocks[k], Eigen::Map<const Eigen::VectorXd>(values[k].data(), values[k].size()));
             rigflow::ResultTable table;
             try {
               simulator.run(table);
             } catch (const rigflow::SimulationError&) {
               // a state the controller cannot catch: a failed run of the sweep, timed all the same
             }
           }
         })
      .wall;
}

double through_worker(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& points) {
  rigflow::sweep::SweepWorker worker(spec, rigflow::standard_registry());
  return rigflow::bench::time_of([&] {
           for (const RunPoint& point : points) worker.run(point);
         })
      .wall;
}

double rebuilding(const rigflow::sweep::SweepSpec& spec, const std::vector<RunPoint>& points) {
  return rigflow::bench::time_of([&] {
           for (const RunPoint& point : points) rigflow::sweep::run_one(spec, point, rigflow::standard_registry());
         })
      .wall;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? std::string(argv[1]) : std::string(RIGFLOW_SOURCE_DIR) + "/diagrams/sweeps/tlip_region.yaml";
  const long every = argc > 2 ? std::max(1L, std::atol(argv[2])) : 21;
  const int trials = argc > 3 ? std::max(1, std::atoi(argv[3])) : 2;
  const auto spec = rigflow::sweep::load_sweep_file(file);
  std::vector<RunPoint> points;
  const std::vector<RunPoint> all = rigflow::sweep::expand_runs(spec);
  for (size_t i = 0; i < all.size(); i += static_cast<size_t>(every)) points.push_back(all[i]);
  for (const auto& s : spec.settings)
    if (s.target.size() < 8 || s.target.compare(s.target.size() - 8, 8, ".initial") != 0) {
      std::fprintf(stderr, "sweep_reuse_bench: '%s' is not an initial state\n", s.target.c_str());
      return 1;
    }
  double baseline = 1e300, worker = 1e300, rebuild = 1e300;
  for (int trial = 0; trial < trials; ++trial) {
    baseline = std::min(baseline, simulate_only(spec, points));
    worker = std::min(worker, through_worker(spec, points));
    rebuild = std::min(rebuild, rebuilding(spec, points));
  }
  const double n = static_cast<double>(points.size());
  std::printf("sweep_reuse_bench: %zu runs of %s, one thread, best of %d\n", points.size(), spec.file.c_str(), trials);
  std::printf("  simulate only (compiled once): %8.1f us/run  %7.1f runs/s\n", 1e6 * baseline / n, n / baseline);
  std::printf("  sweep worker (reused build):   %8.1f us/run  %7.1f runs/s\n", 1e6 * worker / n, n / worker);
  std::printf("  rebuild every run (run_one):   %8.1f us/run  %7.1f runs/s\n", 1e6 * rebuild / n, n / rebuild);
  const double ratio = worker / baseline;
  std::printf("  worker / simulate only = %.3f (target <= 1.2): %s\n", ratio, ratio <= 1.2 ? "met" : "NOT met");
  std::printf("  rebuild / worker = %.2f\n", rebuild / worker);
  return ratio <= 1.2 ? 0 : 2;
}
