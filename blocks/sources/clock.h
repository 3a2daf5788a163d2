// clock: the simulation time.
//   outputs: out (1)
//   parameters: none
//   equation: out = t
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Clock : public Block {
 public:
  Clock();
  std::string type_name() const override { return "clock"; }
  void calc_outputs(const Context& context) const override;
};

void register_clock(BlockRegistry& registry);

}  // namespace rigflow
