#include "blocks/filters/filters.h"

#include <cmath>
#include <string>
#include <utility>

#include "blocks/continuous/transfer_function.h"
#include "blocks/discrete/discrete_transfer_function.h"
#include "framework/control/filter_design.h"

namespace rigflow {

namespace {

// A continuous or discrete linear block that reports the filter's own type name.
template <class Base>
class Filter : public Base {
 public:
  template <class... Arguments>
  explicit Filter(std::string type, Arguments&&... arguments)
      : Base(std::forward<Arguments>(arguments)...), type_(std::move(type)) {}
  std::string type_name() const override { return type_; }

 private:
  std::string type_;
};

std::unique_ptr<Block> continuous_filter(const std::string& type, const AnalogFilter& f) {
  const StateSpaceMatrices m = controllable_canonical_form(f.num, f.den);
  return std::make_unique<Filter<StateSpace>>(type, m.a, m.b, m.c, m.d);
}

std::unique_ptr<Block> discrete_filter(const std::string& type, const Eigen::MatrixXd& sections, double period) {
  return std::make_unique<Filter<DiscreteTransferFunction>>(type, sections, period);
}

double period_of(const BlockParameters& p) {
  const double period = p.number("period", 0.0);
  if (!(period >= 0.0)) p.fail("period", "'period' must not be negative");
  return period;
}

BlockFactory butterworth_factory(const std::string& type, FilterKind kind) {
  return [type, kind](const BlockParameters& p) {
    const int order = p.integer("order", 2);
    const double cutoff = p.number("cutoff"), period = period_of(p);
    if (order < 1 || order > 8) p.fail("order", "'order' must lie in 1..8, not " + std::to_string(order));
    const std::string problem = filter_design_problem(order, cutoff, period);
    if (!problem.empty()) p.fail("cutoff", "'cutoff': " + problem);
    if (period > 0.0) return discrete_filter(type, butterworth_sections(kind, order, cutoff, period), period);
    return continuous_filter(type, butterworth_analog(kind, order, 2.0 * M_PI * cutoff));
  };
}

std::vector<ParameterDoc> butterworth_parameters() {
  return {{"cutoff", "number (Hz)", "", "the -3 dB frequency; below the Nyquist frequency when discrete", "Hz"},
          {"order", "integer", "2", "Butterworth order, 1..8", "1"},
          {"period", "number (s)", "0", "sample period of the discrete form (prewarped Tustin); 0 for continuous", "s"}};
}

}  // namespace

void register_filter_blocks(BlockRegistry& registry) {
  registry.add({"low_pass", "filters", "Butterworth low-pass of order 1..8; continuous, or discrete by prewarped Tustin.",
                {{"in", "1", "the signal"}}, {{"out", "1", "the filtered signal"}}, butterworth_parameters(),
                "H(s) = 1 / prod(s/wc - p_k), p_k = exp(i pi (2k + N + 1) / 2N); discrete: s = (2/T)(z - 1)/(z + 1), "
                "wc prewarped to (2/T) tan(pi f T)",
                UnitFlow::kSameAsInputs},
               butterworth_factory("low_pass", FilterKind::kLowPass));
  registry.add({"high_pass", "filters", "Butterworth high-pass of order 1..8; continuous, or discrete by prewarped Tustin.",
                {{"in", "1", "the signal"}}, {{"out", "1", "the filtered signal"}}, butterworth_parameters(),
                "H(s) = (s/wc)^N / prod(s/wc - p_k); discrete as low_pass", UnitFlow::kSameAsInputs},
               butterworth_factory("high_pass", FilterKind::kHighPass));
  registry.add(
      {"notch", "filters", "Second-order notch: zero gain at `frequency`, -3 dB width frequency/quality.",
       {{"in", "1", "the signal"}}, {{"out", "1", "the filtered signal"}},
       {{"frequency", "number (Hz)", "", "the frequency removed", "Hz"},
        {"quality", "number", "2", "Q: the frequency over the -3 dB width", "1"},
        {"period", "number (s)", "0", "sample period of the discrete form (Tustin, prewarped at the notch); 0 for continuous",
         "s"}},
       "H(s) = (s^2 + w0^2) / (s^2 + (w0/Q) s + w0^2); discrete: s = (2/T)(z - 1)/(z + 1), w0 prewarped",
       UnitFlow::kSameAsInputs},
      [](const BlockParameters& p) -> std::unique_ptr<Block> {
        const double frequency = p.number("frequency"), quality = p.number("quality", 2.0), period = period_of(p);
        const std::string problem = filter_design_problem(2, frequency, period);
        if (!problem.empty()) p.fail("frequency", "'frequency': " + problem);
        if (!(quality > 0.0)) p.fail("quality", "'quality' must be positive");
        if (period > 0.0) return discrete_filter("notch", notch_sections(frequency, quality, period), period);
        return continuous_filter("notch", notch_analog(2.0 * M_PI * frequency, quality));
      });
}

}  // namespace rigflow
