// The compiled form of a diagram: a flat, immutable schedule. Blocks in evaluation order, every
// port's offset into one contiguous signal buffer, one state vector, one zero-crossing vector and
// a table of sample times. A Workspace holds the buffers of one run; evaluating allocates nothing.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/diagram.h"

namespace rigflow {

struct SampleTime {
  double period = 0.0;
  double offset = 0.0;
};

// The buffers of one run of a compiled diagram.
struct Workspace {
  Eigen::VectorXd signals;
  Eigen::VectorXd states;
  Eigen::VectorXd derivatives;
  Eigen::VectorXd discrete_states;
  Eigen::VectorXi modes;
  Eigen::VectorXd zero_crossings;
  Eigen::VectorXi previous_modes;  // scratch for settle_modes, sized once so it never allocates
  // Every block's parameter values (the diagram's, then live changes of tunable ones) and the
  // initial continuous state reset() starts from (the diagram's, or a sweep run's own).
  Eigen::VectorXd parameters;
  Eigen::VectorXd initial_states;
  std::vector<std::unique_ptr<BlockScratch>> scratch;  // per block; null where it has none
  std::vector<BlockScratch*> scratch_pointers;         // what Frame::scratch points at
  Frame frame;  // points into the vectors above
};

// How to compile. The real-time executor on a rig (`rigflow rt`, `rigflow replay`, the rig
// emulator) names the blocks the hardware stands in for: their outputs are written from
// outside (the IO, before each tick's outputs are computed) and never evaluated, their states
// stay frozen at their initial values and their modes never change. Every schedule below
// leaves them out, so the offline fixed-step run and the real-time loop share one evaluation.
struct CompileOptions {
  std::vector<int> replaced_blocks;  // block indices
};

class CompiledDiagram {
 public:
  // Takes the diagram over (its blocks live as long as the compiled form). Throws
  // std::invalid_argument for a replaced block index out of range.
  explicit CompiledDiagram(Diagram diagram, const CompileOptions& options = {});
  CompiledDiagram(const CompiledDiagram&) = delete;
  CompiledDiagram& operator=(const CompiledDiagram&) = delete;

  const Diagram& diagram() const { return diagram_; }
  int num_signals() const { return num_signals_; }
  int num_states() const { return num_states_; }
  int num_discrete_states() const { return num_discrete_states_; }
  int num_zero_crossings() const { return num_zero_crossings_; }
  int num_modes() const { return num_modes_; }
  const std::vector<SampleTime>& sample_times() const { return sample_times_; }
  // Block indices in the order their outputs are computed.
  const std::vector<int>& evaluation_order() const { return order_; }
  const BlockLayout& layout(int block) const { return layouts_[block]; }
  int output_offset(int block, int port) const { return layouts_[block].output_offsets[port]; }
  // Sample-time index of a block, or -1 for a continuous block.
  int rate_of(int block) const { return rate_of_block_[block]; }
  // Whether the compile options named the block as replaced (never evaluated here).
  bool replaced(int block) const { return replaced_[block] != 0; }
  // Which block owns global zero crossing `index`, and its local index there.
  std::pair<int, int> zero_crossing_owner(int index) const { return zero_crossing_owner_[index]; }
  // "block.state_name" for every continuous state.
  std::vector<std::string> state_labels() const;

  int num_parameters() const { return num_parameters_; }
  // Where element `element` of parameter `parameter` of block `block` sits in Workspace::parameters.
  int parameter_offset(int block, int parameter) const { return layouts_[block].parameter_offsets[parameter]; }
  int state_offset(int block) const { return layouts_[block].state_offset; }

  // A fresh workspace with initial states; modes and outputs not yet computed.
  Workspace make_workspace() const;
  // Back to the start of a run: states from ws.initial_states, parameters from the diagram.
  void reset(Workspace& ws) const;

  // --- evaluation; none of these allocate ---
  // Outputs of every continuous block, in order. Discrete outputs hold.
  void calc_outputs(Workspace& ws, double t) const;
  // Outputs of continuous blocks and of discrete blocks whose rate has a hit (hits[rate] != 0).
  void calc_outputs_at_hits(Workspace& ws, double t, const unsigned char* hits) const {
    calc_outputs_at_hits(ws, t, hits, [](int, const auto& evaluate) { evaluate(); });
  }
  // The same, handing each block's evaluation to `around(position, evaluate)`, position being
  // the block's place in evaluation_order(); `around` must call evaluate() once. The real-time
  // executor times every block this way without a schedule of its own.
  template <typename Around>
  void calc_outputs_at_hits(Workspace& ws, double t, const unsigned char* hits, Around&& around) const {
    ws.frame.time = t;
    for (const Ranked& s : hit_schedule_)
      if (s.rate < 0 || hits[s.rate]) around(s.position, [&] { s.block->calc_outputs(Context(&ws.frame, s.layout)); });
  }
  // calc_outputs, then every continuous block's derivatives.
  void calc_derivatives(Workspace& ws, double t) const;
  void calc_zero_crossings(Workspace& ws, double t) const;  // outputs must be current
  // The outputs calc_zero_crossings reads: those of the continuous blocks with zero crossings
  // and of everything upstream of them (the solver's root function needs no others).
  void calc_outputs_for_zero_crossings(Workspace& ws, double t) const;
  void update_discrete_states(Workspace& ws, const unsigned char* hits) const;
  // Lets every moded block choose its modes; repeats until they settle. Returns true if any changed.
  bool settle_modes(Workspace& ws, double t) const;
  void on_zero_crossing(Workspace& ws, int index, int direction) const;
  // Whether some block observes accepted steps (the CVODE run then steps one step at a time).
  bool has_step_observers() const { return !step_observer_schedule_.empty(); }
  // The shortest Block::longest_step of the step observers (infinite if none declared one).
  double longest_step() const { return longest_step_; }
  // Block::on_step_accepted of every step observer; outputs must be current at t.
  void accept_step(Workspace& ws, double t) const;

 private:
  Context context(Workspace& ws, int block) const { return Context(&ws.frame, &layouts_[block]); }

  Diagram diagram_;
  std::vector<int> order_;
  std::vector<int> continuous_order_;  // order_ without discrete blocks
  std::vector<int> blocks_with_states_;
  std::vector<int> blocks_with_zero_crossings_;
  std::vector<int> blocks_with_modes_;
  std::vector<int> discrete_blocks_;
  // The hot loops (every right-hand side) walk these: block and layout side by side, so an
  // evaluation does not go through order -> index -> unique_ptr -> block.
  struct Scheduled {
    const Block* block;
    const BlockLayout* layout;
  };
  std::vector<Scheduled> continuous_schedule_;  // continuous_order_
  std::vector<Scheduled> state_schedule_;       // blocks_with_states_
  std::vector<Scheduled> zero_crossing_schedule_;  // continuous blocks feeding zero crossings
  std::vector<Scheduled> crossing_owner_schedule_;  // blocks_with_zero_crossings_
  std::vector<Scheduled> step_observer_schedule_;  // Block::observes_steps, not replaced
  struct Ranked {
    const Block* block;
    const BlockLayout* layout;
    int rate;      // rate_of_block_
    int position;  // index into order_
  };
  std::vector<Ranked> hit_schedule_;  // order_ without replaced blocks
  std::vector<char> replaced_;        // per block
  std::vector<BlockLayout> layouts_;
  std::vector<int> offsets_;  // storage behind layouts_' pointers
  std::vector<char> output_wired_;  // storage behind BlockLayout::output_wired
  std::vector<int> rate_of_block_;
  std::vector<SampleTime> sample_times_;
  std::vector<std::pair<int, int>> zero_crossing_owner_;
  std::vector<int> parameter_offsets_;  // storage behind BlockLayout::parameter_offsets
  int num_parameters_ = 0;
  double longest_step_ = std::numeric_limits<double>::infinity();
  int num_signals_ = 0, num_states_ = 0, num_discrete_states_ = 0, num_zero_crossings_ = 0, num_modes_ = 0;
};

}  // namespace rigflow
