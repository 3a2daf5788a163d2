#include "blocks/sources/repeating_sequence.h"

#include <cmath>
#include <stdexcept>

#include "blocks/sources/timed_edges.h"
#include "framework/values.h"

namespace rigflow {

RepeatingSequence::Problem RepeatingSequence::check(const Eigen::VectorXd& times, const Eigen::VectorXd& values) {
  if (times.size() < 2) return {"times", "'times' needs at least two points"};
  if (times[0] != 0.0) return {"times", "'times' must start at 0"};
  for (Eigen::Index i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      return {"times", "'times' must be strictly increasing: element " + std::to_string(i) + " (" + number_text(times[i]) +
                           ") does not exceed the one before it (" + number_text(times[i - 1]) + ")"};
  if (!std::isfinite(times[times.size() - 1])) return {"times", "'times' must be finite"};
  if (values.size() != times.size())
    return {"values", "'values' has " + std::to_string(values.size()) + " elements but 'times' has " +
                          std::to_string(times.size())};
  return {};
}

RepeatingSequence::RepeatingSequence(const Eigen::VectorXd& times, const Eigen::VectorXd& values)
    : times_(times), values_(values) {
  const Problem problem = check(times, values);
  if (!problem.message.empty()) throw std::invalid_argument(problem.message);
  segments_ = static_cast<int>(times.size()) - 1;
  period_ = times[segments_];
  declare_output("out", 1, Feedthrough::kNone);
  declare_zero_crossings(1);
  declare_modes(1);
}

void RepeatingSequence::calc_outputs(const Context& context) const {
  const int m = context.modes()[0];
  const int s = m % segments_;
  // Within the frozen segment (and smoothly past its end until the event).
  const double tau = context.time() - static_cast<double>(m / segments_) * period_;
  const double slope = (values_[s + 1] - values_[s]) / (times_[s + 1] - times_[s]);
  context.output(0)[0] = values_[s] + slope * (tau - times_[s]);
}

void RepeatingSequence::calc_zero_crossings(const Context& context) const {
  context.zero_crossings()[0] = context.time() - edge_time(context.modes()[0]);
}

void RepeatingSequence::update_modes(const Context& context) const {
  const double t = context.time();
  const double periods = std::floor(t / period_);
  // Within a period, the segments are few: count them from the period's start.
  const double tau = t - periods * period_;
  int segment = 0;
  while (segment + 1 < segments_ && times_[segment + 1] <= tau) ++segment;
  context.modes()[0] = edges_passed(t, periods * segments_ + segment, [this](int m) { return edge_time(m); });
}

void register_repeating_sequence(BlockRegistry& registry) {
  registry.add({"repeating_sequence", "sources",
                "Linear interpolation through (times, values), repeated every times[last] seconds; breakpoints located exactly.",
                {}, {{"out", "1", "the sequence"}},
                {{"times", "vector (s)", "", "breakpoint times: strictly increasing, from 0; the last is the period", "s"},
                 {"values", "vector", "", "the value at each breakpoint", "inherited"}},
                "out(t) = values[i] + (values[i+1] - values[i]) (tau - times[i]) / (times[i+1] - times[i]), "
                "tau = t mod times[last], times[i] <= tau < times[i+1]",
                UnitFlow::kFromParameter, "values"},
               [](const BlockParameters& p) {
                 const Eigen::VectorXd times = p.vector("times"), values = p.vector("values");
                 const RepeatingSequence::Problem problem = RepeatingSequence::check(times, values);
                 if (!problem.message.empty()) p.fail(problem.key, problem.message);
                 return std::make_unique<RepeatingSequence>(times, values);
               });
}

}  // namespace rigflow
