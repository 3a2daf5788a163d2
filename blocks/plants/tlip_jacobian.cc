// The tlip block's own Jacobian (Block::calc_jacobian), differentiated by hand from the
// equations in tlip.h. With q = [theta1, theta2], w = q' and r = tau - C - G the right-hand
// side of M(theta2) q'' = r, the free coordinates' accelerations solve M_ff a_f = r_f (a held
// one's is 0), so d a_f = M_ff^-1 (d r_f - d M_ff a_f); M depends on theta2 alone.
// Checked against finite differences by tests/framework/jacobian_pattern_test.cc (every block
// type) and tests/blocks/plants/tlip_jacobian_test.cc (every contact of the stops).
#include <cmath>
#include <iterator>
#include <utility>

#include "blocks/plants/tlip.h"

namespace rigflow {

namespace tlip_jacobian_cc {  // named: the blocks are compiled in unity batches

// Block element numbering: outputs x[0..3], center_of_mass_angle (4), energy (5); states
// theta1, theta1', theta2, theta2'; input V.
constexpr std::pair<int, int> kOutputState[] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 0}, {4, 2},
                                                {5, 0}, {5, 1}, {5, 2}, {5, 3}};
// theta1' and theta2' (rows 0, 2) first, then the accelerations' rows 1 and 3 on every state.
constexpr std::pair<int, int> kDerivativeState[] = {{0, 1}, {2, 3}, {1, 0}, {1, 1}, {1, 2},
                                                    {1, 3}, {3, 0}, {3, 1}, {3, 2}, {3, 3}};
constexpr std::pair<int, int> kDerivativeInput[] = {{1, 0}, {3, 0}};

}  // namespace tlip_jacobian_cc

std::optional<BlockJacobianPattern> Tlip::jacobian_pattern() const {
  using namespace tlip_jacobian_cc;
  BlockJacobianPattern p;
  p.output_state.assign(std::begin(kOutputState), std::end(kOutputState));
  p.derivative_state.assign(std::begin(kDerivativeState), std::end(kDerivativeState));
  p.derivative_input.assign(std::begin(kDerivativeInput), std::end(kDerivativeInput));
  return p;
}

void Tlip::calc_jacobian(const Context& context, BlockJacobianValues& values) const {
  const TlipParameters& p = parameters_;
  const double* x = context.state();
  const double theta1 = x[0], w1 = x[1], theta2 = x[2], w2 = x[3];
  const double s1 = std::sin(theta1), c1 = std::cos(theta1), s2 = std::sin(theta2), c2 = std::cos(theta2);
  const double s12 = std::sin(theta1 + theta2), c12 = std::cos(theta1 + theta2);
  const auto [m11, m12, m22] = mass_matrix(c2);
  const double dm11 = -2 * c_.M3 * s2, dm12 = -c_.M3 * s2;  // d M / d theta2 (m22 is constant)

  // Outputs. The centre of mass: atan2(Y, X) with dY/dtheta1 = X, dX/dtheta1 = -Y (slope 1).
  const double X = -c_.M4 * c1 - c_.M5 * c12, Y = -c_.M4 * s1 - c_.M5 * s12;
  double* out = values.output_state;
  for (int i = 0; i < 4; ++i) out[i] = 1.0;
  out[4] = 1.0;
  out[5] = -c_.M5 * (X * c12 + Y * s12) / (X * X + Y * Y);
  out[6] = c_.M4 * s1 + c_.M5 * s12;  // energy
  out[7] = m11 * w1 + m12 * w2;
  out[8] = 0.5 * (dm11 * w1 * w1 + 2 * dm12 * w1 * w2) + c_.M5 * s12;
  out[9] = m12 * w1 + m22 * w2;

  // r's partial derivatives, columns [theta1, theta1', theta2, theta2', V].
  const double damping = p.B + p.Kt * p.Kb / p.R;
  const double dr1[5] = {-c_.M4 * c1 - c_.M5 * c12, 2 * c_.M3 * s2 * w2,
                         c_.M3 * c2 * (2 * w1 * w2 + w2 * w2) - c_.M5 * c12, 2 * c_.M3 * s2 * (w1 + w2), 0.0};
  const double dr2[5] = {-c_.M5 * c12, -2 * c_.M3 * s2 * w1, -c_.M3 * c2 * w1 * w1 - c_.M5 * c12, -damping,
                         p.Kt / p.R};
  StopContact contact[2] = {StopContact::kFree, StopContact::kFree};
  if (has_stops())
    for (int i = 0; i < 2; ++i) contact[i] = static_cast<StopContact>(context.modes()[i]);
  const bool free1 = contact[0] == StopContact::kFree, free2 = contact[1] == StopContact::kFree;
  const Motion m = motion(x, context.input(0)[0], contact);
  const double a1 = m.acceleration[0], a2 = m.acceleration[1];
  const double determinant = m11 * m22 - m12 * m12;
  double da1[5] = {}, da2[5] = {};
  for (int z = 0; z < 5; ++z) {
    const bool on_theta2 = z == 2;
    const double g1 = dr1[z] - (on_theta2 ? dm11 * a1 + dm12 * a2 : 0.0);
    const double g2 = dr2[z] - (on_theta2 ? dm12 * a1 : 0.0);
    if (free1 && free2) {
      da1[z] = (m22 * g1 - m12 * g2) / determinant;
      da2[z] = (m11 * g2 - m12 * g1) / determinant;
    } else if (free1) {
      da1[z] = g1 / m11;
    } else if (free2) {
      da2[z] = g2 / m22;
    }
  }
  double* d = values.derivative_state;
  d[0] = free1 ? 1.0 : 0.0;
  d[1] = free2 ? 1.0 : 0.0;
  for (int j = 0; j < 4; ++j) d[2 + j] = da1[j], d[6 + j] = da2[j];
  values.derivative_input[0] = da1[4];
  values.derivative_input[1] = da2[4];
}

}  // namespace rigflow
