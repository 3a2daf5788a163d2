// transfer_function: a continuous SISO transfer function G(s) = num(s) / den(s).
//   inputs: in (1)
//   outputs: out (1); depends directly on `in` only if G is biproper (deg num = deg den)
//   parameters: num, den: polynomial coefficients, highest power of s first
//               (den: [tau, 1] is tau*s + 1)
//   realisation: both polynomials are divided by den's leading coefficient, giving
//     G(s) = (b0 s^n + b1 s^(n-1) + ... + bn) / (s^n + a1 s^(n-1) + ... + an),
//   realised in controllable canonical form with state x (zero initially; `initial` overrides):
//     A = [-a1 -a2 ... -an; 1 0 ... 0; 0 1 ... 0; ...; 0 ... 1 0],  B = [1 0 ... 0]^T,
//     C = [b1 - b0 a1, ..., bn - b0 an],  D = b0
//     dx/dt = A x + B u,  y = C x + D u
// Leading zeros of num are dropped. Errors: improper G (deg num > deg den), den's leading
// coefficient zero, empty den.
#pragma once

#include <Eigen/Core>

#include "blocks/continuous/state_space.h"

namespace rigflow {

struct StateSpaceMatrices {
  Eigen::MatrixXd a, b, c, d;
};

// The controllable canonical realisation described above. Throws std::invalid_argument.
StateSpaceMatrices controllable_canonical_form(const Eigen::VectorXd& numerator, const Eigen::VectorXd& denominator);

class TransferFunction : public StateSpace {
 public:
  TransferFunction(const Eigen::VectorXd& numerator, const Eigen::VectorXd& denominator)
      : TransferFunction(controllable_canonical_form(numerator, denominator)) {}
  std::string type_name() const override { return "transfer_function"; }

 private:
  explicit TransferFunction(const StateSpaceMatrices& m) : StateSpace(m.a, m.b, m.c, m.d) {}
};

void register_transfer_function(BlockRegistry& registry);

}  // namespace rigflow
