// switch_supervisor: a mode machine that chooses which controller's command passes on.
//
//   inputs:  one port per entry of `inputs` (measurements; their elements are named variables),
//            then one port per distinct port name in `commands` (width command_width each)
//   outputs: mode (1) the active mode's index in `modes` (0-based)
//            one port per entry of `expressions`, named like it (1 each)
//            out (command_width), only with `commands`: the command input of the active mode
//   parameters:
//     inputs: {port: [element names]} or {port: 1} (a width-1 port whose variable is its name)
//     parameters: {name: value}; threshold: value (the variable `threshold`)
//     coefficients: [c1, c2, ...] typed, or coefficients_from: LQR_BLOCK (with coefficients_row,
//        0-based, default 1): c_j = max over t >= 0 of |[exp((A - B K) t)]_(row, j)| computed in
//        prepare() by control::peak_coefficients. Variables c1..cn (prefix `coefficients_name`).
//     operating_point_from: LQR_BLOCK — variables x0_1..x0_n = that block's operating point.
//     expressions: {name: muParser expression} evaluated in order; each may use the inputs'
//        elements, t, parameters, threshold, coefficients, x0_j and earlier expressions.
//     modes: [names]; initial_mode: name (default the first)
//     transitions: [{from, to, guard, hysteresis (default 0)}], tried in order
//     commands: {mode: input port name}; command_width (default 1)
//     dwell: minimum time in a mode before any transition out of it (default 0)
//
//   Guards are comparisons `a < b`, `a <= b`, `a > b`, `a >= b` of muParser expressions,
//   combined with `and`, `or` (also && and ||) and parentheses; `and` binds tighter than `or`.
//   For exact location by the solver each guard becomes a continuous function z that is
//   positive where the guard holds:   a < b, a <= b  ->  z = b - a - hysteresis
//                                     a > b, a >= b  ->  z = a - b - hysteresis
//                                     P and Q -> min(zP, zQ);   P or Q -> max(zP, zQ)
//   (with a dwell time, also min with time_in_mode - dwell). Each transition leaving the active
//   mode is one zero crossing; the solver stops where z changes sign and the guard is then
//   decided with the comparisons' own strictness, except that a crossing the solver reports
//   rising (it may stop with z exactly 0) takes its transition. A dwell time adds one continuous state,
//   time_in_mode, reset to 0 on every transition.
//
//   Evaluation allocates nothing; the expression variables live in one buffer owned by the
//   block, so one compiled diagram must not be evaluated from two threads at once.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/registry.h"

namespace mu {
class Parser;
}

namespace rigflow {

struct SupervisorTransition {
  std::string from, to, guard;
  double hysteresis = 0.0;
};

struct SupervisorSettings {
  std::vector<std::pair<std::string, std::vector<std::string>>> inputs;  // port, element names
  std::vector<std::pair<std::string, double>> parameters;
  bool has_threshold = false;
  double threshold = 0.0;
  Eigen::VectorXd coefficients;
  std::string coefficients_name = "c";
  std::string coefficients_from;
  int coefficients_row = 1;
  std::string operating_point_from;
  std::vector<std::pair<std::string, std::string>> expressions;
  std::vector<std::string> modes;
  std::string initial_mode;
  std::vector<SupervisorTransition> transitions;
  std::vector<std::pair<std::string, std::string>> commands;  // mode, input port
  int command_width = 1;
  double dwell = 0.0;
};

class SwitchSupervisor : public Block {
 public:
  explicit SwitchSupervisor(SupervisorSettings settings);
  ~SwitchSupervisor() override;
  std::string type_name() const override { return "switch_supervisor"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void prepare(const Diagram& diagram) override;

  // For `rigflow analyze`: the coefficients (typed or computed), their maximising times (empty
  // if typed) and the threshold.
  const Eigen::VectorXd& coefficients() const { return coefficients_; }
  const Eigen::VectorXd& coefficient_times() const { return coefficient_times_; }
  bool has_threshold() const { return settings_.has_threshold; }
  double threshold() const { return settings_.threshold; }
  const std::vector<std::string>& mode_names() const { return settings_.modes; }

 private:
  struct Condition {
    enum Kind { kAnd, kOr, kLess, kLessEqual, kGreater, kGreaterEqual } kind;
    std::vector<int> children;  // kAnd, kOr
    int left = -1, right = -1;  // parsers, for comparisons
    double margin = 0.0;
  };
  struct Transition {
    int from, to, condition;
  };

  void compile();  // creates the parsers once every variable is known
  int parse_condition(const std::string& text, double margin);
  int add_parser(const std::string& expression);
  void load_variables(const Context& context) const;
  double condition_value(int node) const;
  bool condition_holds(int node) const;
  int mode_index(const std::string& name, const std::string& where) const;

  SupervisorSettings settings_;
  Eigen::VectorXd coefficients_, coefficient_times_, operating_point_;
  int initial_mode_ = 0;
  int first_command_port_ = 0;
  std::vector<int> command_port_of_mode_;
  std::vector<std::pair<std::string, int>> variable_slots_;  // name, index into values_
  std::vector<int> input_slot_;  // first slot of each measurement port
  int time_slot_ = -1, first_expression_slot_ = -1;
  std::vector<std::unique_ptr<mu::Parser>> parsers_;
  std::vector<int> expression_parsers_;
  std::vector<Condition> conditions_;
  std::vector<Transition> transitions_;
  mutable std::vector<double> values_;  // the expression variables, sized once in compile()
  bool compiled_ = false;
};

void register_switch_supervisor(BlockRegistry& registry);

}  // namespace rigflow
