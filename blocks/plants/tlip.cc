#include "blocks/plants/tlip.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <stdexcept>

namespace rigflow {

TlipCoefficients tlip_coefficients(const TlipParameters& p) {
  TlipCoefficients c{};
  c.M1 = 0.5 * p.m1 * (p.l1 / 2) * (p.l1 / 2) + 0.5 * p.J1 + 0.5 * p.m2 * p.l1 * p.l1 + 0.5 * p.J2 +
         0.5 * p.m3 * p.l1 * p.l1 + 0.5 * p.m4 * p.l1 * p.l1;
  c.M2 = 0.5 * p.m3 * (p.l2 / 2) * (p.l2 / 2) + 0.5 * p.J3 + 0.5 * p.m4 * p.l2 * p.l2 + 0.5 * p.J4;
  c.M3 = 0.5 * p.m3 * p.l1 * p.l2 + p.m4 * p.l1 * p.l2;
  c.M4 = -p.g * p.l1 * (p.m1 / 2 + p.m2 + p.m3 + p.m4);
  c.M5 = -p.g * p.l2 * (p.m3 / 2 + p.m4);
  return c;
}

namespace {
std::string tlip_number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}
}  // namespace

Tlip::Tlip(const TlipParameters& parameters, const Eigen::Vector4d& x0, const TlipStops& stops)
    : parameters_(parameters), c_(tlip_coefficients(parameters)), stops_(stops) {
  const TlipParameters& p = parameters;
  for (double mass : {p.m1, p.m2, p.m3, p.m4})
    if (!(mass >= 0)) throw std::invalid_argument("the masses m1..m4 must not be negative");
  for (double inertia : {p.J1, p.J2, p.J3, p.J4, p.Jm})
    if (!(inertia >= 0)) throw std::invalid_argument("the inertias J1..J4 and Jm must not be negative");
  if (!(p.l1 > 0) || !(p.l2 > 0)) throw std::invalid_argument("the lengths l1 and l2 must be positive");
  if (!(p.R > 0)) throw std::invalid_argument("the motor resistance R must be positive");
  if (!(p.B >= 0)) throw std::invalid_argument("the damping B must not be negative");
  // M must be positive definite for every theta2: its determinant is smallest at |cos| = 1.
  const double m22 = 2 * c_.M2 + p.Jm;
  for (double cosine : {-1.0, 1.0}) {
    const double m11 = 2 * c_.M1 + 2 * c_.M2 + 2 * c_.M3 * cosine, m12 = 2 * c_.M2 + c_.M3 * cosine;
    if (!(m11 > 0 && m11 * m22 - m12 * m12 > 0))
      throw std::invalid_argument("these parameters give a singular mass matrix M(theta2)");
  }
  declare_input("V", 1);
  declare_output("x", 4, Feedthrough::kNone);
  declare_output("center_of_mass_angle", 1, Feedthrough::kNone);
  declare_output("energy", 1, Feedthrough::kNone);
  declare_continuous_state(x0, {"theta1", "theta1_rate", "theta2", "theta2_rate"});
  if (has_stops()) {
    declare_zero_crossings(4);  // tilt lower, tilt upper, joint lower, joint upper
    declare_modes(2);           // StopContact of theta1 and of theta2
  }
}

void Tlip::calc_outputs(const Context& context) const {
  const double* x = context.state();
  double* out = context.output(0);
  std::memcpy(out, x, 4 * sizeof(double));  // state and signals never overlap: no aliasing checks
  // Inside the solver the centre of mass and the energy are usually only logged: skip their
  // trigonometry then (a third of the pendulum's evaluation time, bench/tlip_bench.cc).
  if (!context.output_needed(1) && !context.output_needed(2)) return;
  const double theta1 = x[0], rate1 = x[1], theta2 = x[2], rate2 = x[3];
  const double s1 = std::sin(theta1), s12 = std::sin(theta1 + theta2);
  const double c1 = std::cos(theta1), c12 = std::cos(theta1 + theta2);
  context.output(1)[0] = std::atan2(-c_.M4 * s1 - c_.M5 * s12, -c_.M4 * c1 - c_.M5 * c12);
  // cos(theta2) = cos((theta1 + theta2) - theta1), from the four already at hand: one library
  // call fewer at every output row.
  const auto [m11, m12, m22] = mass_matrix(c12 * c1 + s12 * s1);
  const double kinetic = 0.5 * (m11 * rate1 * rate1 + 2 * m12 * rate1 * rate2 + m22 * rate2 * rate2);
  context.output(2)[0] = kinetic - c_.M4 * c1 - c_.M5 * c12;
}

Tlip::MassMatrix Tlip::mass_matrix(double cos2) const {
  return {2 * c_.M1 + 2 * c_.M2 + 2 * c_.M3 * cos2, 2 * c_.M2 + c_.M3 * cos2, 2 * c_.M2 + parameters_.Jm};
}

Tlip::Motion Tlip::motion(const double* x, double voltage, const StopContact contact[2]) const {
  const TlipParameters& p = parameters_;
  const double theta1 = x[0], rate1 = x[1], theta2 = x[2], rate2 = x[3];
  const double sin2 = std::sin(theta2), cos2 = std::cos(theta2);
  const double s1 = std::sin(theta1), s12 = std::sin(theta1 + theta2);
  const auto [m11, m12, m22] = mass_matrix(cos2);
  const double coriolis1 = -c_.M3 * sin2 * (2 * rate1 * rate2 + rate2 * rate2);
  const double coriolis2 = c_.M3 * sin2 * rate1 * rate1 + (p.B + p.Kt * p.Kb / p.R) * rate2;
  const double gravity1 = c_.M4 * s1 + c_.M5 * s12, gravity2 = c_.M5 * s12;
  // Right-hand side of M q'' = tau - C - G (+ the stops' reactions r where held).
  const double rhs1 = -coriolis1 - gravity1;
  const double rhs2 = p.Kt / p.R * voltage - coriolis2 - gravity2;
  const bool held1 = contact[0] != StopContact::kFree, held2 = contact[1] != StopContact::kFree;
  Motion m{{0.0, 0.0}, {0.0, 0.0}};
  if (!held1 && !held2) {  // Cramer's rule (M is 2x2, symmetric)
    const double determinant = m11 * m22 - m12 * m12;
    m.acceleration[0] = (m22 * rhs1 - m12 * rhs2) / determinant;
    m.acceleration[1] = (m11 * rhs2 - m12 * rhs1) / determinant;
  } else if (held1 && !held2) {
    m.acceleration[1] = rhs2 / m22;
    m.reaction[0] = m12 * m.acceleration[1] - rhs1;
  } else if (!held1 && held2) {
    m.acceleration[0] = rhs1 / m11;
    m.reaction[1] = m12 * m.acceleration[0] - rhs2;
  } else {
    m.reaction[0] = -rhs1;
    m.reaction[1] = -rhs2;
  }
  return m;
}

namespace {
// The contacts of the two coordinates, from the block's modes (all free without stops).
struct Contacts {
  StopContact of[2] = {StopContact::kFree, StopContact::kFree};
};
Contacts contacts_of(const Context& context, bool has_stops) {
  Contacts c;
  if (!has_stops) return c;
  for (int i = 0; i < 2; ++i) c.of[i] = static_cast<StopContact>(context.modes()[i]);
  return c;
}
}  // namespace

void Tlip::calc_derivatives(const Context& context) const {
  const double* x = context.state();
  const Contacts contacts = contacts_of(context, has_stops());
  const Motion m = motion(x, context.input(0)[0], contacts.of);
  double* dx = context.derivative();
  dx[0] = contacts.of[0] == StopContact::kFree ? x[1] : 0.0;
  dx[1] = m.acceleration[0];
  dx[2] = contacts.of[1] == StopContact::kFree ? x[3] : 0.0;
  dx[3] = m.acceleration[1];
}

void Tlip::calc_zero_crossings(const Context& context) const {
  const double* x = context.state();
  const Contacts contacts = contacts_of(context, true);
  const Motion m = motion(x, context.input(0)[0], contacts.of);
  double* z = context.zero_crossings();
  stops_.tilt.zero_crossings(contacts.of[0], x[0], m.reaction[0], z);
  stops_.joint.zero_crossings(contacts.of[1], x[2], m.reaction[1], z + 2);
}

void Tlip::impact(double* x, int which, StopContact side, bool other_held) const {
  const auto [m11, m12, m22] = mass_matrix(std::cos(x[2]));
  double& q = x[2 * which];
  double& rate = x[2 * which + 1];
  double& other_rate = x[2 * (1 - which) + 1];
  q = stop(which).position(side);
  // The impulse acts on this coordinate only: the other row of M dq' = impulse is zero.
  if (!other_held) other_rate += (which == 0 ? m12 / m22 : m12 / m11) * rate;
  rate = 0.0;
}

// An impact takes the rate into the stop away here. Which coordinates are then held, and a
// lift-off (a held stop's reaction falling through zero), update_modes decides: the simulator
// and the fixed step call it right after every event.
void Tlip::on_zero_crossing(const Context& context, int index, int direction) const {
  if (direction > 0) return;  // every function of a stop falls through zero when it acts
  const int which = index / 2;
  const StopContact side = index % 2 == 0 ? StopContact::kAtLower : StopContact::kAtUpper;
  int* mode = context.modes();
  if (mode[which] != static_cast<int>(StopContact::kFree)) return;
  impact(context.reset_state(), which, side, mode[1 - which] != static_cast<int>(StopContact::kFree));
  mode[which] = static_cast<int>(side);
}

std::string Tlip::initial_state_problem(const Eigen::VectorXd& x0) const {
  // A pendulum that starts beyond a stop would be inside the floor or past the joint's end.
  const char* names[2] = {"theta1", "theta2"};
  const char* keys[2] = {"tilt_stops", "joint_stops"};
  for (int which = 0; which < 2; ++which) {
    const double q = x0[2 * which];
    if (q < stop(which).lower || q > stop(which).upper)
      return std::string("the initial ") + names[which] + " = " + tlip_number_text(q) + " rad lies beyond '" +
             keys[which] + "' [" + tlip_number_text(stop(which).lower) + ", " + tlip_number_text(stop(which).upper) +
             "]";
  }
  return {};
}

void Tlip::update_modes(const Context& context) const {
  if (!has_stops()) return;
  double* x = context.reset_state();
  int* mode = context.modes();
  // A coordinate on or past a stop and moving into it without an event (a fixed step notices the
  // crossing at the step's end; the initial state) takes the impact now.
  for (int which = 0; which < 2; ++which) {
    const StopContact side = stop(which).hit(x[2 * which], x[2 * which + 1]);
    if (side == StopContact::kFree) continue;
    impact(x, which, side, mode[1 - which] != static_cast<int>(StopContact::kFree));
    mode[which] = static_cast<int>(side);
  }
  // Resting on a stop (on it, not moving): held while the reaction pushes the right way. The
  // reactions depend on which coordinates are held, so release one at a time and look again.
  Contacts contacts;
  for (int which = 0; which < 2; ++which) {
    const double q = x[2 * which], rate = x[2 * which + 1];
    if (rate != 0.0) continue;
    if (stop(which).on_lower(q)) contacts.of[which] = StopContact::kAtLower;
    else if (stop(which).on_upper(q)) contacts.of[which] = StopContact::kAtUpper;
  }
  for (int pass = 0; pass < 2; ++pass) {
    const Motion m = motion(x, context.input(0)[0], contacts.of);
    int released = -1;
    for (int which = 0; which < 2 && released < 0; ++which)
      if (contacts.of[which] != StopContact::kFree && !HardStop::holds(contacts.of[which], m.reaction[which]))
        released = which;
    if (released < 0) break;
    contacts.of[released] = StopContact::kFree;
  }
  for (int which = 0; which < 2; ++which) {
    mode[which] = static_cast<int>(contacts.of[which]);
    if (contacts.of[which] != StopContact::kFree) x[2 * which] = stop(which).position(contacts.of[which]);
  }
}

namespace {
HardStop read_stops(const BlockParameters& p, const std::string& key, double range, const std::string& range_text) {
  HardStop stop;
  if (!p.has(key)) return stop;
  const Eigen::VectorXd v = p.vector(key);
  if (v.size() != 2) p.fail(key, "'" + key + "' needs two values [lo, hi], not " + std::to_string(v.size()));
  if (!(v[0] < v[1])) p.fail(key, "'" + key + "' must be increasing: [lo, hi] with lo < hi");
  if (v[0] < -range || v[1] > range) p.fail(key, "'" + key + "' lies outside the range of " + range_text);
  stop.lower = v[0];
  stop.upper = v[1];
  return stop;
}

}  // namespace

void register_tlip(BlockRegistry& registry) {
  const TlipParameters d;
  registry.add(
      {"tlip", "plants",
       "Two-link inverted pendulum on one edge with a motor at the waist (paper 000, equation (1)).",
       {{"V", "1", "motor voltage (V)", "V"}},
       {{"x", "4", "[theta1, theta1', theta2, theta2'] (rad, rad/s)", "rad, rad/s, rad, rad/s"},
        {"center_of_mass_angle", "1", "angle of the centre of mass from the vertical through the edge (rad)", "rad"},
        {"energy", "1", "kinetic + potential energy (J)", "J"}},
       {{"m1", "number (kg)", tlip_number_text(d.m1), "lower link mass", "kg"},
        {"m2", "number (kg)", tlip_number_text(d.m2), "motor and gear mass", "kg"},
        {"m3", "number (kg)", tlip_number_text(d.m3), "upper link mass", "kg"},
        {"m4", "number (kg)", tlip_number_text(d.m4), "end mass on the upper link", "kg"},
        {"l1", "number (m)", tlip_number_text(d.l1), "virtual lower link length (edge to joint)", "m"},
        {"l2", "number (m)", tlip_number_text(d.l2), "upper link length", "m"},
        {"J1", "number (kg m^2)", tlip_number_text(d.J1), "lower link inertia", "kg*m^2"},
        {"J2", "number (kg m^2)", tlip_number_text(d.J2), "motor inertia", "kg*m^2"},
        {"J3", "number (kg m^2)", tlip_number_text(d.J3), "upper link inertia", "kg*m^2"},
        {"J4", "number (kg m^2)", tlip_number_text(d.J4), "end mass inertia", "kg*m^2"},
        {"Jm", "number (kg m^2)", tlip_number_text(d.Jm), "rotor inertia seen at the joint", "kg*m^2"},
        {"B", "number (N m s)", tlip_number_text(d.B), "joint damping", "N*m*s/rad"},
        {"Kt", "number (N m/A)", tlip_number_text(d.Kt), "torque constant", "N*m/A"},
        {"Kb", "number (V s)", tlip_number_text(d.Kb), "back-EMF constant", "V*s/rad"},
        {"R", "number (ohm)", tlip_number_text(d.R), "winding resistance", "ohm"},
        {"g", "number (m/s^2)", tlip_number_text(d.g), "gravity", "m/s^2"},
        {"tilt_stops", "vector (2)", "none", "[lo, hi]: inelastic stops on theta1, the floor (|lo|, |hi| <= pi/2)",
         "rad"},
        {"joint_stops", "vector (2)", "none", "[lo, hi]: inelastic stops on theta2 (|lo|, |hi| <= pi)", "rad"}},
       "M(theta2) q'' + C(q, q') + G(q) = [0, Kt V / R]; see blocks/plants/tlip.h"},
      [d](const BlockParameters& p) {
        TlipParameters t = d;
        t.m1 = p.number("m1", d.m1), t.m2 = p.number("m2", d.m2), t.m3 = p.number("m3", d.m3);
        t.m4 = p.number("m4", d.m4), t.l1 = p.number("l1", d.l1), t.l2 = p.number("l2", d.l2);
        t.J1 = p.number("J1", d.J1), t.J2 = p.number("J2", d.J2), t.J3 = p.number("J3", d.J3);
        t.J4 = p.number("J4", d.J4), t.Jm = p.number("Jm", d.Jm), t.B = p.number("B", d.B);
        t.Kt = p.number("Kt", d.Kt), t.Kb = p.number("Kb", d.Kb), t.R = p.number("R", d.R);
        t.g = p.number("g", d.g);
        TlipStops stops;
        stops.tilt = read_stops(p, "tilt_stops", std::numbers::pi / 2,
                                "theta1, [-pi/2, pi/2]: beyond it the lower link is below the floor");
        stops.joint = read_stops(p, "joint_stops", std::numbers::pi, "theta2, [-pi, pi]");
        return std::make_unique<Tlip>(t, Eigen::Vector4d::Zero(), stops);
      });
}

}  // namespace rigflow
