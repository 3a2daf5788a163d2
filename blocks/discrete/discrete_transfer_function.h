// discrete_transfer_function: a linear filter in z^-1, updated every `period` and held between.
//   inputs: in (1); outputs: out (1), depends directly on in when the leading numerator is not 0
//   parameters, one of:
//     num [b0, b1, ...], den [a0, a1, ...]:  H(z) = (b0 + b1 z^-1 + ...) / (a0 + a1 z^-1 + ...)
//     sos: a matrix, one row [b0 b1 b2 a0 a1 a2] per second-order section, the sections in series
//   and period (s, > 0), offset (s, default 0)
//   equations (direct form II transposed, as scipy.signal.lfilter; a0 normalised to 1):
//     y[k] = b0 u[k] + z0[k];  z_i[k+1] = b_{i+1} u[k] - a_{i+1} y[k] + z_{i+1}[k]
//   discrete states: z, 2 per section (one filter of order N is one "section" of N states)
#pragma once

#include <Eigen/Core>
#include <string>

#include "framework/registry.h"

namespace rigflow {

class DiscreteTransferFunction : public Block {
 public:
  // Each row of `sections` is [b0 .. bN, a0 .. aN] of one filter of order N; the rows run in series.
  DiscreteTransferFunction(const Eigen::MatrixXd& sections, double period, double offset = 0.0);
  // num and den in powers of z^-1, padded to one length.
  static Eigen::MatrixXd single_section(const Eigen::VectorXd& num, const Eigen::VectorXd& den);
  // What is wrong with a filter ("" if nothing).
  static std::string problem(const Eigen::MatrixXd& sections);

  std::string type_name() const override { return "discrete_transfer_function"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  double section_output(int s, double u, const double* z) const;
  Eigen::MatrixXd b_, a_;  // one row per section, normalised so a(s, 0) = 1
  int order_;              // per section
};

void register_discrete_transfer_function(BlockRegistry& registry);

}  // namespace rigflow
