#include "framework/cli/fit_experiments.h"

#include <algorithm>
#include <set>

#include "framework/error.h"
#include "hwio/rig_file.h"
#include "hwio/rig_link.h"

namespace rigflow::cli {

namespace {

std::pair<std::string, std::string> split_mapping(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw UserError(option + " " + text + ": expected BLOCK.PORT=COLUMN or BLOCK.PORT[i]=COLUMN");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

// The column for element k of `count` elements named by `column` ("sensor.out" → "sensor.out[k]").
std::string element_column(const std::string& column, int k, int count) {
  return count == 1 ? column : column + "[" + std::to_string(k) + "]";
}

// A column of one element may be logged as NAME or NAME[0].
std::string present_column(const fit::FitData& data, const std::string& name) {
  if (data.column(name) >= 0 || name.back() == ']' || data.column(name + "[0]") < 0) return name;
  return name + "[0]";
}

}  // namespace

const hwio::RigSpec& RtLogRigs::of(const fit::FitData& log) {
  std::string path = option_;
  if (path.empty()) {
    const auto found = log.meta.find("rig");
    if (found == log.meta.end())
      throw UserError(SourceLocation{log.path, 1, 1}, "the rt log has no '# rig:' line; name the rig file with --rig");
    path = found->second;
  }
  auto known = read_.find(path);
  if (known == read_.end()) known = read_.emplace(path, hwio::load_rig_file(path)).first;
  return known->second;
}

std::string rig_model_block(const std::vector<fit::FitData>& data, RtLogRigs& rigs) {
  const fit::FitData& first = data.front();
  for (const auto& d : data) {
    if (d.is_rt_log() != first.is_rt_log())
      throw UserError(SourceLocation{d.path, 1, 1}, std::string("this is ") + (d.is_rt_log() ? "an rt log" : "a results file") +
                                                        " but " + first.path + " is " +
                                                        (first.is_rt_log() ? "an rt log" : "a results file") +
                                                        ": logs of different kinds cannot be fitted together");
    if (d.is_rt_log()) {
      const auto diagram = d.meta.find("diagram"), first_diagram = first.meta.find("diagram");
      const std::string mine = diagram == d.meta.end() ? "" : diagram->second;
      const std::string theirs = first_diagram == first.meta.end() ? "" : first_diagram->second;
      if (mine != theirs)
        throw UserError(SourceLocation{d.path, d.meta_lines.count("diagram") ? d.meta_lines.at("diagram") : 1, 3},
                        "this log is of the diagram '" + mine + "' but " + first.path + " of '" + theirs +
                            "': logs of different diagrams cannot be fitted together");
    } else if (d.names != first.names) {
      std::string differing;
      for (const auto& n : d.names)
        if (std::find(first.names.begin(), first.names.end(), n) == first.names.end()) differing = n;
      for (const auto& n : first.names)
        if (std::find(d.names.begin(), d.names.end(), n) == d.names.end()) differing = n;
      throw UserError(SourceLocation{d.path, d.header_line, 1},
                      "this results file's columns differ from those of " + first.path +
                          (differing.empty() ? "" : " (column '" + differing + "')") +
                          ": logs of different diagrams cannot be fitted together");
    }
  }
  if (!first.is_rt_log()) return "";
  const hwio::RigSpec& rig = rigs.of(first);
  if (rig.replaces.size() != 1)
    throw UserError(SourceLocation{rig.file, 0, 0}, "the rig replaces " + std::to_string(rig.replaces.size()) +
                                                        " blocks; rigflow fit models one replaced block");
  return rig.replaces.front();
}

fit::Experiment make_experiment(const fit::FitData& data, const fit::ModelBlock& model, const Diagram& diagram,
                                const ExperimentOptions& options, RtLogRigs& rigs) {
  fit::Experiment x;
  x.data = &data;
  x.hold = options.hold.empty() ? data.is_rt_log() : options.hold == "zoh";
  std::set<std::string> driven;
  const auto add_input = [&](const fit::PortElement& e, const std::string& column, const std::string& why) {
    x.inputs.push_back({e, data.required_column(present_column(data, column), why)});
    driven.insert(e.label);
  };
  const auto add_output = [&](const fit::PortElement& e, const std::string& column, const std::string& why) {
    x.outputs.push_back({e, data.required_column(present_column(data, column), why), -1});
  };
  for (const auto& text : options.inputs) {
    const auto [port, column] = split_mapping(text, "--input");
    const auto elements = model.inputs(port);
    for (std::size_t k = 0; k < elements.size(); ++k)
      add_input(elements[k], element_column(column, static_cast<int>(k), static_cast<int>(elements.size())),
                "--input " + text);
  }
  for (const auto& text : options.outputs) {
    const auto [port, column] = split_mapping(text, "--output");
    const auto elements = model.outputs(port);
    for (std::size_t k = 0; k < elements.size(); ++k)
      add_output(elements[k], element_column(column, static_cast<int>(k), static_cast<int>(elements.size())),
                 "--output " + text);
  }
  if (data.is_rt_log()) {
    const hwio::RigSpec& rig = rigs.of(data);
    for (const auto& a : rig.actuators) {
      if (a.block != model.name()) continue;
      for (const auto& e : model.inputs(a.block + "." + a.port))
        if (e.element == a.element && !driven.count(e.label))
          add_input(e, "rig.command." + hwio::channel_name(a), "the applied command to " + e.label);
    }
    if (options.outputs.empty())
      for (const auto& s : rig.sensors) {
        if (s.block != model.name()) continue;
        for (const auto& e : model.outputs(s.block + "." + s.port))
          if (e.element == s.element) add_output(e, "rig.sensor." + hwio::channel_name(s), "the sensor " + e.label);
      }
  } else {
    const int b = diagram.block_index(model.name());
    for (const auto& e : model.all_inputs()) {
      if (driven.count(e.label)) continue;
      const SignalSource& source = diagram.source(b, e.port);
      if (source.block < 0) continue;
      const Block& from = diagram.block(source.block);
      const auto& port = from.outputs()[source.port];
      const int element = source.offset + e.element;
      const std::string column = from.name() + "." + port.name + (port.width > 1 ? "[" + std::to_string(element) + "]" : "");
      add_input(e, column, "the input " + e.label + " (the signal wired to it; or name a column with --input " +
                               e.label + "=COLUMN)");
    }
    if (options.outputs.empty())
      for (const auto& e : model.all_outputs())
        if (data.column(present_column(data, e.label)) >= 0) add_output(e, e.label, "");
  }
  for (const auto& e : model.all_inputs())
    if (!driven.count(e.label))
      throw UserError(SourceLocation{data.path, data.header_line, 1},
                      "no column drives the input " + e.label + " of the fitted block; name one with --input " + e.label +
                          "=COLUMN");
  if (x.outputs.empty())
    throw UserError(SourceLocation{data.path, data.header_line, 1},
                    "the log has no column of an output of '" + model.name() +
                        "' to compare with; log one, or name columns with --output BLOCK.PORT=COLUMN");
  std::vector<fit::PortElement> compared;
  for (const auto& o : x.outputs) compared.push_back(o.source);
  const auto states = model.measured_states(compared);
  std::vector<int> used = {data.column("t")};
  for (std::size_t k = 0; k < x.outputs.size(); ++k) {
    x.outputs[k].state = states[k];
    used.push_back(x.outputs[k].column);
  }
  for (const auto& in : x.inputs) used.push_back(in.column);
  fit::check_finite(data, used);
  return x;
}

}  // namespace rigflow::cli
