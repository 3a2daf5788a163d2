// Runs one block on its own, with buffers of its own: set inputs and state, read outputs and
// derivatives. Used to linearise and trim a single block and to test blocks in isolation. The
// block computes with its declared parameter values: no design stage runs here.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "framework/block.h"

namespace rigflow {

class BlockEvaluator {
 public:
  // The block's widths must be resolved (call block.resolve_widths first if they are inherited).
  explicit BlockEvaluator(const Block& block);
  BlockEvaluator(const BlockEvaluator&) = delete;
  BlockEvaluator& operator=(const BlockEvaluator&) = delete;

  const Block& block() const { return block_; }
  void set_time(double t) { frame_.time = t; }
  void set_input(int port, const Eigen::VectorXd& value);
  void set_state(const Eigen::VectorXd& x);
  void set_discrete_state(const Eigen::VectorXd& xd);
  Eigen::VectorXd state() const { return states_; }
  Eigen::VectorXd discrete_state() const { return discrete_states_; }
  Eigen::VectorXi modes() const { return modes_; }

  // All inputs stacked in port order, and the same for outputs.
  int total_input_width() const { return total_input_width_; }
  int total_output_width() const { return total_output_width_; }
  void set_inputs(const Eigen::VectorXd& stacked);
  Eigen::VectorXd outputs();  // computes, then returns all outputs stacked

  Eigen::VectorXd output(int port);  // computes outputs, returns one port
  Eigen::VectorXd derivatives();     // computes outputs and derivatives
  Eigen::VectorXd zero_crossings();  // computes outputs and zero crossings
  void update_modes();               // lets the block choose its modes from the current signals
  void update_discrete_state();      // computes outputs, then the next discrete state
  void fire_zero_crossing(int index, int direction);

  Context context() { return Context(&frame_, &layout_); }

 private:
  const Block& block_;
  std::vector<int> offsets_;
  BlockLayout layout_;
  Eigen::VectorXd signals_, states_, derivatives_, discrete_states_, zero_crossings_;
  Eigen::VectorXi modes_;
  // The block's declared parameter values (no design stage runs here) and its scratch.
  std::vector<int> parameter_offsets_;
  Eigen::VectorXd parameters_;
  std::unique_ptr<BlockScratch> scratch_;
  BlockScratch* scratch_pointer_ = nullptr;
  Frame frame_;
  int total_input_width_ = 0, total_output_width_ = 0;
};

}  // namespace rigflow
