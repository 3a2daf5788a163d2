// tlip: the two-link inverted pendulum of paper 000 (equation (1), errata fixed), standing on
// one edge, driven by a motor at the joint between the links (the "waist").
//
//   inputs:  V (1) motor voltage
//   outputs: x (4) = [theta1, theta1', theta2, theta2']
//            center_of_mass_angle (1) = angle of the whole pendulum's centre of mass from the
//                vertical through the supporting edge (0: the centre of mass is over the edge)
//            energy (1) = kinetic + potential energy (J), zero potential with both links level
//   states:  theta1 (lower virtual link from vertical), theta1_rate, theta2 (upper link relative
//            to the lower link), theta2_rate
//   parameters (Table 1, SI): m1 m2 m3 m4 l1 l2 J1 J2 J3 J4 Jm B Kt Kb R g; theta1_initial etc.
//            come from the common `initial:` key ([theta1, theta1', theta2, theta2']).
//
//   M(theta2) [theta1'' theta2'']^T + C + G = [0, (Kt/R) V]^T
//     M = [[2M1 + 2M2 + 2M3 cos theta2, 2M2 + M3 cos theta2], [2M2 + M3 cos theta2, 2M2 + Jm]]
//     C = [-M3 sin theta2 (2 theta1' theta2' + theta2'^2),
//           M3 sin theta2 theta1'^2 + B theta2' + (Kt Kb / R) theta2']
//     G = [M4 sin theta1 + M5 sin(theta1 + theta2), M5 sin(theta1 + theta2)]
//     M1 = m1 (l1/2)^2/2 + J1/2 + m2 l1^2/2 + J2/2 + m3 l1^2/2 + m4 l1^2/2
//     M2 = m3 (l2/2)^2/2 + J3/2 + m4 l2^2/2 + J4/2,   M3 = m3 l1 l2/2 + m4 l1 l2
//     M4 = -g l1 (m1/2 + m2 + m3 + m4),               M5 = -g l2 (m3/2 + m4)
//   Hard stops (optional, blocks/plants/hard_stop.h): `tilt_stops: [lo, hi]` on theta1 (the floor;
//   |lo|, |hi| <= pi/2, where the lower link lies flat) and `joint_stops: [lo, hi]` on theta2
//   (|lo|, |hi| <= pi). Inelastic: at an impact of coordinate i the impulse acts on q_i alone, so
//   q_i' becomes 0 and M's coupling carries the other rate on: M dq' = [P, 0] (tilt) or [0, P]
//   (joint). Held, q_i'' = 0 and the other row of M q'' = tau - C - G gives the other
//   acceleration; the stop's reaction r_i = (M q'')_i - (tau - C - G)_i must push away from the
//   stop, and the coordinate lifts off when it would have to pull.
//   Errata fixed (see docs/pendulum.md): J1, J2 enter M1 linearly (printed squared); C row 2 has
//   theta1'^2 (printed theta1'); the back-EMF term is +(Kt Kb/R) theta2' on the left (damping).
//
//   Centre of mass: its horizontal and vertical distances from the edge are proportional to
//   -(M4 sin theta1 + M5 sin(theta1 + theta2)) and -(M4 cos theta1 + M5 cos(theta1 + theta2))
//   (g and the total mass cancel), so
//     center_of_mass_angle = atan2(-M4 sin theta1 - M5 sin(theta1 + theta2),
//                                  -M4 cos theta1 - M5 cos(theta1 + theta2)),
//   which is zero exactly at an equilibrium (G row 1 = 0).
//   Energy: E = 1/2 q'^T M q' - M4 cos theta1 - M5 cos(theta1 + theta2), q = [theta1, theta2];
//   dE/dt = theta2' ((Kt/R) V - (B + Kt Kb/R) theta2').
#pragma once

#include "blocks/plants/hard_stop.h"
#include "framework/registry.h"

namespace rigflow {

struct TlipParameters {
  double m1 = 0.020, m2 = 0.346, m3 = 0.035, m4 = 0.348;       // kg
  double l1 = 0.155, l2 = 0.200;                                // m
  double J1 = 4.01e-5, J2 = 1.56e-4, J3 = 1.17e-4, J4 = 1.57e-4;  // kg m^2
  double Jm = 0.015;                                            // kg m^2 (rotor, seen at the joint)
  double B = 0.0;                                               // N m s / rad
  double Kt = 2.986, Kb = 2.986;                                // N m / A, V s / rad
  double R = 7.9;                                               // ohm
  double g = 9.8;                                               // m / s^2
};

// The lumped coefficients M1..M5 of equation (1).
struct TlipCoefficients {
  double M1, M2, M3, M4, M5;
};
TlipCoefficients tlip_coefficients(const TlipParameters& p);

struct TlipStops {
  HardStop tilt, joint;  // on theta1 and on theta2
};

class Tlip : public Block {
 public:
  explicit Tlip(const TlipParameters& parameters, const Eigen::Vector4d& x0 = Eigen::Vector4d::Zero(),
                const TlipStops& stops = {});
  std::string type_name() const override { return "tlip"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  std::string initial_state_problem(const Eigen::VectorXd& x0) const override;
  int state_output_port() const override { return 0; }  // x
  // Its own Jacobian, by hand from the equations above (blocks/plants/tlip_jacobian.cc): x on
  // the state; the centre of mass on theta1, theta2; the energy on the whole state; theta1'' and
  // theta2'' on the whole state and on V. Held coordinates (the stops) give their rows' zeros.
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
  const TlipParameters& parameters() const { return parameters_; }

 private:
  // The entries of the symmetric mass matrix M(theta2), from cos(theta2).
  struct MassMatrix {
    double m11, m12, m22;
  };
  MassMatrix mass_matrix(double cos2) const;
  // The accelerations [theta1'', theta2''] and the stops' reactions for the given contacts.
  struct Motion {
    double acceleration[2], reaction[2];
  };
  Motion motion(const double* x, double voltage, const StopContact contact[2]) const;
  // An inelastic impact of coordinate `which` (0 tilt, 1 joint) on `side`, the other held or not.
  void impact(double* x, int which, StopContact side, bool other_held) const;
  const HardStop& stop(int which) const { return which == 0 ? stops_.tilt : stops_.joint; }
  bool has_stops() const { return stops_.tilt.enabled() || stops_.joint.enabled(); }

  TlipParameters parameters_;
  TlipCoefficients c_;
  TlipStops stops_;
};

void register_tlip(BlockRegistry& registry);

}  // namespace rigflow
