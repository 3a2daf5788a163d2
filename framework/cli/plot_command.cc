// rigflow plot RESULTS.csv|.mat -o FIG.png|.svg: draws logged signals (see docs/plot.md).
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/plot/signal_plot.h"

namespace rigflow::cli {

namespace {

struct PlotOptions {
  std::string results, out;
  std::vector<std::string> signals;
  bool subplots = false, no_events = false;
  std::string title, size;
};

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "Draw signals of a result file as a PNG or SVG picture (see docs/plot.md)");
  auto o = std::make_shared<PlotOptions>();
  cmd->add_option("RESULTS", o->results, "result file of rigflow run: .csv or .mat")->required();
  cmd->add_option("-o,--out", o->out, "picture to write: .png or .svg")->required();
  cmd->add_option("--signals", o->signals,
                  "comma-separated signals: ports (plant.x) or elements (plant.x[1]); default: every port")
      ->delimiter(',');
  cmd->add_flag("--subplots", o->subplots, "one subplot per signal, sharing the time axis");
  cmd->add_option("--title", o->title, "title above the plot");
  cmd->add_option("--size", o->size, "picture size WIDTHxHEIGHT in pixels (default 1000x600, taller for subplots)");
  cmd->add_flag("--no-events", o->no_events, "leave out the event markers of RESULTS' .events.csv");
  return [o]() {
    plot::SignalPlotOptions options;
    options.signals = o->signals;
    options.subplots = o->subplots;
    options.title = o->title;
    options.events = !o->no_events;
    int width = 0, height = 0;
    if (!o->size.empty()) std::tie(width, height) = plot::parse_size(o->size);
    plot::plot_results_file(o->results, o->out, options, width, height);
    std::cout << "wrote " << o->out << "\n";
    return 0;
  };
}

}  // namespace rigflow::cli
