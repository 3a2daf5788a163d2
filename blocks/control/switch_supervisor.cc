#include "blocks/control/switch_supervisor.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <tuple>

#include "blocks/control/lqr.h"
#include "framework/control/peak_response.h"
#include "framework/diagram.h"

namespace rigflow {
namespace {

bool identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\n");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t\n") - begin + 1);
}

// Positions of a boolean operator (`word` or `symbol`) at parenthesis depth 0.
std::vector<std::pair<size_t, size_t>> split_points(const std::string& text, const std::string& word,
                                                    const std::string& symbol) {
  std::vector<std::pair<size_t, size_t>> points;  // position, length
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth != 0) continue;
    if (text.compare(i, symbol.size(), symbol) == 0) {
      points.emplace_back(i, symbol.size());
      i += symbol.size() - 1;
    } else if (text.compare(i, word.size(), word) == 0 && (i == 0 || !identifier_char(text[i - 1])) &&
               (i + word.size() >= text.size() || !identifier_char(text[i + word.size()]))) {
      points.emplace_back(i, word.size());
      i += word.size() - 1;
    }
  }
  return points;
}

std::vector<std::string> split(const std::string& text, const std::vector<std::pair<size_t, size_t>>& points) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (const auto& [position, length] : points) {
    parts.push_back(text.substr(start, position - start));
    start = position + length;
  }
  parts.push_back(text.substr(start));
  return parts;
}

// True if `text` is "( ... )" with the first parenthesis closing at the very end.
bool wrapped_in_parentheses(const std::string& text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') return false;
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '(') ++depth;
    if (text[i] == ')' && --depth == 0) return i == text.size() - 1;
  }
  return false;
}

}  // namespace

SwitchSupervisor::SwitchSupervisor(SupervisorSettings settings) : settings_(std::move(settings)) {
  SupervisorSettings& s = settings_;
  if (s.modes.empty()) throw std::invalid_argument("'modes' must name at least one mode");
  for (size_t i = 0; i < s.modes.size(); ++i)
    if (std::count(s.modes.begin(), s.modes.end(), s.modes[i]) > 1)
      throw std::invalid_argument("mode '" + s.modes[i] + "' is listed twice");
  initial_mode_ = s.initial_mode.empty() ? 0 : mode_index(s.initial_mode, "initial_mode");
  if (!(s.dwell >= 0)) throw std::invalid_argument("'dwell' must not be negative");
  if (s.command_width < 1) throw std::invalid_argument("'command_width' must be at least 1");
  if (!s.coefficients_from.empty() && s.coefficients.size() > 0)
    throw std::invalid_argument("give 'coefficients' or 'coefficients_from', not both");
  if (s.coefficients_row < 0) throw std::invalid_argument("'coefficients_row' must not be negative");
  coefficients_ = s.coefficients;

  // Ports: the measurements, then each distinct command port.
  std::vector<std::string> port_names;
  for (const auto& [port, elements] : s.inputs) {
    if (elements.empty()) throw std::invalid_argument("input '" + port + "' has no elements");
    if (std::count(port_names.begin(), port_names.end(), port))
      throw std::invalid_argument("input '" + port + "' is declared twice");
    port_names.push_back(port);
    declare_input(port, static_cast<int>(elements.size()));
  }
  first_command_port_ = static_cast<int>(port_names.size());
  command_port_of_mode_.assign(s.modes.size(), -1);
  for (const auto& [mode, port] : s.commands) {
    const int m = mode_index(mode, "commands");
    auto it = std::find(port_names.begin() + first_command_port_, port_names.end(), port);
    if (std::find(port_names.begin(), port_names.begin() + first_command_port_, port) !=
        port_names.begin() + first_command_port_)
      throw std::invalid_argument("command port '" + port + "' is also a measurement input");
    if (it == port_names.end()) {
      port_names.push_back(port);
      declare_input(port, s.command_width);
      it = port_names.end() - 1;
    }
    command_port_of_mode_[m] = static_cast<int>(it - port_names.begin());
  }
  if (!s.commands.empty())
    for (size_t m = 0; m < s.modes.size(); ++m)
      if (command_port_of_mode_[m] < 0) throw std::invalid_argument("mode '" + s.modes[m] + "' has no command");

  std::vector<int> measurements, commands;
  for (int i = 0; i < first_command_port_; ++i) measurements.push_back(i);
  for (int i = first_command_port_; i < static_cast<int>(port_names.size()); ++i) commands.push_back(i);
  declare_output("mode", 1, Feedthrough::kNone);  // a mode changes only at events
  for (const auto& [name, text] : s.expressions) {
    if (name == "mode" || name == "out") throw std::invalid_argument("expression name '" + name + "' is reserved");
    declare_output(name, 1, measurements);
  }
  if (!s.commands.empty()) declare_output("out", s.command_width, commands);
  if (s.dwell > 0) declare_continuous_state(Eigen::VectorXd::Zero(1), {"time_in_mode"});
  declare_zero_crossings(static_cast<int>(s.transitions.size()));
  // modes[0]: the mode index + 1, 0 until the run starts; modes[1]: the transition whose zero
  // crossing has just risen through 0, + 1 (0 for none).
  declare_modes(2);

  for (const auto& t : s.transitions) {
    mode_index(t.from, "transitions");
    mode_index(t.to, "transitions");
    if (!(t.hysteresis >= 0)) throw std::invalid_argument("'hysteresis' must not be negative");
  }
  // With coefficients or an operating point from another block, wait for prepare().
  if (s.coefficients_from.empty() && s.operating_point_from.empty()) compile();
}

SwitchSupervisor::~SwitchSupervisor() = default;

int SwitchSupervisor::mode_index(const std::string& name, const std::string& where) const {
  const auto& modes = settings_.modes;
  auto it = std::find(modes.begin(), modes.end(), name);
  if (it == modes.end()) throw std::invalid_argument("'" + where + "': no mode named '" + name + "'");
  return static_cast<int>(it - modes.begin());
}

void SwitchSupervisor::prepare(const Diagram& diagram) {
  const SupervisorSettings& s = settings_;
  auto find_lqr = [&](const std::string& key, const std::string& name) -> Lqr& {
    int index = -1;
    const size_t slash = this->name().rfind('/');
    if (slash != std::string::npos) index = diagram.block_index(this->name().substr(0, slash + 1) + name);
    if (index < 0) index = diagram.block_index(name);
    if (index < 0) throw std::invalid_argument("'" + key + "': no block named '" + name + "'");
    const Lqr* lqr = dynamic_cast<const Lqr*>(&diagram.block(index));
    if (!lqr) throw std::invalid_argument("'" + key + "': block '" + name + "' is not an lqr block");
    // Blocks are prepared in order; the LQR may not have designed K yet. The block object is
    // owned non-const by the diagram, and Lqr::prepare does its work only once.
    Lqr& designed = const_cast<Lqr&>(*lqr);
    designed.prepare(diagram);
    return designed;
  };
  if (!s.coefficients_from.empty()) {
    const Lqr& lqr = find_lqr("coefficients_from", s.coefficients_from);
    const Eigen::MatrixXd closed_loop = lqr.A() - lqr.B() * lqr.K();
    if (s.coefficients_row >= closed_loop.rows())
      throw std::invalid_argument("'coefficients_row' must be below " + std::to_string(closed_loop.rows()));
    const control::PeakCoefficients peaks = control::peak_coefficients(closed_loop, s.coefficients_row);
    coefficients_ = peaks.coefficients;
    coefficient_times_ = peaks.times;
  }
  if (!s.operating_point_from.empty()) operating_point_ = find_lqr("operating_point_from", s.operating_point_from).x0();
  if (!compiled_) compile();
}

void SwitchSupervisor::compile() {
  const SupervisorSettings& s = settings_;
  // Every variable gets a slot first; values_ is never resized afterwards (parsers hold pointers).
  auto add = [&](const std::string& name) {
    for (const auto& [existing, slot] : variable_slots_)
      if (existing == name) throw std::invalid_argument("the name '" + name + "' is defined twice");
    variable_slots_.emplace_back(name, static_cast<int>(variable_slots_.size()));
  };
  for (const auto& [port, elements] : s.inputs) {
    input_slot_.push_back(static_cast<int>(variable_slots_.size()));
    for (const auto& element : elements) add(element);
  }
  time_slot_ = static_cast<int>(variable_slots_.size());
  add("t");
  for (const auto& [name, value] : s.parameters) add(name);
  if (s.has_threshold) add("threshold");
  for (Eigen::Index j = 0; j < coefficients_.size(); ++j) add(s.coefficients_name + std::to_string(j + 1));
  for (Eigen::Index j = 0; j < operating_point_.size(); ++j) add("x0_" + std::to_string(j + 1));
  first_expression_slot_ = static_cast<int>(variable_slots_.size());
  for (const auto& [name, text] : s.expressions) add(name);
  values_.assign(variable_slots_.size(), 0.0);
  int slot = time_slot_ + 1;
  for (const auto& [name, value] : s.parameters) values_[slot++] = value;
  if (s.has_threshold) values_[slot++] = s.threshold;
  for (Eigen::Index j = 0; j < coefficients_.size(); ++j) values_[slot++] = coefficients_[j];
  for (Eigen::Index j = 0; j < operating_point_.size(); ++j) values_[slot++] = operating_point_[j];

  for (const auto& [name, text] : s.expressions) {
    try {
      expression_parsers_.push_back(add_parser(text));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("expression '" + name + "': " + e.what());
    }
  }
  for (const auto& t : s.transitions) {
    try {
      transitions_.push_back({mode_index(t.from, "transitions"), mode_index(t.to, "transitions"),
                              parse_condition(t.guard, t.hysteresis)});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("guard '" + t.guard + "': " + e.what());
    }
  }
  compiled_ = true;
}

int SwitchSupervisor::add_parser(const std::string& expression) {
  auto parser = std::make_unique<mu::Parser>();
  try {
    for (const auto& [name, slot] : variable_slots_) parser->DefineVar(name, &values_[slot]);
    parser->SetExpr(expression);
    parser->Eval();  // parses now (errors here, not while simulating) and builds the bytecode
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument("cannot read '" + expression + "': " + e.GetMsg());
  }
  parsers_.push_back(std::move(parser));
  return static_cast<int>(parsers_.size()) - 1;
}

int SwitchSupervisor::parse_condition(const std::string& raw, double margin) {
  const std::string text = trim(raw);
  if (text.empty()) throw std::invalid_argument("an empty condition");
  for (const auto& [word, symbol, kind] : {std::make_tuple("or", "||", Condition::kOr),
                                           std::make_tuple("and", "&&", Condition::kAnd)}) {
    const auto points = split_points(text, word, symbol);
    if (points.empty()) continue;
    Condition node{kind, {}, -1, -1, 0.0};
    for (const auto& part : split(text, points)) node.children.push_back(parse_condition(part, margin));
    conditions_.push_back(node);
    return static_cast<int>(conditions_.size()) - 1;
  }
  // A comparison at depth 0, else a parenthesised condition.
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth != 0 || (c != '<' && c != '>')) continue;
    const bool or_equal = i + 1 < text.size() && text[i + 1] == '=';
    Condition node{c == '<' ? (or_equal ? Condition::kLessEqual : Condition::kLess)
                            : (or_equal ? Condition::kGreaterEqual : Condition::kGreater),
                   {}, -1, -1, margin};
    const std::string right = text.substr(i + (or_equal ? 2 : 1));
    if (right.find_first_of("<>") != std::string::npos)
      throw std::invalid_argument("chained comparisons are not supported; combine them with 'and'");
    node.left = add_parser(text.substr(0, i));
    node.right = add_parser(right);
    conditions_.push_back(node);
    return static_cast<int>(conditions_.size()) - 1;
  }
  if (wrapped_in_parentheses(text)) return parse_condition(text.substr(1, text.size() - 2), margin);
  throw std::invalid_argument("'" + text + "' is not a comparison (use <, <=, > or >=)");
}

void SwitchSupervisor::load_variables(const Context& context) const {
  for (size_t port = 0; port < input_slot_.size(); ++port) {
    const double* in = context.input(static_cast<int>(port));
    const int width = inputs()[port].width;
    for (int i = 0; i < width; ++i) values_[input_slot_[port] + i] = in[i];
  }
  values_[time_slot_] = context.time();
  for (size_t e = 0; e < expression_parsers_.size(); ++e)
    values_[first_expression_slot_ + e] = parsers_[expression_parsers_[e]]->Eval();
}

double SwitchSupervisor::condition_value(int node) const {
  const Condition& c = conditions_[node];
  switch (c.kind) {
    case Condition::kAnd:
    case Condition::kOr: {
      double value = condition_value(c.children[0]);
      for (size_t i = 1; i < c.children.size(); ++i) {
        const double v = condition_value(c.children[i]);
        value = c.kind == Condition::kAnd ? std::min(value, v) : std::max(value, v);
      }
      return value;
    }
    case Condition::kLess:
    case Condition::kLessEqual:
      return parsers_[c.right]->Eval() - parsers_[c.left]->Eval() - c.margin;
    default:
      return parsers_[c.left]->Eval() - parsers_[c.right]->Eval() - c.margin;
  }
}

bool SwitchSupervisor::condition_holds(int node) const {
  const Condition& c = conditions_[node];
  if (c.kind == Condition::kAnd || c.kind == Condition::kOr) {
    for (int child : c.children) {
      const bool holds = condition_holds(child);
      if (c.kind == Condition::kAnd && !holds) return false;
      if (c.kind == Condition::kOr && holds) return true;
    }
    return c.kind == Condition::kAnd;
  }
  const double value = condition_value(node);
  return c.kind == Condition::kLess || c.kind == Condition::kGreater ? value > 0 : value >= 0;
}

void SwitchSupervisor::calc_outputs(const Context& context) const {
  load_variables(context);
  const int stored = context.modes()[0];
  const int active = stored > 0 ? stored - 1 : initial_mode_;
  context.output(0)[0] = active;
  const int expressions = static_cast<int>(expression_parsers_.size());
  for (int e = 0; e < expressions; ++e) context.output(1 + e)[0] = values_[first_expression_slot_ + e];
  if (!settings_.commands.empty()) {
    const double* command = context.input(command_port_of_mode_[active]);
    double* out = context.output(1 + expressions);
    for (int i = 0; i < settings_.command_width; ++i) out[i] = command[i];
  }
}

void SwitchSupervisor::calc_derivatives(const Context& context) const {
  if (settings_.dwell > 0) context.derivative()[0] = 1.0;
}

void SwitchSupervisor::calc_zero_crossings(const Context& context) const {
  load_variables(context);
  const int stored = context.modes()[0];
  const int active = stored > 0 ? stored - 1 : initial_mode_;
  double* z = context.zero_crossings();
  for (size_t i = 0; i < transitions_.size(); ++i) {
    const Transition& t = transitions_[i];
    if (t.from != active) {
      z[i] = -1.0;  // not watched in this mode
      continue;
    }
    double value = condition_value(t.condition);
    if (settings_.dwell > 0) value = std::min(value, context.state()[0] - settings_.dwell);
    z[i] = value;
  }
}

void SwitchSupervisor::on_zero_crossing(const Context& context, int index, int direction) const {
  // The solver may stop with z exactly 0 (a strict guard then does not hold yet) and will not
  // report that crossing again: a rising crossing takes its transition whatever the strictness.
  int* mode = context.modes();
  if (direction > 0 && transitions_[index].from == mode[0] - 1) mode[1] = index + 1;
}

void SwitchSupervisor::update_modes(const Context& context) const {
  int* mode = context.modes();
  const int risen = mode[1] - 1;  // -1 for none
  mode[1] = 0;
  const bool timed = settings_.dwell > 0;
  if (mode[0] == 0) {  // the run starts
    mode[0] = initial_mode_ + 1;
    if (timed) context.reset_state()[0] = 0.0;
  }
  load_variables(context);
  // The dwell time is reached by root finding, to solver tolerance.
  const double dwell_tolerance = 1e-9 * std::max(1.0, settings_.dwell);
  for (size_t step = 0; step < settings_.modes.size(); ++step) {
    if (timed && context.state()[0] < settings_.dwell - dwell_tolerance) return;
    bool moved = false;
    for (size_t i = 0; i < transitions_.size(); ++i) {
      const Transition& t = transitions_[i];
      const bool crossed = step == 0 && static_cast<int>(i) == risen;
      if (t.from != mode[0] - 1 || !(crossed || condition_holds(t.condition))) continue;
      mode[0] = t.to + 1;
      if (timed) context.reset_state()[0] = 0.0;
      moved = true;
      break;
    }
    if (!moved || timed) return;
  }
}

void register_switch_supervisor(BlockRegistry& registry) {
  registry.add(
      {"switch_supervisor", "control",
       "Mode machine with expression guards located by zero crossings; selects the active mode's command.",
       {{"<inputs>", "named elements", "measurements used by expressions and guards"},
        {"<command ports>", "command_width", "one command per distinct port named in 'commands'"}},
       {{"mode", "1", "active mode index (0-based, order of 'modes')"},
        {"<expression names>", "1", "each named expression"},
        {"out", "command_width", "the active mode's command (only with 'commands')"}},
       {{"inputs", "mapping port: [element names] | 1", "", "measurement inputs"},
        {"parameters", "mapping name: number", "", "named constants for expressions"},
        {"threshold", "number", "", "the variable 'threshold' (reported by rigflow analyze)"},
        {"coefficients", "vector", "", "typed coefficients c1..cn"},
        {"coefficients_from", "string", "", "lqr block whose closed loop gives the peak coefficients"},
        {"coefficients_row", "integer", "1", "0-based state row of the peak coefficients"},
        {"coefficients_name", "string", "c", "prefix of the coefficient variables"},
        {"operating_point_from", "string", "", "lqr block whose x0 becomes x0_1..x0_n"},
        {"expressions", "mapping name: expression", "", "named outputs, evaluated in order"},
        {"modes", "list of names", "", "the modes"},
        {"initial_mode", "string", "first mode", "mode at the start"},
        {"transitions", "list of {from, to, guard, hysteresis}", "", "tried in order"},
        {"commands", "mapping mode: port", "", "which command input each mode passes on"},
        {"command_width", "integer", "1", "width of each command input"},
        {"dwell", "number (s)", "0", "minimum time in a mode before leaving it"}},
       "guard a < b -> z = b - a; and -> min, or -> max; see blocks/control/switch_supervisor.h"},
      [](const BlockParameters& p) {
        SupervisorSettings s;
        auto mapping = [&](const std::string& key) {
          const YAML::Node node = p.raw(key);
          if (node.IsDefined() && !node.IsNull() && !node.IsMap()) p.fail(key, "'" + key + "' must be a mapping");
          return node;
        };
        auto scalar_text = [&](const YAML::Node& node, const std::string& key) {
          if (!node.IsScalar()) p.fail(key, "'" + key + "' entries must be text");
          return node.Scalar();
        };
        const YAML::Node inputs = mapping("inputs");
        if (inputs.IsDefined())
          for (auto it = inputs.begin(); it != inputs.end(); ++it) {
            std::vector<std::string> elements;
            if (it->second.IsSequence()) {
              // A named copy: ranging over `it->second` itself would outlive the iterator's proxy.
              const YAML::Node names = it->second;
              for (const auto& element : names) elements.push_back(scalar_text(element, "inputs"));
            } else if (it->second.IsScalar() && it->second.Scalar() == "1") {
              elements.push_back(it->first.Scalar());
            } else {
              p.fail("inputs", "input '" + it->first.Scalar() + "': give a list of element names, or 1");
            }
            s.inputs.emplace_back(it->first.Scalar(), elements);
          }
        const YAML::Node parameters = mapping("parameters");
        if (parameters.IsDefined())
          for (auto it = parameters.begin(); it != parameters.end(); ++it)
            s.parameters.emplace_back(it->first.Scalar(), read_scalar(it->second, p.scope(), p.file()));
        if (p.has("threshold")) {
          s.has_threshold = true;
          s.threshold = p.number("threshold");
        }
        if (p.has("coefficients")) s.coefficients = p.vector("coefficients");
        s.coefficients_from = p.text("coefficients_from", "");
        s.coefficients_row = p.integer("coefficients_row", 1);
        s.coefficients_name = p.text("coefficients_name", "c");
        s.operating_point_from = p.text("operating_point_from", "");
        const YAML::Node expressions = mapping("expressions");
        if (expressions.IsDefined())
          for (auto it = expressions.begin(); it != expressions.end(); ++it)
            s.expressions.emplace_back(it->first.Scalar(), scalar_text(it->second, "expressions"));
        const YAML::Node modes = p.raw("modes");
        if (!modes.IsSequence()) p.fail("modes", "'modes' must be a list of names");
        for (const auto& mode : modes) s.modes.push_back(scalar_text(mode, "modes"));
        s.initial_mode = p.text("initial_mode", "");
        const YAML::Node transitions = p.raw("transitions");
        if (transitions.IsDefined() && !transitions.IsNull()) {
          if (!transitions.IsSequence()) p.fail("transitions", "'transitions' must be a list");
          for (const auto& t : transitions) {
            if (!t.IsMap() || !t["from"] || !t["to"] || !t["guard"])
              p.fail("transitions", "each transition needs 'from', 'to' and 'guard'");
            SupervisorTransition transition{t["from"].Scalar(), t["to"].Scalar(), t["guard"].Scalar(), 0.0};
            if (t["hysteresis"]) transition.hysteresis = read_scalar(t["hysteresis"], p.scope(), p.file());
            s.transitions.push_back(transition);
          }
        }
        const YAML::Node commands = mapping("commands");
        if (commands.IsDefined())
          for (auto it = commands.begin(); it != commands.end(); ++it)
            s.commands.emplace_back(it->first.Scalar(), scalar_text(it->second, "commands"));
        s.command_width = p.integer("command_width", 1);
        s.dwell = p.number("dwell", 0.0);
        return std::make_unique<SwitchSupervisor>(std::move(s));
      });
}

}  // namespace rigflow
