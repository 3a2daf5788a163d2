#include "blocks/plants/bicycle_linear.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

BicycleLinear::BicycleLinear(const BicycleParameters& parameters, double speed,
                             const Eigen::Vector4d& initial_state) {
  parameters.validate();
  if (!std::isfinite(speed)) throw std::invalid_argument("'speed' must be finite");
  benchmark_state_space(parameters, speed, &a_, &b_);
  declare_input("lean_torque", 1);
  declare_input("steer_torque", 1);
  declare_output("state", 4, Feedthrough::kNone);
  declare_output("lean", 1, Feedthrough::kNone);
  declare_output("steer", 1, Feedthrough::kNone);
  declare_output("lean_rate", 1, Feedthrough::kNone);
  declare_output("steer_rate", 1, Feedthrough::kNone);
  declare_continuous_state(initial_state, {"lean", "steer", "lean_rate", "steer_rate", "rad"});
}

void BicycleLinear::calc_outputs(const Context& context) const {
  const double* x = context.state();
  double* state = context.output(0);
  for (int i = 0; i < 4; ++i) {
    state[i] = x[i];
    context.output(1 + i)[0] = x[i];
  }
}

void BicycleLinear::calc_derivatives(const Context& context) const {
  const Eigen::Map<const Eigen::Vector4d> x(context.state());
  const Eigen::Vector2d u(context.input(0)[0], context.input(1)[0]);
  Eigen::Map<Eigen::Vector4d>(context.derivative()).noalias() = a_ * x + b_ * u;
}

namespace bicycle_linear_cc {  // named: the blocks are compiled in unity batches

// Calls visit(row, column, value) for every nonzero of `m`, row by row.
template <typename Matrix, typename Visit>
void for_each_nonzero(const Matrix& m, Visit&& visit) {
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c)
      if (m(r, c) != 0.0) visit(r, c, m(r, c));
}

}  // namespace bicycle_linear_cc

std::optional<BlockJacobianPattern> BicycleLinear::jacobian_pattern() const {
  using bicycle_linear_cc::for_each_nonzero;
  BlockJacobianPattern p;
  add_diagonal(p.output_state, 4);     // state
  add_diagonal(p.output_state, 4, 4);  // lean, steer, lean_rate, steer_rate
  for_each_nonzero(a_, [&](int r, int c, double) { p.derivative_state.emplace_back(r, c); });
  for_each_nonzero(b_, [&](int r, int c, double) { p.derivative_input.emplace_back(r, c); });
  return p;
}

void BicycleLinear::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  using bicycle_linear_cc::for_each_nonzero;
  for (int i = 0; i < 8; ++i) values.output_state[i] = 1.0;
  int k = 0;
  for_each_nonzero(a_, [&](int, int, double v) { values.derivative_state[k++] = v; });
  k = 0;
  for_each_nonzero(b_, [&](int, int, double v) { values.derivative_input[k++] = v; });
}

void register_bicycle_linear(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"speed", "number", "5", "forward speed v, m/s", "m/s"},
      {"lean", "number", "0", "initial lean angle, rad (positive to the right)", "rad"},
      {"steer", "number", "0", "initial steer angle, rad (positive to the right)", "rad"},
      {"lean_rate", "number", "0", "initial lean rate, rad/s", "rad/s"},
      {"steer_rate", "number", "0", "initial steer rate, rad/s", "rad/s"}};
  for (ParameterDoc& doc : bicycle_parameter_docs()) parameters.push_back(std::move(doc));
  registry.add({"bicycle_linear", "plants",
                "Linearised benchmark bicycle (Meijaard et al. 2007) at a fixed forward speed.",
                {{"lean_torque", "1", "lean torque on the rear frame, N m"},
                 {"steer_torque", "1", "steer torque between front and rear frames, N m"}},
                {{"state", "4", "[lean, steer, lean rate, steer rate]"},
                 {"lean", "1", "lean angle, rad"},
                 {"steer", "1", "steer angle, rad"},
                 {"lean_rate", "1", "rad/s"},
                 {"steer_rate", "1", "rad/s"}},
                parameters,
                "M q'' + v C1 q' + (g K0 + v^2 K2) q = [lean torque, steer torque], q = [lean, steer]; "
                "M, C1, K0, K2 from the parameters (Meijaard et al. 2007, Appendix A)"},
               [](const BlockParameters& p) {
                 const Eigen::Vector4d x0(p.number("lean", 0), p.number("steer", 0), p.number("lean_rate", 0),
                                          p.number("steer_rate", 0));
                 return std::make_unique<BicycleLinear>(read_bicycle_parameters(p), p.number("speed", 5.0), x0);
               });
}

}  // namespace rigflow
