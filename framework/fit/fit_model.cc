#include "framework/fit/fit_model.h"

#include <cstdio>
#include <regex>

#include "framework/block_evaluator.h"
#include "framework/diagram.h"
#include "framework/error.h"

namespace rigflow::fit {

namespace {

std::string overlay_number_text(double value) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string element_label(const std::string& block, const PortDeclaration& port, int element) {
  return block + "." + port.name + (port.width > 1 ? "[" + std::to_string(element) + "]" : "");
}

}  // namespace

ModelBlock::ModelBlock(DiagramSpec spec, const std::string& block, const BlockRegistry& registry)
    : spec_(std::move(spec)), name_(block), registry_(registry) {
  for (std::size_t i = 0; i < spec_.blocks.size(); ++i)
    if (spec_.blocks[i].name == block) spec_index_ = static_cast<int>(i);
  if (spec_index_ < 0) {
    std::vector<std::string> names;
    for (const auto& b : spec_.blocks) names.push_back(b.name);
    throw UserError("the diagram " + spec_.file + " has no block '" + block + "'" + did_you_mean(block, names));
  }
  const Diagram diagram = build_diagram(spec_, registry_);
  const int index = diagram.block_index(block);
  initial_state_ = diagram.initial_state(index);
  std::vector<int> widths;
  for (const auto& port : diagram.block(index).inputs()) widths.push_back(port.width);
  nominal_ = make({}, Eigen::VectorXd());
  nominal_->resolve_widths(widths);
}

FitParameter ModelBlock::parameter(const std::string& key) const {
  const BlockSpec& b = spec_.blocks[spec_index_];
  const std::string name = key.substr(key.rfind('.') + 1);
  const BlockDoc& doc = registry_.doc(b.type);
  const ParameterDoc* found = nullptr;
  std::vector<std::string> names;
  for (const auto& p : doc.parameters) {
    names.push_back(p.name);
    if (p.name == name) found = &p;
  }
  if (!found)
    throw UserError("--param " + key + ": block '" + b.name + "' of type '" + b.type + "' has no parameter '" + name +
                    "'" + did_you_mean(name, names));
  if (found->type.rfind("number", 0) != 0)
    throw UserError("--param " + key + ": '" + name + "' of block '" + b.name + "' is a " + found->type +
                    ", not a number; the fit estimates numeric parameters");
  YAML::Node node = YAML::Clone(b.node);
  if (!node[name].IsDefined()) {
    if (found->default_value.empty())
      throw UserError("--param " + key + ": '" + name + "' has no value to start from");
    node[name] = found->default_value;
  }
  const BlockParameters params(node, b.file, *b.scope, doc, b.name);
  FitParameter p;
  p.key = key;
  p.name = name;
  p.start = params.number(name);
  return p;
}

std::unique_ptr<Block> ModelBlock::make(const std::vector<FitParameter>& parameters, const Eigen::VectorXd& values) const {
  const BlockSpec& b = spec_.blocks[spec_index_];
  YAML::Node node = YAML::Clone(b.node);
  for (std::size_t i = 0; i < parameters.size(); ++i) node[parameters[i].name] = overlay_number_text(values[static_cast<int>(i)]);
  const BlockParameters params(node, b.file, *b.scope, registry_.doc(b.type), b.name);
  std::unique_ptr<Block> block;
  try {
    block = registry_.factory(b.type)(params);
  } catch (const std::invalid_argument& e) {
    throw UserError(b.where, "block '" + b.name + "': " + e.what());
  }
  block->set_name(b.name);
  if (nominal_) {
    std::vector<int> widths;
    for (const auto& port : nominal_->inputs()) widths.push_back(port.width);
    block->resolve_widths(widths);
  }
  return block;
}

std::vector<PortElement> ModelBlock::elements(const std::string& text, bool input) const {
  static const std::regex pattern(R"(^([A-Za-z_][A-Za-z0-9_/]*)\.([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$)");
  std::smatch m;
  if (!std::regex_match(text, m, pattern) || m[1] != name_)
    throw UserError("'" + text + "': expected " + name_ + ".PORT or " + name_ + ".PORT[i], a port of the fitted block");
  const auto& ports = input ? nominal_->inputs() : nominal_->outputs();
  std::vector<std::string> names;
  for (std::size_t p = 0; p < ports.size(); ++p) {
    names.push_back(ports[p].name);
    if (ports[p].name != m[2]) continue;
    std::vector<PortElement> out;
    for (int e = 0; e < ports[p].width; ++e) {
      if (m[3].matched && e != std::stoi(m[3])) continue;
      out.push_back({static_cast<int>(p), e, element_label(name_, ports[p], e)});
    }
    if (out.empty())
      throw UserError("'" + text + "': " + name_ + "." + ports[p].name + " has " + std::to_string(ports[p].width) +
                      " elements");
    return out;
  }
  throw UserError("'" + text + "': block '" + name_ + "' has no " + (input ? "input" : "output") + " '" +
                  std::string(m[2]) + "'" + did_you_mean(m[2], names));
}

std::vector<PortElement> ModelBlock::inputs(const std::string& text) const { return elements(text, true); }
std::vector<PortElement> ModelBlock::outputs(const std::string& text) const { return elements(text, false); }

std::vector<PortElement> ModelBlock::all_inputs() const {
  std::vector<PortElement> out;
  for (const auto& port : nominal_->inputs())
    for (const auto& e : inputs(name_ + "." + port.name)) out.push_back(e);
  return out;
}

std::vector<PortElement> ModelBlock::all_outputs() const {
  std::vector<PortElement> out;
  for (const auto& port : nominal_->outputs())
    for (const auto& e : outputs(name_ + "." + port.name)) out.push_back(e);
  return out;
}

std::vector<int> ModelBlock::measured_states(const std::vector<PortElement>& outputs) const {
  const int n = nominal_->num_states();
  std::vector<int> state(outputs.size(), -1);
  if (n == 0) return state;
  BlockEvaluator evaluator(*nominal_);
  std::vector<Eigen::VectorXd> seen;
  for (const double shift : {0.0, 1.0}) {
    Eigen::VectorXd probe(n);
    for (int i = 0; i < n; ++i) probe[i] = 0.01 * (i + 1) + shift * 0.003 * (i + 2);
    evaluator.set_state(probe);
    evaluator.set_inputs(Eigen::VectorXd::Zero(evaluator.total_input_width()));
    Eigen::VectorXd y(outputs.size());
    for (std::size_t k = 0; k < outputs.size(); ++k) y[static_cast<int>(k)] = evaluator.output(outputs[k].port)[outputs[k].element];
    seen.push_back(probe);
    seen.push_back(y);
  }
  for (std::size_t k = 0; k < outputs.size(); ++k)
    for (int i = 0; i < n; ++i)
      if (seen[1][static_cast<int>(k)] == seen[0][i] && seen[3][static_cast<int>(k)] == seen[2][i]) state[k] = i;
  return state;
}

}  // namespace rigflow::fit
