#include "blocks/continuous/transfer_function.h"

#include <stdexcept>
#include <string>

namespace rigflow {

StateSpaceMatrices controllable_canonical_form(const Eigen::VectorXd& numerator, const Eigen::VectorXd& denominator) {
  if (denominator.size() == 0) throw std::invalid_argument("'den' must have at least one coefficient");
  if (denominator[0] == 0.0)
    throw std::invalid_argument("the leading coefficient of 'den' is zero: write den without leading zeros");
  // Leading zeros of num do not change G; dropping them lets [0, 1] / [1, 1] count as proper.
  Eigen::Index first = 0;
  while (first < numerator.size() && numerator[first] == 0.0) ++first;
  const Eigen::VectorXd num = numerator.tail(numerator.size() - first);
  const Eigen::Index n = denominator.size() - 1;  // order of the system
  if (num.size() > denominator.size())
    throw std::invalid_argument("improper transfer function: num has degree " + std::to_string(num.size() - 1) +
                                " but den has degree " + std::to_string(n) +
                                "; only proper transfer functions (deg num <= deg den) can be realised");
  const Eigen::VectorXd a = denominator / denominator[0];  // a[0] == 1
  // num padded with leading zeros to n + 1 coefficients (all zero if num was all zeros).
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(num.size()) = num / denominator[0];

  StateSpaceMatrices m;
  m.a = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::MatrixXd::Zero(n, 1);
  m.c = Eigen::MatrixXd::Zero(1, n);
  m.d = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (Eigen::Index i = 0; i < n; ++i) {
    m.a(0, i) = -a[i + 1];
    m.c(0, i) = b[i + 1] - b[0] * a[i + 1];
    if (i + 1 < n) m.a(i + 1, i) = 1.0;
  }
  if (n > 0) m.b(0, 0) = 1.0;
  return m;
}

void register_transfer_function(BlockRegistry& registry) {
  registry.add({"transfer_function", "continuous",
                "A SISO transfer function num(s)/den(s), proper, in controllable canonical form.",
                {{"in", "1", "the input u"}},
                {{"out", "1", "the output y; direct feedthrough only if deg num = deg den"}},
                {{"num", "vector", "", "numerator coefficients, highest power of s first", "any"},
                 {"den", "vector", "", "denominator coefficients, highest power of s first; leading one nonzero", "any"}},
                "Y(s) = num(s)/den(s) U(s); dx/dt = A x + B u, y = C x + D u (controllable canonical form)"},
               [](const BlockParameters& p) {
                 return std::make_unique<TransferFunction>(p.vector("num"), p.vector("den"));
               });
}

}  // namespace rigflow
