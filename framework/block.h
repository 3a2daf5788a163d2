// The block API. A block declares, in its constructor, everything about itself: ports and
// widths, which outputs depend directly on which inputs, continuous and discrete state,
// zero-crossing functions and modes, its sample period, and its numeric parameters. Once built
// a block never changes; everything that does (time, states, signals, modes, parameter values,
// per-run scratch) lives in the workspace buffers a Context points into.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/block_jacobian_pattern.h"

namespace rigflow {

class DesignContext;  // framework/design.h
class DesignResult;
struct PictureRequest;  // framework/picture_request.h

// Width of a port that takes the width of whatever feeds it (resolved when the diagram is built).
constexpr int kInheritedWidth = -1;

struct PortDeclaration {
  std::string name;
  int width = 1;
  // For an output carrying a small integer (a supervisor's mode): the name of each value 0, 1, ...
  // Monitors and plots show these instead of the number.
  std::vector<std::string> value_labels;
};

// A numeric parameter kept in the workspace (row-major for a matrix). Its value here is the
// declared default; the design stage may replace it, and a tunable one may change while running.
struct ParameterDeclaration {
  std::string name;  // the YAML key it comes from
  Eigen::VectorXd value;
  bool tunable = false;
};

// Per-run scratch a block needs beyond numbers (e.g. expression parsers bound to a buffer of
// their own). One per workspace, made by Block::make_scratch.
class BlockScratch {
 public:
  virtual ~BlockScratch() = default;
  // Back to the start of a run (CompiledDiagram::reset).
  virtual void reset() {}
};

// A block that designs from other blocks names them with the parameter key that named them.
struct DesignDependency {
  std::string key;   // "plant", "coefficients_from", ...
  std::string name;  // the block name as written
};

// The mutable buffers of one running diagram, shared by all its blocks.
struct Frame {
  double time = 0.0;
  double* signals = nullptr;         // every block output, one contiguous buffer
  double* states = nullptr;          // continuous states
  double* derivatives = nullptr;     // their time derivatives
  double* discrete_states = nullptr;
  int* modes = nullptr;
  double* zero_crossings = nullptr;
  const double* parameters = nullptr;    // every block's parameter values
  BlockScratch* const* scratch = nullptr;  // per block (by index), null where a block has none
  // True while the solver evaluates trial states (right-hand side, zero crossings): then only
  // outputs that feed another block are read, so a block may skip the others (output_needed).
  bool inside_solver = false;
};

// Where one block's data sits inside a Frame, fixed at compile time.
struct BlockLayout {
  const int* input_offsets = nullptr;   // into Frame::signals, one per input port
  const int* output_offsets = nullptr;  // into Frame::signals, one per output port
  int state_offset = 0;
  int discrete_state_offset = 0;
  int mode_offset = 0;
  int zero_crossing_offset = 0;
  const char* output_wired = nullptr;   // one per output port: 1 if it feeds some block's input
  const int* parameter_offsets = nullptr;  // into Frame::parameters, one per declared parameter
  int block_index = 0;                     // into Frame::scratch
};

// What a block sees while it computes: its inputs, outputs and state, nothing else.
// Cheap to construct (two pointers); everything was resolved at compile time.
class Context {
 public:
  Context(Frame* frame, const BlockLayout* layout) : frame_(frame), layout_(layout) {}

  double time() const { return frame_->time; }
  const double* input(int port) const { return frame_->signals + layout_->input_offsets[port]; }
  double* output(int port) const { return frame_->signals + layout_->output_offsets[port]; }
  const double* state() const { return frame_->states + layout_->state_offset; }
  // Writable state, for resets when an event fires (never while integrating).
  double* reset_state() const { return frame_->states + layout_->state_offset; }
  double* derivative() const { return frame_->derivatives + layout_->state_offset; }
  double* discrete_state() const { return frame_->discrete_states + layout_->discrete_state_offset; }
  int* modes() const { return frame_->modes + layout_->mode_offset; }
  double* zero_crossings() const { return frame_->zero_crossings + layout_->zero_crossing_offset; }
  // The current value of declared parameter `index` (row-major), from the workspace.
  const double* parameter(int index) const { return frame_->parameters + layout_->parameter_offsets[index]; }
  // The block's own per-run scratch (the type it made in make_scratch).
  template <class T>
  T& scratch() const {
    return *static_cast<T*>(frame_->scratch[layout_->block_index]);
  }
  // Whether output `port` will be read. False only inside the solver for an output that feeds
  // no block (one that is only logged, or unused): a block may then skip computing it.
  bool output_needed(int port) const {
    return !frame_->inside_solver || !layout_->output_wired || layout_->output_wired[port] != 0;
  }

 private:
  Frame* frame_;
  const BlockLayout* layout_;
};

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // --- evaluation (called by executors; must not allocate) ---

  // Writes every output. A discrete block (sample_period() > 0) is only asked at its sample hits,
  // and its outputs hold in between.
  virtual void calc_outputs(const Context& context) const = 0;
  // Writes the derivatives of the continuous state.
  virtual void calc_derivatives(const Context&) const {}
  // Writes the zero-crossing functions; an event fires where one changes sign. Reads the
  // block's inputs, state, modes and parameters, not its own outputs: the solver's root function
  // evaluates only the blocks that feed zero crossings, so those may be stale here.
  virtual void calc_zero_crossings(const Context&) const {}
  // At a sample hit, after every output at that instant is known: the next discrete state.
  virtual void update_discrete_state(const Context&) const {}
  // Chooses the modes from the current signals and state. Called at the start and after events.
  virtual void update_modes(const Context&) const {}
  // Zero crossing `index` fired with `direction` (+1 rising, -1 falling). May reset the state.
  virtual void on_zero_crossing(const Context&, int /*index*/, int /*direction*/) const {}
  // For a block that declared itself a step observer: called with every output current after
  // each step the solver accepts, and after each event, sample hit and output time (offline),
  // or each tick (real time), in increasing time (an instant may come twice: before and after
  // a jump). A block that keeps its input's history records it here (transport_delay).
  virtual void on_step_accepted(const Context&) const {}

  // --- what the block declared ---

  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  virtual std::string type_name() const = 0;

  const std::vector<PortDeclaration>& inputs() const { return inputs_; }
  const std::vector<PortDeclaration>& outputs() const { return outputs_; }
  int input_index(const std::string& port) const;   // -1 if none
  int output_index(const std::string& port) const;  // -1 if none
  // True if output `output` depends on input `input` at the same instant.
  bool has_direct_feedthrough(int output, int input) const { return feedthrough_[output][input]; }

  int num_states() const { return static_cast<int>(initial_state_.size()); }
  // The declared initial state; a diagram's `initial:` overrides it in the diagram (per run).
  const Eigen::VectorXd& initial_state() const { return initial_state_; }
  int num_discrete_states() const { return static_cast<int>(initial_discrete_state_.size()); }
  const Eigen::VectorXd& initial_discrete_state() const { return initial_discrete_state_; }
  double sample_period() const { return sample_period_; }  // 0 for a continuous block
  double sample_offset() const { return sample_offset_; }
  int num_zero_crossings() const { return num_zero_crossings_; }
  int num_modes() const { return num_modes_; }
  bool observes_steps() const { return observes_steps_; }
  // The longest solver step a step observer allows (infinite unless it declared one).
  double longest_step() const { return longest_step_; }
  const std::vector<std::string>& state_names() const { return state_names_; }

  // --- parameters in the workspace ---
  const std::vector<ParameterDeclaration>& declared_parameters() const { return parameters_; }
  int parameter_index(const std::string& name) const;  // -1 if none

  // --- the design stage (framework/design.h), between build and compile ---
  // The blocks this block's design reads (a plant to linearise, an LQR whose loop it analyses).
  // The design stage runs designs in dependency order and reports a cycle at the block.
  virtual std::vector<DesignDependency> design_dependencies() const { return {}; }
  // Designs from the built diagram: reads its dependencies through `context`, may set its own
  // parameters' values there, and returns what it designed (immutable, read by other blocks and
  // by `rigflow analyze`), or null. Throw std::invalid_argument for a problem the user can fix.
  // Called once per build, and only for blocks with dependencies or has_design().
  virtual std::shared_ptr<const DesignResult> design(DesignContext& context) const;
  // True for a block with a design of its own but no dependencies (an LQR on given A, B).
  virtual bool has_design() const { return false; }

  // Why the block cannot start from continuous state x0 (a plant beyond its hard stops), or
  // empty. The builder checks the state `initial:` gives, or the declared one, and reports the
  // reason at the key; Simulator::set_initial_state (a sweep's runs) checks its own.
  virtual std::string initial_state_problem(const Eigen::VectorXd& /*x0*/) const { return {}; }

  // Which outputs and derivatives depend on which states and inputs (element by element), for
  // the sparse Jacobian of the whole diagram; asked once the widths are resolved. None (the
  // default): dense within the block, every output on every state and on the inputs it feeds
  // through from, every derivative on every state and input. A declaration must hold in every
  // mode and for every value of a tunable parameter; tests/framework/jacobian_check_test.cc
  // checks each block type's against finite differences.
  virtual std::optional<BlockJacobianPattern> jacobian_pattern() const { return std::nullopt; }
  // A block that knows its own Jacobian returns true here and writes, in calc_jacobian, the
  // value of every entry of its jacobian_pattern() (in that order) at the context's point.
  // The sparse solver then assembles the diagram's df/dx from these by the chain rule instead
  // of finite differences, when every block that has entries knows its own. calc_jacobian must
  // not allocate; tests/framework/jacobian_pattern_test.cc checks each against finite differences.
  virtual bool has_analytic_jacobian() const { return false; }
  virtual void calc_jacobian(const Context&, BlockJacobianValues&) const {}

  // The output port whose value is the continuous state itself (width num_states()), or -1.
  // `rigflow rt --twin` puts the model of such a block back on the state the rig measures.
  virtual int state_output_port() const { return -1; }

  // A picture to draw after an offline run (a scope), or null.
  virtual const PictureRequest* picture_request() const { return nullptr; }

  // --- per-run scratch ---
  // Called once per workspace with the final parameter values (after the design stage).
  virtual std::unique_ptr<BlockScratch> make_scratch(const std::vector<Eigen::VectorXd>& /*parameters*/) const {
    return nullptr;
  }

  // Called by the diagram builder once the widths of inherited-width inputs are known.
  // The block then fixes its remaining widths and state sizes. Default: outputs of inherited
  // width take the width of input 0.
  virtual void resolve_widths(const std::vector<int>& input_widths);
  bool widths_resolved() const;

 protected:
  Block() = default;

  int declare_input(const std::string& name, int width = kInheritedWidth);
  // `feedthrough` lists the inputs this output depends on directly; "all inputs" by default.
  enum class Feedthrough { kAll, kNone };
  int declare_output(const std::string& name, int width, Feedthrough feedthrough);
  int declare_output(const std::string& name, int width, const std::vector<int>& feedthrough_inputs);
  void declare_continuous_state(const Eigen::VectorXd& x0, std::vector<std::string> names = {});
  void declare_discrete_state(const Eigen::VectorXd& x0);
  void declare_sample_period(double period, double offset = 0.0);
  void declare_zero_crossings(int count) { num_zero_crossings_ = count; }
  void declare_modes(int count) { num_modes_ = count; }
  // A step observer that reads its input's past `longest_step` seconds back (a delay) limits
  // the solver's steps to that, so that what it reads is recorded before it is needed.
  void declare_step_observer(double longest_step = std::numeric_limits<double>::infinity()) {
    observes_steps_ = true;
    longest_step_ = longest_step;
  }
  void set_input_width(int port, int width) { inputs_[port].width = width; }
  void set_output_width(int port, int width) { outputs_[port].width = width; }
  void label_output_values(int port, std::vector<std::string> labels) { outputs_[port].value_labels = std::move(labels); }
  // A numeric parameter in the workspace (row-major for a matrix). Returns its index for
  // Context::parameter. A tunable one may change while running (docs/monitor.md).
  int declare_parameter(const std::string& name, const Eigen::VectorXd& value, bool tunable = false);
  static Eigen::VectorXd row_major(const Eigen::MatrixXd& m);

 private:
  std::string name_;
  std::vector<PortDeclaration> inputs_;
  std::vector<PortDeclaration> outputs_;
  std::vector<std::vector<bool>> feedthrough_;  // [output][input]
  Eigen::VectorXd initial_state_;
  std::vector<std::string> state_names_;
  Eigen::VectorXd initial_discrete_state_;
  double sample_period_ = 0.0;
  double sample_offset_ = 0.0;
  int num_zero_crossings_ = 0;
  int num_modes_ = 0;
  bool observes_steps_ = false;
  double longest_step_ = std::numeric_limits<double>::infinity();
  std::vector<ParameterDeclaration> parameters_;
};

}  // namespace rigflow
