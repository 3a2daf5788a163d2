#include "blocks/sources/constant.h"

namespace rigflow {

Constant::Constant(const Eigen::VectorXd& value) : width_(static_cast<int>(value.size())) {
  value_ = declare_parameter("value", value, /*tunable=*/true);
  if (value.size() == 0) throw std::invalid_argument("'value' must have at least one element");
  declare_output("out", static_cast<int>(value.size()), Feedthrough::kNone);
}

void Constant::calc_outputs(const Context& context) const {
  double* out = context.output(0);
  const double* value = context.parameter(value_);
  for (int i = 0; i < width_; ++i) out[i] = value[i];
}

void register_constant(BlockRegistry& registry) {
  registry.add({"constant", "sources", "A fixed value.", {}, {{"out", "size of value", "the value"}},
                {{"value", "vector", "", "the value (scalar or list)", "inherited"}}, "out = value", UnitFlow::kFromParameter, "value"},
               [](const BlockParameters& p) { return std::make_unique<Constant>(p.vector("value")); });
}

}  // namespace rigflow
