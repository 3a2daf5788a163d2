#include "blocks/math/mux.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Mux::Mux(const std::vector<int>& widths) {
  if (widths.empty()) throw std::invalid_argument("a mux needs at least one input");
  int total = 0;
  for (size_t i = 0; i < widths.size(); ++i) {
    if (widths[i] < 1) throw std::invalid_argument("input widths must be at least 1");
    declare_input("in" + std::to_string(i), widths[i]);
    total += widths[i];
  }
  declare_output("out", total, Feedthrough::kAll);
}

void Mux::calc_outputs(const Context& context) const {
  double* out = context.output(0);
  const int ports = static_cast<int>(inputs().size());
  if (ports == outputs()[0].width) {  // every input a scalar (`inputs: N`): one copy each
    for (int i = 0; i < ports; ++i) out[i] = context.input(i)[0];
    return;
  }
  for (size_t i = 0; i < inputs().size(); ++i) {
    const double* in = context.input(static_cast<int>(i));
    const int width = inputs()[i].width;
    for (int k = 0; k < width; ++k) *out++ = in[k];
  }
}

std::vector<int> read_port_widths(const BlockParameters& p, const std::string& count_key) {
  if (p.has("widths") && p.has(count_key)) p.fail(count_key, "give either 'widths' or '" + count_key + "', not both");
  std::vector<int> widths;
  if (p.has("widths")) {
    const Eigen::VectorXd given = p.vector("widths");
    for (Eigen::Index i = 0; i < given.size(); ++i) {
      if (!(given[i] >= 1 && given[i] <= 1e6 && given[i] == std::floor(given[i])))
        p.fail("widths", "'widths' must be positive integers, element " + std::to_string(i) + " is " +
                             std::to_string(given[i]));
      widths.push_back(static_cast<int>(given[i]));
    }
    return widths;
  }
  const int count = p.integer(count_key, 2);
  if (count < 1) p.fail(count_key, "'" + count_key + "' must be at least 1");
  return std::vector<int>(static_cast<size_t>(count), 1);
}

std::optional<BlockJacobianPattern> Mux::jacobian_pattern() const {
  BlockJacobianPattern pattern;
  int elements = 0;
  for (const PortDeclaration& port : inputs()) elements += port.width;
  add_diagonal(pattern.output_input, elements);
  return pattern;
}

void Mux::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  int elements = 0;
  for (const PortDeclaration& port : inputs()) elements += port.width;
  for (int e = 0; e < elements; ++e) values.output_input[e] = 1.0;
}

void register_mux(BlockRegistry& registry) {
  registry.add({"mux", "math", "Stacks several inputs into one vector.",
                {{"in0, in1, ...", "from widths (1 each with inputs: N)", "the parts"}},
                {{"out", "sum of the input widths", "the stacked vector"}},
                {{"widths", "vector of integers", "", "width of each input (instead of inputs)", "1"},
                 {"inputs", "integer", "2", "number of scalar inputs (instead of widths)", "1"}},
                "out = [in0; in1; ...]", UnitFlow::kConcatenate},
               [](const BlockParameters& p) { return std::make_unique<Mux>(read_port_widths(p, "inputs")); });
}

}  // namespace rigflow
