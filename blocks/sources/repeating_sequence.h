// repeating_sequence: a signal through the points (times[i], values[i]), linearly interpolated
// and repeated with the period times[last]. Every breakpoint, and the wrap from the last value
// back to the first, is an event, so the solver never steps across a kink or a jump.
//   outputs: out (1)
//   parameters: times (s, strictly increasing, from 0), values (as many as times)
//   mode: the number of breakpoints passed since t = 0 (blocks/sources/timed_edges.h)
//   zero crossing: t minus the time of the next breakpoint
#pragma once

#include <Eigen/Core>
#include <string>

#include "framework/registry.h"

namespace rigflow {

class RepeatingSequence : public Block {
 public:
  RepeatingSequence(const Eigen::VectorXd& times, const Eigen::VectorXd& values);
  std::string type_name() const override { return "repeating_sequence"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;

  // What is wrong with the points, and under which key ("" if nothing).
  struct Problem {
    std::string key, message;
  };
  static Problem check(const Eigen::VectorXd& times, const Eigen::VectorXd& values);

  // The time of breakpoint `m`: the end of segment m, counted over all periods.
  double edge_time(int m) const { return static_cast<double>(m / segments_) * period_ + times_[m % segments_ + 1]; }

 private:
  Eigen::VectorXd times_, values_;
  int segments_;
  double period_;
};

void register_repeating_sequence(BlockRegistry& registry);

}  // namespace rigflow
