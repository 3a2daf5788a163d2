// bumpless_transfer: passes on one of n commands, chosen by its `mode` input (e.g. a
// switch_supervisor's mode), without a jump when the choice changes.
//   inputs: mode (1), the 0-based index of the command to pass on (rounded to an integer);
//           in0 .. in{n-1} (width w each), the candidate commands
//   outputs: out (w) = in_active + d
//   parameters: inputs (n, default 2), width (w, default 1), time_constant (tau, s; 0 = none)
//   equations: d is a continuous state, dd/dt = -d / tau. When `mode` changes at time ts the
//     block resets d(ts) = out(ts-) - in_new(ts), so out(ts+) = out(ts-): the outgoing command
//     is carried over and handed to the incoming one with the time constant tau. With tau = 0
//     the block is a plain selector (d stays 0, the command jumps): for comparison.
//   A mode outside [0, n) stops the simulation with an error naming the block.
#pragma once

#include "framework/registry.h"

namespace rigflow {

class BumplessTransfer : public Block {
 public:
  BumplessTransfer(int inputs, int width, double time_constant);
  std::string type_name() const override { return "bumpless_transfer"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void update_modes(const Context& context) const override;

 private:
  int active(const Context& context) const;  // the stored choice (before the run: the input's)
  int requested(const Context& context) const;

  int inputs_, width_;
  double time_constant_;
};

void register_bumpless_transfer(BlockRegistry& registry);

}  // namespace rigflow
