#include "blocks/discrete/discrete_transfer_function.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Eigen::MatrixXd DiscreteTransferFunction::single_section(const Eigen::VectorXd& num, const Eigen::VectorXd& den) {
  const Eigen::Index length = std::max(num.size(), den.size());
  Eigen::MatrixXd row = Eigen::MatrixXd::Zero(1, 2 * length);
  row.block(0, 0, 1, num.size()) = num.transpose();
  row.block(0, length, 1, den.size()) = den.transpose();
  return row;
}

std::string DiscreteTransferFunction::problem(const Eigen::MatrixXd& sections) {
  if (sections.rows() == 0 || sections.cols() < 2 || sections.cols() % 2 != 0)
    return "a filter needs as many numerator as denominator coefficients (sos rows are [b0 b1 b2 a0 a1 a2])";
  if (!sections.allFinite()) return "the coefficients must be finite";
  const Eigen::Index length = sections.cols() / 2;
  for (Eigen::Index s = 0; s < sections.rows(); ++s)
    if (sections(s, length) == 0.0)
      return "the leading denominator coefficient a0 must not be 0" +
             (sections.rows() > 1 ? std::string(" (section ") + std::to_string(s) + ")" : std::string());
  return "";
}

DiscreteTransferFunction::DiscreteTransferFunction(const Eigen::MatrixXd& sections, double period, double offset) {
  const std::string what = problem(sections);
  if (!what.empty()) throw std::invalid_argument(what);
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("'period' must be positive");
  const Eigen::Index length = sections.cols() / 2;
  order_ = static_cast<int>(length) - 1;
  b_ = sections.leftCols(length);
  a_ = sections.rightCols(length);
  for (Eigen::Index s = 0; s < sections.rows(); ++s) {
    b_.row(s) /= a_(s, 0);
    a_.row(s) /= a_(s, 0);
  }
  bool feedthrough = true;
  for (Eigen::Index s = 0; s < sections.rows(); ++s) feedthrough = feedthrough && b_(s, 0) != 0.0;
  declare_input("in", 1);
  declare_output("out", 1, feedthrough ? Feedthrough::kAll : Feedthrough::kNone);
  declare_discrete_state(Eigen::VectorXd::Zero(sections.rows() * order_));
  declare_sample_period(period, offset);
}

double DiscreteTransferFunction::section_output(int s, double u, const double* z) const {
  return b_(s, 0) * u + (order_ > 0 ? z[0] : 0.0);
}

void DiscreteTransferFunction::calc_outputs(const Context& context) const {
  double u = context.input(0)[0];
  const double* z = context.discrete_state();
  for (int s = 0; s < b_.rows(); ++s) u = section_output(s, u, z + s * order_);
  context.output(0)[0] = u;
}

void DiscreteTransferFunction::update_discrete_state(const Context& context) const {
  double u = context.input(0)[0];
  double* z = context.discrete_state();
  for (int s = 0; s < b_.rows(); ++s) {
    double* zs = z + s * order_;
    const double y = section_output(s, u, zs);
    // In place: z_i takes the old z_{i+1}, which is not yet overwritten.
    for (int i = 0; i < order_; ++i) zs[i] = b_(s, i + 1) * u - a_(s, i + 1) * y + (i + 1 < order_ ? zs[i + 1] : 0.0);
    u = y;
  }
}

void register_discrete_transfer_function(BlockRegistry& registry) {
  registry.add(
      {"discrete_transfer_function", "discrete",
       "A linear filter in z^-1: numerator and denominator, or second-order sections in series.",
       {{"in", "1", "the signal to filter"}},
       {{"out", "1", "the filtered signal, held between hits"}},
       {{"num", "vector", "", "b0, b1, ...: the numerator in powers of z^-1", "any"},
        {"den", "vector", "", "a0, a1, ...: the denominator in powers of z^-1 (a0 != 0)", "any"},
        {"sos", "matrix", "", "instead of num and den: one row [b0 b1 b2 a0 a1 a2] per second-order section", "any"},
        {"period", "number (s)", "", "sample period, > 0", "s"},
        {"offset", "number (s)", "0", "time of the first hit, in [0, period)", "s"}},
       "y[k] = (b0 u[k] + b1 u[k-1] + ... - a1 y[k-1] - ...) / a0 (direct form II transposed)"},
      [](const BlockParameters& p) {
        Eigen::MatrixXd sections;
        if (p.has("sos")) {
          if (p.has("num") || p.has("den")) p.fail("sos", "give 'sos' or 'num' and 'den', not both");
          sections = p.matrix("sos");
          if (sections.cols() != 6) p.fail("sos", "each row of 'sos' is [b0 b1 b2 a0 a1 a2]: 6 values, not " +
                                                      std::to_string(sections.cols()));
        } else {
          if (!p.has("num") || !p.has("den")) p.fail("", "a discrete_transfer_function needs 'num' and 'den', or 'sos'");
          sections = DiscreteTransferFunction::single_section(p.vector("num"), p.vector("den"));
        }
        const std::string what = DiscreteTransferFunction::problem(sections);
        if (!what.empty()) p.fail(p.has("sos") ? "sos" : "den", what);
        return std::make_unique<DiscreteTransferFunction>(sections, p.number("period"), p.number("offset", 0.0));
      });
}

}  // namespace rigflow
