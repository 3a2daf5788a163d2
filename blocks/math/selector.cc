#include "blocks/math/selector.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Selector::Selector(const std::vector<int>& indices) : indices_(indices) {
  if (indices.empty()) throw std::invalid_argument("'indices' must list at least one element");
  for (int index : indices)
    if (index < 0) throw std::invalid_argument("'indices' are 0-based and must not be negative, got " +
                                               std::to_string(index));
  declare_input("in", kInheritedWidth);
  declare_output("out", static_cast<int>(indices.size()), Feedthrough::kAll);
}

void Selector::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t k = 0; k < indices_.size(); ++k)
    if (indices_[k] >= input_widths[0])
      throw std::invalid_argument("index " + std::to_string(indices_[k]) + " (entry " + std::to_string(k) +
                                  " of 'indices') is out of range: the input has width " +
                                  std::to_string(input_widths[0]));
  Block::resolve_widths(input_widths);
}

void Selector::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  double* out = context.output(0);
  for (size_t k = 0; k < indices_.size(); ++k) out[k] = in[indices_[k]];
}

std::optional<BlockJacobianPattern> Selector::jacobian_pattern() const {
  BlockJacobianPattern pattern;
  for (size_t k = 0; k < indices_.size(); ++k) pattern.output_input.emplace_back(static_cast<int>(k), indices_[k]);
  return pattern;
}

void Selector::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  for (size_t k = 0; k < indices_.size(); ++k) values.output_input[k] = 1.0;
}

void register_selector(BlockRegistry& registry) {
  registry.add({"selector", "math", "Picks elements of the input by 0-based index.",
                {{"in", "inherited", "the vector to pick from"}},
                {{"out", "number of indices", "the picked elements"}},
                {{"indices", "vector of integers", "", "0-based indices into in, in output order", "1"}},
                "out[k] = in[indices[k]]", UnitFlow::kSelect},
               [](const BlockParameters& p) {
                 const Eigen::VectorXd given = p.vector("indices");
                 std::vector<int> indices;
                 for (Eigen::Index k = 0; k < given.size(); ++k) {
                   if (!(given[k] >= 0 && given[k] <= 1e9 && given[k] == std::floor(given[k])))
                     p.fail("indices", "'indices' must be non-negative integers, entry " + std::to_string(k) + " is " +
                                           std::to_string(given[k]));
                   indices.push_back(static_cast<int>(given[k]));
                 }
                 return std::make_unique<Selector>(indices);
               });
}

}  // namespace rigflow
