#include "blocks/control/switch_supervisor.h"

#include <algorithm>
#include <stdexcept>

#include "framework/control/peak_response.h"

namespace rigflow {

// The per-run half: the guard program for this run's coefficient count, and its evaluator.
class SwitchSupervisor::Scratch : public BlockScratch {
 public:
  GuardProgram program;
  std::vector<int> input_slot;  // first slot of each measurement port
  int time_slot = -1, first_expression_slot = -1;
  std::vector<int> expressions;  // program expression index of each named expression
  std::vector<int> guards;       // program condition index of each transition's guard
  std::unique_ptr<GuardEvaluator> evaluator;  // made last: it binds to the finished program
};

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
  label_output_values(0, s.modes);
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
    transitions_.push_back({mode_index(t.from, "transitions"), mode_index(t.to, "transitions")});
    if (!(t.hysteresis >= 0)) throw std::invalid_argument("'hysteresis' must not be negative");
  }
  coefficients_ = declare_parameter("coefficients", s.coefficients);
  operating_point_ = declare_parameter("operating_point", Eigen::VectorXd());
  // Bad expressions are reported now; with coefficients or an operating point from another
  // block, once those are designed.
  if (s.coefficients_from.empty() && s.operating_point_from.empty()) build(s.coefficients, Eigen::VectorXd());
}

SwitchSupervisor::~SwitchSupervisor() = default;

int SwitchSupervisor::mode_index(const std::string& name, const std::string& where) const {
  const auto& modes = settings_.modes;
  auto it = std::find(modes.begin(), modes.end(), name);
  if (it == modes.end()) throw std::invalid_argument("'" + where + "': no mode named '" + name + "'");
  return static_cast<int>(it - modes.begin());
}

std::vector<DesignDependency> SwitchSupervisor::design_dependencies() const {
  std::vector<DesignDependency> dependencies;
  if (!settings_.coefficients_from.empty()) dependencies.push_back({"coefficients_from", settings_.coefficients_from});
  if (!settings_.operating_point_from.empty())
    dependencies.push_back({"operating_point_from", settings_.operating_point_from});
  return dependencies;
}

std::shared_ptr<const DesignResult> SwitchSupervisor::design(DesignContext& context) const {
  const SupervisorSettings& s = settings_;
  auto result = std::make_shared<SwitchingDesign>();
  result->coefficients = s.coefficients;
  result->has_threshold = s.has_threshold;
  result->threshold = s.threshold;
  int dependency = 0;
  if (!s.coefficients_from.empty()) {
    const auto& lqr = context.dependency_design_as<StateFeedbackDesign>(dependency++, "an lqr block");
    if (!lqr.has_model())
      throw std::invalid_argument("'coefficients_from': block '" + s.coefficients_from +
                                  "' has no linear model (a fixed gain): there is no closed loop to analyse");
    if (lqr.is_discrete())
      throw std::invalid_argument("'coefficients_from': block '" + s.coefficients_from +
                                  "' is a discrete design; the peak coefficients are for a continuous closed loop");
    const Eigen::MatrixXd closed_loop = lqr.A - lqr.B * lqr.K;
    if (s.coefficients_row >= closed_loop.rows())
      throw std::invalid_argument("'coefficients_row' must be below " + std::to_string(closed_loop.rows()));
    const control::PeakCoefficients peaks = control::peak_coefficients(closed_loop, s.coefficients_row);
    result->coefficients = peaks.coefficients;
    result->times = peaks.times;
    context.set_parameter(coefficients_, peaks.coefficients);
  }
  if (!s.operating_point_from.empty())
    context.set_parameter(operating_point_,
                          context.dependency_design_as<StateFeedbackDesign>(dependency, "an lqr block").x0);
  // Expressions that use designed values are checked now (the others were, when built).
  if (!s.coefficients_from.empty() || !s.operating_point_from.empty())
    build(context.parameter(coefficients_), context.parameter(operating_point_));
  return result;
}

std::unique_ptr<BlockScratch> SwitchSupervisor::make_scratch(const std::vector<Eigen::VectorXd>& parameters) const {
  return build(parameters[coefficients_], parameters[operating_point_]);
}

std::unique_ptr<SwitchSupervisor::Scratch> SwitchSupervisor::build(const Eigen::VectorXd& coefficients,
                                                                   const Eigen::VectorXd& operating_point) const {
  const SupervisorSettings& s = settings_;
  auto scratch = std::make_unique<Scratch>();
  GuardProgram& program = scratch->program;
  // Slots: measurements, t, constants, then the named expressions (each may use earlier ones).
  for (const auto& [port, elements] : s.inputs) {
    scratch->input_slot.push_back(static_cast<int>(program.variables().size()));
    for (const auto& element : elements) program.add_variable(element);
  }
  scratch->time_slot = program.add_variable("t");
  std::vector<std::pair<int, double>> constants;
  for (const auto& [name, value] : s.parameters) constants.emplace_back(program.add_variable(name), value);
  if (s.has_threshold) constants.emplace_back(program.add_variable("threshold"), s.threshold);
  for (Eigen::Index j = 0; j < coefficients.size(); ++j)
    constants.emplace_back(program.add_variable(s.coefficients_name + std::to_string(j + 1)), coefficients[j]);
  for (Eigen::Index j = 0; j < operating_point.size(); ++j)
    constants.emplace_back(program.add_variable("x0_" + std::to_string(j + 1)), operating_point[j]);
  scratch->first_expression_slot = static_cast<int>(program.variables().size());
  for (const auto& [name, text] : s.expressions) program.add_variable(name);
  for (const auto& [name, text] : s.expressions)
    scratch->expressions.push_back(program.add_expression(text, "expression '" + name + "'"));
  for (const auto& t : s.transitions) {
    try {
      scratch->guards.push_back(program.add_condition(t.guard, t.hysteresis, "guard '" + t.guard + "'"));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("guard '" + t.guard + "': " + e.what());
    }
  }
  scratch->evaluator = std::make_unique<GuardEvaluator>(program);
  for (const auto& [slot, value] : constants) scratch->evaluator->values()[slot] = value;
  return scratch;
}

void SwitchSupervisor::load_variables(const Context& context, Scratch& scratch) const {
  double* values = scratch.evaluator->values();
  for (size_t port = 0; port < scratch.input_slot.size(); ++port) {
    const double* in = context.input(static_cast<int>(port));
    const int width = inputs()[port].width;
    for (int i = 0; i < width; ++i) values[scratch.input_slot[port] + i] = in[i];
  }
  values[scratch.time_slot] = context.time();
  for (size_t e = 0; e < scratch.expressions.size(); ++e)
    values[scratch.first_expression_slot + e] = scratch.evaluator->expression(scratch.expressions[e]);
}

void SwitchSupervisor::calc_outputs(const Context& context) const {
  Scratch& scratch = context.scratch<Scratch>();
  load_variables(context, scratch);
  const int stored = context.modes()[0];
  const int active = stored > 0 ? stored - 1 : initial_mode_;
  context.output(0)[0] = active;
  const int expressions = static_cast<int>(scratch.expressions.size());
  const double* values = scratch.evaluator->values();
  for (int e = 0; e < expressions; ++e) context.output(1 + e)[0] = values[scratch.first_expression_slot + e];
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
  Scratch& scratch = context.scratch<Scratch>();
  load_variables(context, scratch);
  const int stored = context.modes()[0];
  const int active = stored > 0 ? stored - 1 : initial_mode_;
  double* z = context.zero_crossings();
  for (size_t i = 0; i < transitions_.size(); ++i) {
    if (transitions_[i].from != active) {
      z[i] = -1.0;  // not watched in this mode
      continue;
    }
    double value = scratch.evaluator->condition_value(scratch.guards[i]);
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
  Scratch& scratch = context.scratch<Scratch>();
  int* mode = context.modes();
  const int risen = mode[1] - 1;  // -1 for none
  mode[1] = 0;
  const bool timed = settings_.dwell > 0;
  if (mode[0] == 0) {  // the run starts
    mode[0] = initial_mode_ + 1;
    if (timed) context.reset_state()[0] = 0.0;
  }
  load_variables(context, scratch);
  // The dwell time is reached by root finding, to solver tolerance.
  const double dwell_tolerance = 1e-9 * std::max(1.0, settings_.dwell);
  for (size_t step = 0; step < settings_.modes.size(); ++step) {
    if (timed && context.state()[0] < settings_.dwell - dwell_tolerance) return;
    bool moved = false;
    for (size_t i = 0; i < transitions_.size(); ++i) {
      const Transition& t = transitions_[i];
      const bool crossed = step == 0 && static_cast<int>(i) == risen;
      if (t.from != mode[0] - 1 || !(crossed || scratch.evaluator->condition_holds(scratch.guards[i]))) continue;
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
       {{"inputs", "mapping port: [element names] | 1", "", "measurement inputs", "none"},
        {"parameters", "mapping name: number", "", "named constants for expressions", "any"},
        {"threshold", "number", "", "the variable 'threshold' (reported by rigflow analyze)", "any"},
        {"coefficients", "vector", "", "typed coefficients c1..cn", "any"},
        {"coefficients_from", "string", "", "lqr block whose closed loop gives the peak coefficients", "none"},
        {"coefficients_row", "integer", "1", "0-based state row of the peak coefficients", "1"},
        {"coefficients_name", "string", "c", "prefix of the coefficient variables", "none"},
        {"operating_point_from", "string", "", "lqr block whose x0 becomes x0_1..x0_n", "none"},
        {"expressions", "mapping name: expression", "", "named outputs, evaluated in order", "none"},
        {"modes", "list of names", "", "the modes", "none"},
        {"initial_mode", "string", "first mode", "mode at the start", "none"},
        {"transitions", "list of {from, to, guard, hysteresis}", "", "tried in order", "any"},
        {"commands", "mapping mode: port", "", "which command input each mode passes on", "none"},
        {"command_width", "integer", "1", "width of each command input", "1"},
        {"dwell", "number (s)", "0", "minimum time in a mode before leaving it", "s"}},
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
