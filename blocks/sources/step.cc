#include "blocks/sources/step.h"

namespace rigflow {

Step::Step(double time, double before, double after) : time_(time) {
  before_ = declare_parameter("before", Eigen::VectorXd::Constant(1, before), /*tunable=*/true);
  after_ = declare_parameter("after", Eigen::VectorXd::Constant(1, after), /*tunable=*/true);
  declare_output("out", 1, Feedthrough::kNone);
  declare_zero_crossings(1);
  declare_modes(1);  // 0 before the step, 1 after
}

void Step::calc_outputs(const Context& context) const {
  context.output(0)[0] = context.parameter(context.modes()[0] ? after_ : before_)[0];
}

void Step::calc_zero_crossings(const Context& context) const {
  context.zero_crossings()[0] = context.time() - time_;
}

void Step::update_modes(const Context& context) const { context.modes()[0] = context.time() >= time_ ? 1 : 0; }

void register_step(BlockRegistry& registry) {
  registry.add({"step", "sources", "A step from `before` to `after` at `time`, located exactly.",
                {}, {{"out", "1", "the step"}},
                {{"time", "number (s)", "1", "when the step happens", "s"},
                 {"before", "number", "0", "value before the step", "inherited"},
                 {"after", "number", "1", "value from the step on", "inherited"}},
                "out = before (t < time), after (t >= time)", UnitFlow::kFromParameter, "after, before"},
               [](const BlockParameters& p) {
                 p.require_alike({"before", "after"});
                 return std::make_unique<Step>(p.number("time", 1.0), p.number("before", 0.0),
                                               p.number("after", 1.0));
               });
}

}  // namespace rigflow
