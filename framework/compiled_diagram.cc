#include "framework/compiled_diagram.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "framework/error.h"
#include "framework/hot.h"

namespace rigflow {

namespace {

// Block-level evaluation order: b after a when b reads a's output through a feedthrough input.
std::vector<int> block_evaluation_order(const Diagram& d) {
  const int n = d.num_blocks();
  std::vector<std::vector<int>> after(n);
  std::vector<int> pending(n, 0);
  for (int b = 0; b < n; ++b) {
    const Block& block = d.block(b);
    for (size_t i = 0; i < block.inputs().size(); ++i) {
      bool feeds_through = false;
      for (size_t o = 0; o < block.outputs().size(); ++o)
        feeds_through = feeds_through || block.has_direct_feedthrough(static_cast<int>(o), static_cast<int>(i));
      if (!feeds_through) continue;
      after[d.source(b, static_cast<int>(i)).block].push_back(b);
      ++pending[b];
    }
  }
  // Kahn's algorithm; ties broken by declaration order so schedules are reproducible.
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int b = 0; b < n; ++b)
    if (pending[b] == 0) ready.push(b);
  std::vector<int> order;
  while (!ready.empty()) {
    int b = ready.top();
    ready.pop();
    order.push_back(b);
    for (int next : after[b])
      if (--pending[next] == 0) ready.push(next);
  }
  if (static_cast<int>(order.size()) != n) {
    std::string stuck;
    for (int b = 0; b < n; ++b)
      if (pending[b] > 0) stuck += (stuck.empty() ? "" : ", ") + d.block(b).name();
    throw UserError({d.file, 0, 0}, "blocks " + stuck +
                                        " cannot be ordered: one of them computes an output that both feeds the loop and "
                                        "depends on it; split that block or insert a unit_delay");
  }
  return order;
}

}  // namespace

CompiledDiagram::CompiledDiagram(Diagram diagram, const CompileOptions& options) : diagram_(std::move(diagram)) {
  // A diagram assembled in C++ (add_block, connect) may not have been validated, and has not
  // been through the design stage that build_diagram runs; compiling needs both.
  if (!diagram_.validated()) diagram_.validate();
  if (!diagram_.designed()) run_design_stage(diagram_);
  const int n = diagram_.num_blocks();
  replaced_.assign(n, 0);
  for (int b : options.replaced_blocks) {
    if (b < 0 || b >= n) throw std::invalid_argument("replaced block index out of range");
    replaced_[b] = 1;
  }
  order_ = block_evaluation_order(diagram_);
  // Signal buffer: every output port gets a contiguous range, in evaluation order.
  std::vector<std::vector<int>> output_offsets(n);
  for (int b : order_) {
    for (const auto& port : diagram_.block(b).outputs()) {
      output_offsets[b].push_back(num_signals_);
      num_signals_ += port.width;
    }
  }
  // Offsets live in one vector; layouts point into it once it stops growing.
  std::vector<std::pair<size_t, size_t>> ranges(n);
  for (int b = 0; b < n; ++b) {
    const Block& block = diagram_.block(b);
    size_t inputs_at = offsets_.size();
    for (size_t i = 0; i < block.inputs().size(); ++i) {
      const SignalSource& s = diagram_.source(b, static_cast<int>(i));
      offsets_.push_back(output_offsets[s.block][s.port] + s.offset);
    }
    size_t outputs_at = offsets_.size();
    offsets_.insert(offsets_.end(), output_offsets[b].begin(), output_offsets[b].end());
    ranges[b] = {inputs_at, outputs_at};
  }
  // Which outputs feed some block's input (the others are only logged, or unused).
  std::vector<size_t> wired_at(n);
  for (int b = 0; b < n; ++b) {
    wired_at[b] = output_wired_.size();
    output_wired_.resize(output_wired_.size() + diagram_.block(b).outputs().size(), 0);
  }
  for (int b = 0; b < n; ++b)
    for (size_t i = 0; i < diagram_.block(b).inputs().size(); ++i) {
      const SignalSource& s = diagram_.source(b, static_cast<int>(i));
      output_wired_[wired_at[s.block] + static_cast<size_t>(s.port)] = 1;
    }
  // Parameters: one contiguous buffer, block by block.
  std::vector<size_t> parameters_at(n);
  for (int b = 0; b < n; ++b) {
    parameters_at[b] = parameter_offsets_.size();
    for (const Eigen::VectorXd& value : diagram_.parameter_values(b)) {
      parameter_offsets_.push_back(num_parameters_);
      num_parameters_ += static_cast<int>(value.size());
    }
  }
  layouts_.resize(n);
  rate_of_block_.assign(n, -1);
  for (int b = 0; b < n; ++b) {
    const Block& block = diagram_.block(b);
    BlockLayout& layout = layouts_[b];
    layout.input_offsets = offsets_.data() + ranges[b].first;
    layout.output_offsets = offsets_.data() + ranges[b].second;
    layout.output_wired = output_wired_.data() + wired_at[b];
    layout.parameter_offsets = parameter_offsets_.data() + parameters_at[b];
    layout.block_index = b;
    layout.state_offset = num_states_;
    layout.discrete_state_offset = num_discrete_states_;
    layout.mode_offset = num_modes_;
    layout.zero_crossing_offset = num_zero_crossings_;
    num_states_ += block.num_states();
    num_discrete_states_ += block.num_discrete_states();
    num_modes_ += block.num_modes();
    for (int z = 0; z < block.num_zero_crossings(); ++z) zero_crossing_owner_.push_back({b, z});
    num_zero_crossings_ += block.num_zero_crossings();
    // A replaced block keeps its layout (the IO writes its outputs there) but joins no schedule:
    // its zero crossings stay 0 and never fire, its derivatives 0 (frozen states).
    if (replaced_[b]) continue;
    if (block.num_states() > 0) blocks_with_states_.push_back(b);
    if (block.num_zero_crossings() > 0) blocks_with_zero_crossings_.push_back(b);
    if (block.num_modes() > 0 || block.num_zero_crossings() > 0) blocks_with_modes_.push_back(b);
    if (block.sample_period() > 0) {
      int rate = -1;
      for (size_t r = 0; r < sample_times_.size(); ++r)
        if (sample_times_[r].period == block.sample_period() && sample_times_[r].offset == block.sample_offset())
          rate = static_cast<int>(r);
      if (rate < 0) {
        rate = static_cast<int>(sample_times_.size());
        sample_times_.push_back({block.sample_period(), block.sample_offset()});
      }
      rate_of_block_[b] = rate;
      discrete_blocks_.push_back(b);
    }
  }
  for (size_t position = 0; position < order_.size(); ++position) {
    const int b = order_[position];
    if (replaced_[b]) continue;
    if (rate_of_block_[b] < 0) continuous_order_.push_back(b);
    hit_schedule_.push_back({&diagram_.block(b), &layouts_[b], rate_of_block_[b], static_cast<int>(position)});
  }
  // layouts_ no longer changes size, so pointers into it stay valid.
  for (int b : continuous_order_) continuous_schedule_.push_back({&diagram_.block(b), &layouts_[b]});
  for (int b : blocks_with_states_) state_schedule_.push_back({&diagram_.block(b), &layouts_[b]});
  for (int b : blocks_with_zero_crossings_) crossing_owner_schedule_.push_back({&diagram_.block(b), &layouts_[b]});
  // The blocks whose outputs the zero-crossing functions read at the same instant, in evaluation
  // order. A zero-crossing function reads its block's inputs, state and modes, never its own
  // outputs (Block::calc_zero_crossings), so a block with crossings is evaluated only when it
  // feeds another one's. Every input of a block with crossings is followed; an upstream block
  // only through inputs that feed one of its outputs directly (a plant's outputs come from its
  // state, so the controller that drives it is not evaluated at every root-function call: a
  // fifth of rigflow's own instructions in bench/tlip_bench.cc).
  std::vector<char> evaluated(n, 0), followed(n, 0), has_crossing(n, 0);
  for (int b : blocks_with_zero_crossings_) has_crossing[b] = 1;
  std::vector<int> stack(blocks_with_zero_crossings_.begin(), blocks_with_zero_crossings_.end());
  const auto follow = [&](int b) {
    const Block& block = diagram_.block(b);
    for (size_t i = 0; i < block.inputs().size(); ++i) {
      bool needed = has_crossing[b] != 0;
      for (size_t o = 0; o < block.outputs().size() && !needed; ++o)
        needed = block.has_direct_feedthrough(static_cast<int>(o), static_cast<int>(i));
      if (!needed) continue;
      const int source = diagram_.source(b, static_cast<int>(i)).block;
      evaluated[source] = 1;
      stack.push_back(source);
    }
  };
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    if (followed[b]) continue;
    followed[b] = 1;
    follow(b);
  }
  for (int b : continuous_order_)
    if (evaluated[b]) zero_crossing_schedule_.push_back({&diagram_.block(b), &layouts_[b]});
  for (int b : order_)
    if (!replaced_[b] && diagram_.block(b).observes_steps()) {
      step_observer_schedule_.push_back({&diagram_.block(b), &layouts_[b]});
      longest_step_ = std::min(longest_step_, diagram_.block(b).longest_step());
    }
}

std::vector<std::string> CompiledDiagram::state_labels() const {
  std::vector<std::string> labels;
  for (int b : blocks_with_states_)
    for (const auto& name : diagram_.block(b).state_names()) labels.push_back(diagram_.block(b).name() + "." + name);
  return labels;
}

Workspace CompiledDiagram::make_workspace() const {
  Workspace ws;
  ws.signals = Eigen::VectorXd::Zero(num_signals_);
  ws.states = Eigen::VectorXd::Zero(num_states_);
  ws.derivatives = Eigen::VectorXd::Zero(num_states_);
  ws.discrete_states = Eigen::VectorXd::Zero(num_discrete_states_);
  ws.modes = Eigen::VectorXi::Zero(num_modes_);
  ws.zero_crossings = Eigen::VectorXd::Zero(num_zero_crossings_);
  ws.previous_modes = Eigen::VectorXi::Zero(num_modes_);
  ws.parameters = Eigen::VectorXd::Zero(num_parameters_);
  ws.initial_states = Eigen::VectorXd::Zero(num_states_);
  for (int b = 0; b < diagram_.num_blocks(); ++b) {
    ws.initial_states.segment(layouts_[b].state_offset, diagram_.block(b).num_states()) = diagram_.initial_state(b);
    ws.scratch.push_back(diagram_.block(b).make_scratch(diagram_.parameter_values(b)));
    ws.scratch_pointers.push_back(ws.scratch.back().get());
  }
  ws.frame = {0.0, ws.signals.data(), ws.states.data(), ws.derivatives.data(), ws.discrete_states.data(),
              ws.modes.data(), ws.zero_crossings.data(), ws.parameters.data(), ws.scratch_pointers.data()};
  reset(ws);
  return ws;
}

void CompiledDiagram::reset(Workspace& ws) const {
  ws.signals.setZero();
  ws.modes.setZero();
  ws.states = ws.initial_states;  // same size: a copy, no allocation
  ws.derivatives.setZero();  // a replaced block's stay 0: nothing computes them
  for (int b = 0; b < diagram_.num_blocks(); ++b) {
    const Block& block = diagram_.block(b);
    ws.discrete_states.segment(layouts_[b].discrete_state_offset, block.num_discrete_states()) =
        block.initial_discrete_state();
    const auto& values = diagram_.parameter_values(b);
    for (size_t p = 0; p < values.size(); ++p)
      ws.parameters.segment(layouts_[b].parameter_offsets[p], values[p].size()) = values[p];
    if (ws.scratch[b]) ws.scratch[b]->reset();
  }
}

// The solver's callbacks run these thousands of times a second (framework/hot.h).
RIGFLOW_HOT void CompiledDiagram::calc_outputs(Workspace& ws, double t) const {
  ws.frame.time = t;
  for (const Scheduled& s : continuous_schedule_) s.block->calc_outputs(Context(&ws.frame, s.layout));
}

RIGFLOW_HOT void CompiledDiagram::calc_derivatives(Workspace& ws, double t) const {
  calc_outputs(ws, t);
  for (const Scheduled& s : state_schedule_) s.block->calc_derivatives(Context(&ws.frame, s.layout));
}

RIGFLOW_HOT void CompiledDiagram::calc_outputs_for_zero_crossings(Workspace& ws, double t) const {
  ws.frame.time = t;
  for (const Scheduled& s : zero_crossing_schedule_) s.block->calc_outputs(Context(&ws.frame, s.layout));
}

RIGFLOW_HOT void CompiledDiagram::calc_zero_crossings(Workspace& ws, double t) const {
  ws.frame.time = t;
  for (const Scheduled& s : crossing_owner_schedule_) s.block->calc_zero_crossings(Context(&ws.frame, s.layout));
}

void CompiledDiagram::update_discrete_states(Workspace& ws, const unsigned char* hits) const {
  for (int b : discrete_blocks_)
    if (hits[rate_of_block_[b]]) diagram_.block(b).update_discrete_state(context(ws, b));
}

bool CompiledDiagram::settle_modes(Workspace& ws, double t) const {
  bool any_change = false;
  // A mode change alters outputs, which can change other blocks' modes: iterate to a fixed point.
  for (int pass = 0; pass <= num_modes_ + 1; ++pass) {
    calc_outputs(ws, t);
    ws.previous_modes = ws.modes;  // same size: a copy, no allocation
    for (int b : blocks_with_modes_) diagram_.block(b).update_modes(context(ws, b));
    if (ws.previous_modes == ws.modes) {
      calc_outputs(ws, t);
      return any_change;
    }
    any_change = true;
  }
  throw SimulationError("modes do not settle at t = " + std::to_string(t) +
                        ": blocks keep switching each other (chattering)");
}

void CompiledDiagram::accept_step(Workspace& ws, double t) const {
  ws.frame.time = t;
  for (const Scheduled& s : step_observer_schedule_) s.block->on_step_accepted(Context(&ws.frame, s.layout));
}

void CompiledDiagram::on_zero_crossing(Workspace& ws, int index, int direction) const {
  auto [b, local] = zero_crossing_owner_[index];
  diagram_.block(b).on_zero_crossing(context(ws, b), local, direction);
}

}  // namespace rigflow
