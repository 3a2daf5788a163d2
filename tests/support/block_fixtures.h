// Every registered block type with parameters it builds from, and a small diagram around one
// (its inputs fed by sine waves): the allocation test and the Jacobian-pattern check run over
// all of them. A new type that cannot be built from its documented defaults needs an entry in
// fixtures() in block_fixtures.cc.
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow::testing {

// A block type under test: its parameters (YAML flow-mapping contents) and the width given to
// its inherited-width inputs.
struct Fixture {
  std::string label;
  std::string type;
  std::string parameters;
  int inherited_width = 1;
  std::string extra_blocks{};  // YAML lines for blocks the block under test needs (a plant it designs for)
  std::string extra_wires{};
};

// Parameters for the block types that need some (or need exercising beyond their defaults).
const std::vector<Fixture>& fixtures();
// Fixtures for every registered type: the listed ones, then defaults for the others.
std::vector<Fixture> all_fixtures(const BlockRegistry& registry);
// "{type: gain, k: 2}"
std::string block_text(const Fixture& f);
// A diagram holding the block under test, `dut`, with every input fed by a sine wave (spread
// over the input's width by a gain column); `name_prefix` starts the diagram's name.
std::string diagram_text(const Fixture& f, const BlockRegistry& registry, const std::string& name_prefix = "allocation_");

}  // namespace rigflow::testing
