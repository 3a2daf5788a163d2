// Tunable parameters: the block-level `tunable:` list of a diagram (docs/yaml.md), checked when
// the diagram is built. A live monitor (docs/monitor.md) may change exactly these parameters
// while the diagram runs in real time, within the ranges given here.
#pragma once

#include <string>
#include <vector>

#include "framework/diagram_spec.h"
#include "framework/registry.h"

namespace rigflow {

struct TunableMark {
  int block = -1;       // index in the diagram
  int parameter = -1;   // index into the block's parameters() (a tunable one)
  std::string label;    // "block.parameter"
  int size = 1;         // elements
  std::vector<double> min, max, initial;  // per element
  SourceLocation where;  // the entry in `tunable:`
};

// Reads the `tunable:` entry of block `spec` (block `index` of `diagram`, already designed).
// Entries: a parameter name, or `{name: [min, max]}` (SI units or expressions; the range applies
// to every element). Without a range an element of value v may move within [min(0, 2v),
// max(0, 2v)] ([-1, 1] for v = 0). Throws UserError at the entry for an unknown or non-numeric
// parameter, one the block cannot change while running, or a bad range.
class Diagram;
std::vector<TunableMark> read_tunables(const BlockSpec& spec, const BlockDoc& doc, const Diagram& diagram, int index);

}  // namespace rigflow
