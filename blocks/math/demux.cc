#include "blocks/math/demux.h"

#include <stdexcept>

#include "blocks/math/mux.h"

namespace rigflow {

Demux::Demux(const std::vector<int>& widths) {
  if (widths.empty()) throw std::invalid_argument("a demux needs at least one output");
  int total = 0;
  for (int width : widths) {
    if (width < 1) throw std::invalid_argument("output widths must be at least 1");
    total += width;
  }
  declare_input("in", total);
  for (size_t i = 0; i < widths.size(); ++i) declare_output("out" + std::to_string(i), widths[i], Feedthrough::kAll);
}

void Demux::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  for (size_t i = 0; i < outputs().size(); ++i) {
    double* out = context.output(static_cast<int>(i));
    const int width = outputs()[i].width;
    for (int k = 0; k < width; ++k) out[k] = *in++;
  }
}

std::optional<BlockJacobianPattern> Demux::jacobian_pattern() const {
  BlockJacobianPattern pattern;
  int elements = 0;
  for (const PortDeclaration& port : inputs()) elements += port.width;
  add_diagonal(pattern.output_input, elements);
  return pattern;
}

void Demux::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  int elements = 0;
  for (const PortDeclaration& port : inputs()) elements += port.width;
  for (int e = 0; e < elements; ++e) values.output_input[e] = 1.0;
}

void register_demux(BlockRegistry& registry) {
  registry.add({"demux", "math", "Splits one vector into consecutive parts.",
                {{"in", "sum of the output widths", "the vector"}},
                {{"out0, out1, ...", "from widths (1 each with outputs: N)", "the parts"}},
                {{"widths", "vector of integers", "", "width of each output (instead of outputs)", "1"},
                 {"outputs", "integer", "2", "number of scalar outputs (instead of widths)", "1"}},
                "[out0; out1; ...] = in", UnitFlow::kSplit},
               [](const BlockParameters& p) { return std::make_unique<Demux>(read_port_widths(p, "outputs")); });
}

}  // namespace rigflow
