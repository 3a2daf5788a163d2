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
//        the design stage by control::peak_coefficients from that block's StateFeedbackDesign.
//        Variables c1..cn (prefix `coefficients_name`).
//     operating_point_from: LQR_BLOCK — variables x0_1..x0_n = that block's operating point.
//     expressions: {name: muParser expression} evaluated in order; each may use the inputs'
//        elements, t, parameters, threshold, coefficients, x0_j and earlier expressions.
//     modes: [names]; initial_mode: name (default the first)
//     transitions: [{from, to, guard, hysteresis (default 0)}], tried in order
//     commands: {mode: input port name}; command_width (default 1)
//     dwell: minimum time in a mode before any transition out of it (default 0)
//
//   Guards (blocks/control/guard_program.h) are comparisons of muParser expressions combined
//   with `and`, `or` and parentheses. For exact location by the solver each guard becomes a
//   continuous function z that is positive where the guard holds (margin = hysteresis)
//   (with a dwell time, also min with time_in_mode - dwell). Each transition leaving the active
//   mode is one zero crossing; the solver stops where z changes sign and the guard is then
//   decided with the comparisons' own strictness, except that a crossing the solver reports
//   rising (it may stop with z exactly 0) takes its transition. A dwell time adds one continuous state,
//   time_in_mode, reset to 0 on every transition.
//
//   Evaluation allocates nothing. The expression variables and parsers are per-run scratch in
//   the workspace (make_scratch), so one compiled diagram may run on several threads at once.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocks/control/guard_program.h"
#include "framework/design.h"
#include "framework/registry.h"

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

  // coefficients_from and operating_point_from name blocks with a StateFeedbackDesign.
  std::vector<DesignDependency> design_dependencies() const override;
  // Always a SwitchingDesign (typed or computed coefficients, threshold), for `rigflow analyze`.
  bool has_design() const override { return true; }
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;
  std::unique_ptr<BlockScratch> make_scratch(const std::vector<Eigen::VectorXd>& parameters) const override;

 private:
  struct Transition {
    int from, to;
  };
  class Scratch;

  // The program and its evaluator for the given coefficients and operating point; throws
  // std::invalid_argument for a bad expression or guard.
  std::unique_ptr<Scratch> build(const Eigen::VectorXd& coefficients, const Eigen::VectorXd& operating_point) const;
  void load_variables(const Context& context, Scratch& scratch) const;
  int mode_index(const std::string& name, const std::string& where) const;

  SupervisorSettings settings_;
  int initial_mode_ = 0;
  int first_command_port_ = 0;
  std::vector<int> command_port_of_mode_;
  std::vector<Transition> transitions_;
  int coefficients_ = -1, operating_point_ = -1;  // parameter indices, set by the design
};

void register_switch_supervisor(BlockRegistry& registry);

}  // namespace rigflow
