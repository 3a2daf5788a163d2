#include "framework/cli/scope_pictures.h"

#include <filesystem>

#include "framework/error.h"
#include "framework/picture_request.h"
#include "framework/plot/signal_plot.h"

namespace rigflow::cli {

namespace {

bool same_source(const SignalSource& a, const SignalSource& b) {
  return a.block == b.block && a.port == b.port && a.offset == b.offset && a.width == b.width;
}

// The column labels of a source, as column_labels() names them: "block.port[i]".
std::vector<std::string> labels_of(const Diagram& diagram, const SignalSource& s) {
  const Block& block = diagram.block(s.block);
  const std::string base = block.name() + "." + block.outputs()[s.port].name;
  std::vector<std::string> labels;
  for (int i = 0; i < s.width; ++i) labels.push_back(base + "[" + std::to_string(s.offset + i) + "]");
  return labels;
}

// What a source is called in a legend or y label: "plant.x" for a whole port, else its elements.
std::string name_of(const Diagram& diagram, const SignalSource& s) {
  const Block& block = diagram.block(s.block);
  const auto& port = block.outputs()[s.port];
  const std::string base = block.name() + "." + port.name;
  if (s.offset == 0 && s.width == port.width) return base;
  if (s.width == 1) return base + "[" + std::to_string(s.offset) + "]";
  return base + "[" + std::to_string(s.offset) + ":" + std::to_string(s.offset + s.width) + "]";
}

}  // namespace

bool log_scope_inputs(Diagram& diagram) {
  bool any = false;
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    if (!diagram.block(b).picture_request()) continue;
    any = true;
    for (int i = 0; i < static_cast<int>(diagram.block(b).inputs().size()); ++i) {
      const SignalSource& s = diagram.source(b, i);
      bool logged = false;
      for (const auto& l : diagram.logged()) logged = logged || same_source(l.source, s);
      if (!logged) diagram.mutable_logged().push_back(LoggedSignal{name_of(diagram, s), s, {}});
    }
  }
  return any;
}

// The first symbolic link met on the way from `folder` down to folder/relative (the file
// included), or "" if there is none: through a link, a diagram's relative path could still
// lead outside the output folder the user gave.
std::string symbolic_link_on_the_way(const std::filesystem::path& folder, const std::string& relative) {
  std::filesystem::path at = folder;
  for (const auto& part : std::filesystem::path(relative)) {
    at /= part;
    std::error_code ec;
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(at, ec))) return at.string();
  }
  return "";
}

std::vector<std::string> draw_run_pictures(const CompiledDiagram& compiled, const Simulator& simulator,
                                           const ResultTable& table, const std::string& results_path,
                                           const std::string& plot_path) {
  std::vector<std::string> written;
  const Diagram& diagram = compiled.diagram();
  plot::ResultData data = plot::from_table(table, plot::fired_events(simulator, compiled), results_path);
  data.units = plot::column_units(compiled);
  const std::filesystem::path folder = std::filesystem::path(results_path).parent_path();
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block* scope = &diagram.block(b);
    if (!scope->picture_request()) continue;
    const PictureRequest& s = *scope->picture_request();
    // checked when built; checked again here because this is where the file is written
    if (const std::string problem = picture_path_problem(s.file); !problem.empty())
      throw UserError(diagram.block_location(b), problem);
    plot::SignalPlotOptions options;
    options.subplots = s.subplots;
    options.title = s.title;
    for (int i = 0; i < static_cast<int>(scope->inputs().size()); ++i) {
      const auto labels = labels_of(diagram, diagram.source(b, i));
      const std::string name = name_of(diagram, diagram.source(b, i));
      if (labels.size() == 1) {
        options.signals.push_back(labels[0]);
      } else if (name.find('[') == std::string::npos) {
        options.signals.push_back(name);  // a whole port: one signal of several elements
      } else {
        options.signals.insert(options.signals.end(), labels.begin(), labels.end());
      }
    }
    const plot::Figure figure = plot::signal_figure(data, options);
    auto [width, height] = plot::default_size(figure.subplot_count());
    if (s.width > 0) width = s.width, height = s.height;
    if (const std::string link = symbolic_link_on_the_way(folder, s.file); !link.empty())
      throw UserError(diagram.block_location(b), "'file' leads through the symbolic link '" + link +
                                                     "', which may point outside the output folder; not written");
    const std::string path = (folder / s.file).string();
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    figure.save(path, width, height);
    written.push_back(path);
  }
  if (plot_path.empty()) return written;
  plot::SignalPlotOptions options;
  options.subplots = true;
  const plot::Figure figure = plot::signal_figure(data, options);
  const auto [width, height] = plot::default_size(figure.subplot_count());
  figure.save(plot_path, width, height);
  written.push_back(plot_path);
  return written;
}

}  // namespace rigflow::cli
