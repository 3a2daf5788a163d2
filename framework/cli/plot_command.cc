// rigflow plot RESULTS.csv|.mat -o FIG.png|.svg: draws logged signals (see docs/plot.md).
#include <iostream>
#include <memory>
#include <optional>

#include "framework/cli/commands.h"
#include "framework/plot/signal_plot.h"

namespace rigflow::cli {

namespace {

struct PlotOptions {
  std::string results, out;
  std::vector<std::string> signals;
  bool subplots = false, no_events = false, all_events = false;
  double from = 0, to = 0;
  CLI::Option *from_option = nullptr, *to_option = nullptr;  // given or not
  std::string title, size;
};

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "Draw signals of a result file as a PNG or SVG picture (see docs/plot.md)");
  auto o = std::make_shared<PlotOptions>();
  cmd->add_option("RESULTS", o->results, "result file of rigflow run: .csv or .mat")->required();
  cmd->add_option("-o,--out", o->out, "picture to write: .png or .svg")->required();
  // One word per occurrence, split at commas: "--signals a,b" and "--signals a --signals b" are
  // the same; "--signals a b" is bad usage (CLI11's "..." in the help is the repetition).
  cmd->add_option("--signals", o->signals,
                  "signals to draw, comma-separated or the option repeated: ports (plant.x) or elements "
                  "(plant.x[1]); default: every port")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("NAME[,NAME...]");
  cmd->add_flag("--subplots", o->subplots, "one subplot per signal, sharing the time axis");
  cmd->add_option("--title", o->title, "title above the plot");
  cmd->add_option("--size", o->size, "picture size WIDTHxHEIGHT in pixels (default 1000x600, taller for subplots)");
  o->from_option = cmd->add_option("--from", o->from, "draw from this time on (s; default: the first row)");
  o->to_option = cmd->add_option("--to", o->to, "draw up to this time (s; default: the last row)");
  auto* no_events = cmd->add_flag("--no-events", o->no_events, "leave out the event markers of RESULTS' .events.csv");
  cmd->add_flag("--all-events", o->all_events,
                "one marker per event; by default runs of close events share one marker, at most " +
                    std::to_string(plot::kMaxEventMarkers))
      ->excludes(no_events);
  return [o]() {
    plot::SignalPlotOptions options;
    options.signals = o->signals;
    options.subplots = o->subplots;
    options.title = o->title;
    options.events = !o->no_events;
    options.all_events = o->all_events;
    if (o->from_option->count() > 0) options.from = o->from;
    if (o->to_option->count() > 0) options.to = o->to;
    int width = 0, height = 0;
    if (!o->size.empty()) std::tie(width, height) = plot::parse_size(o->size);
    plot::plot_results_file(o->results, o->out, options, width, height);
    std::cout << "wrote " << o->out << "\n";
    return 0;
  };
}

}  // namespace rigflow::cli
