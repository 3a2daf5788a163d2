#include "blocks/plants/bicycle_whipple.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rigflow {
namespace {

enum Output {
  kStateOutput, kLeanOutput, kSteerOutput, kLeanRateOutput, kSteerRateOutput, kYawOutput, kYawRateOutput,
  kPitchOutput, kRearWheelRateOutput, kForwardSpeedOutput, kEnergyOutput, kRearContactOutput, kFrontContactOutput
};

}  // namespace

BicycleWhipple::BicycleWhipple(const BicycleParameters& parameters, const Eigen::Matrix<double, 10, 1>& x0,
                               double lean_stop)
    : dynamics_(parameters), lean_stop_(lean_stop) {
  if (!((lean_stop > 0 && lean_stop < M_PI / 2) || lean_stop == std::numeric_limits<double>::infinity()))
    throw std::invalid_argument("'lean_stop' must lie within (0, 90) degrees");
  if (!x0.allFinite()) throw std::invalid_argument("the initial state must be finite");
  if (std::abs(x0[kLean]) >= M_PI / 2) throw std::invalid_argument("'lean' must lie within (-90, 90) degrees");
  if (!dynamics_.geometry(x0[kLean], x0[kSteer]).converged)
    throw std::invalid_argument("no pitch puts the front wheel on the ground at the initial lean and steer");
  declare_input("lean_torque", 1);
  declare_input("steer_torque", 1);
  declare_input("drive_torque", 1);
  declare_output("state", 4, Feedthrough::kNone);
  for (const char* name : {"lean", "steer", "lean_rate", "steer_rate", "yaw", "yaw_rate", "pitch", "rear_wheel_rate",
                           "forward_speed", "energy"})
    declare_output(name, 1, Feedthrough::kNone);
  declare_output("rear_contact", 2, Feedthrough::kNone);
  declare_output("front_contact", 2, Feedthrough::kNone);
  declare_continuous_state(x0, {"x", "y", "yaw", "lean", "steer", "rear_wheel_angle", "front_wheel_angle",
                                "lean_rate", "steer_rate", "rear_wheel_rate"});
  if (has_stop()) {
    declare_zero_crossings(1);
    declare_modes(1);
  }
}

Eigen::Matrix<double, 10, 1> BicycleWhipple::state_for(const BicycleParameters& parameters, double lean,
                                                           double steer, double lean_rate, double steer_rate,
                                                           double speed) {
  Eigen::Matrix<double, 10, 1> x = Eigen::Matrix<double, 10, 1>::Zero();
  x[kLean] = lean;
  x[kSteer] = steer;
  x[kLeanRate] = lean_rate;
  x[kSteerRate] = steer_rate;
  x[kRearWheelRate] = -speed / parameters.rear_wheel_radius;
  return x;
}

void BicycleWhipple::calc_outputs(const Context& context) const {
  const double* x = context.state();
  const BicycleGeometry g = dynamics_.geometry(x[kLean], x[kSteer]);
  const BicycleVelocities v =
      dynamics_.velocities(g, Eigen::Vector3d(x[kLeanRate], x[kSteerRate], x[kRearWheelRate]));
  double* state = context.output(kStateOutput);
  state[0] = x[kLean];
  state[1] = x[kSteer];
  state[2] = x[kLeanRate];
  state[3] = x[kSteerRate];
  context.output(kLeanOutput)[0] = x[kLean];
  context.output(kSteerOutput)[0] = x[kSteer];
  context.output(kLeanRateOutput)[0] = x[kLeanRate];
  context.output(kSteerRateOutput)[0] = x[kSteerRate];
  context.output(kYawOutput)[0] = x[kYaw];
  context.output(kYawRateOutput)[0] = v.speeds[0];
  context.output(kPitchOutput)[0] = g.converged ? g.pitch : std::numeric_limits<double>::quiet_NaN();
  context.output(kRearWheelRateOutput)[0] = x[kRearWheelRate];
  context.output(kForwardSpeedOutput)[0] = dynamics_.forward_speed(v);
  context.output(kEnergyOutput)[0] = dynamics_.energy(g, v);
  double* rear = context.output(kRearContactOutput);
  rear[0] = x[kX];
  rear[1] = x[kY];
  // The front contact, computed in the yaw frame, turned by the heading.
  const double c = std::cos(x[kYaw]), s = std::sin(x[kYaw]);
  double* front = context.output(kFrontContactOutput);
  front[0] = x[kX] + c * g.front_contact.x() - s * g.front_contact.y();
  front[1] = x[kY] + s * g.front_contact.x() + c * g.front_contact.y();
}

void BicycleWhipple::calc_derivatives(const Context& context) const {
  const double* x = context.state();
  double* dx = context.derivative();
  if (fallen(context)) {
    for (int i = 0; i < 10; ++i) dx[i] = 0.0;
    return;
  }
  const Eigen::Vector3d u(x[kLeanRate], x[kSteerRate], x[kRearWheelRate]);
  const Eigen::Vector3d inputs(context.input(0)[0], context.input(1)[0], context.input(2)[0]);
  Eigen::Vector3d acceleration;
  Eigen::Matrix<double, 6, 1> s;
  if (!dynamics_.accelerations(x[kLean], x[kSteer], u, inputs, &acceleration, &s)) {
    // Fallen over or otherwise unphysical: the simulator reports the non-finite derivative.
    for (int i = 0; i < 10; ++i) dx[i] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double forward = -dynamics_.parameters().rear_wheel_radius * (s[2] + s[4]);
  dx[kX] = forward * std::cos(x[kYaw]);
  dx[kY] = forward * std::sin(x[kYaw]);
  dx[kYaw] = s[0];
  dx[kLean] = u[0];
  dx[kSteer] = u[1];
  dx[kRearWheelAngle] = u[2];
  dx[kFrontWheelAngle] = s[5];
  dx[kLeanRate] = acceleration[0];
  dx[kSteerRate] = acceleration[1];
  dx[kRearWheelRate] = acceleration[2];
}

void BicycleWhipple::calc_zero_crossings(const Context& context) const {
  // Upright: the margin to the ground, falling through zero as the bicycle lands on its side.
  context.zero_crossings()[0] = fallen(context) ? 1.0 : lean_stop_ - std::abs(context.state()[kLean]);
}

void BicycleWhipple::fall(double* x) const {
  x[kLean] = std::copysign(lean_stop_, x[kLean]);
  x[kLeanRate] = x[kSteerRate] = x[kRearWheelRate] = 0.0;
}

void BicycleWhipple::on_zero_crossing(const Context& context, int /*index*/, int direction) const {
  if (direction > 0 || fallen(context)) return;
  fall(context.reset_state());
  context.modes()[0] = kFallen;
}

void BicycleWhipple::update_modes(const Context& context) const {
  // A fixed step notices the ground at the end of the step that passed it.
  if (!has_stop() || fallen(context)) return;
  double* x = context.reset_state();
  if (std::abs(x[kLean]) >= lean_stop_) {
    fall(x);
    context.modes()[0] = kFallen;
  }
}

std::string BicycleWhipple::initial_state_problem(const Eigen::VectorXd& x0) const {
  if (has_stop() && std::abs(x0[kLean]) >= lean_stop_)
    return "the initial lean lies on or beyond 'lean_stop' (" + std::to_string(lean_stop_) + " rad): it starts on the ground";
  return {};
}

double BicycleWhipple::turn_radius(double lean, double steer) const {
  const BicycleGeometry g = dynamics_.geometry(lean, steer);
  if (!g.converged) return std::numeric_limits<double>::quiet_NaN();
  const BicycleVelocities v = dynamics_.velocities(g, Eigen::Vector3d(0, 0, -1));  // rolling forward
  if (v.speeds[0] == 0.0) return std::numeric_limits<double>::infinity();
  return dynamics_.forward_speed(v) / v.speeds[0];
}

Eigen::VectorXd BicycleWhipple::steady_state(double lean, double steer, double speed) const {
  return state_for(dynamics_.parameters(), lean, steer, 0, 0, speed);
}

double BicycleWhipple::forward_speed_of_wheel_rate(double wheel_rate) const {
  return -dynamics_.parameters().rear_wheel_radius * wheel_rate;
}

void register_bicycle_whipple(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"speed", "number", "5", "initial forward speed, m/s (rear wheel rate -speed/r_R)", "m/s"},
      {"lean", "number", "0", "initial lean angle, rad (positive to the right)", "rad"},
      {"steer", "number", "0", "initial steer angle, rad (positive to the right)", "rad"},
      {"lean_rate", "number", "0", "initial lean rate, rad/s", "rad/s"},
      {"steer_rate", "number", "0", "initial steer rate, rad/s", "rad/s"},
      {"x", "number", "0", "initial rear contact x, m", "m"},
      {"y", "number", "0", "initial rear contact y, m (positive to the right)", "m"},
      {"yaw", "number", "0", "initial heading, rad (positive turning right)", "rad"},
      {"lean_stop", "number", "none", "|lean| at which the bicycle lies on its side and stops, rad in (0, pi/2)", "rad"}};
  for (ParameterDoc& doc : bicycle_parameter_docs()) parameters.push_back(std::move(doc));
  registry.add(
      {"bicycle_whipple", "plants",
       "Nonlinear Whipple bicycle: four rigid bodies, knife-edge wheels rolling without slip (benchmark defaults).",
       {{"lean_torque", "1", "lean torque on the rear frame about the heading axis, N m", "N*m"},
        {"steer_torque", "1", "steer torque between front and rear frames, N m", "N*m"},
        {"drive_torque", "1", "torque from the rear frame on the rear wheel, positive forward, N m", "N*m"}},
       {{"state", "4", "[lean, steer, lean rate, steer rate]", "rad, rad, rad/s, rad/s"},
        {"lean", "1", "rad", "rad"}, {"steer", "1", "rad", "rad"}, {"lean_rate", "1", "rad/s", "rad/s"},
        {"steer_rate", "1", "rad/s", "rad/s"},
        {"yaw", "1", "heading, rad", "rad"}, {"yaw_rate", "1", "rad/s", "rad/s"}, {"pitch", "1", "rear frame pitch, rad", "rad"},
        {"rear_wheel_rate", "1", "relative to the rear frame, rad/s (negative rolling forward)", "rad/s"},
        {"forward_speed", "1", "rear contact speed along the heading, m/s", "m/s"},
        {"energy", "1", "kinetic plus potential energy, J", "J"},
        {"rear_contact", "2", "[x, y] of the rear contact point, m", "m"},
        {"front_contact", "2", "[x, y] of the front contact point, m", "m"}},
       parameters,
       "Kane's equations M(q) u' = f(q, u) + [lean torque, steer torque, -drive torque], "
       "u = [lean rate, steer rate, rear wheel rate]; rolling without slip; pitch from the front contact"},
      [](const BlockParameters& p) {
        const BicycleParameters bicycle = read_bicycle_parameters(p);
        Eigen::Matrix<double, 10, 1> x0 =
            BicycleWhipple::state_for(bicycle, p.number("lean", 0), p.number("steer", 0), p.number("lean_rate", 0),
                                          p.number("steer_rate", 0), p.number("speed", 5.0));
        x0[BicycleWhipple::kX] = p.number("x", 0);
        x0[BicycleWhipple::kY] = p.number("y", 0);
        x0[BicycleWhipple::kYaw] = p.number("yaw", 0);
        const double lean_stop = p.number("lean_stop", std::numeric_limits<double>::infinity());
        if (p.has("lean_stop") && !(lean_stop > 0 && lean_stop < M_PI / 2))
          p.fail("lean_stop", "'lean_stop' must lie within (0, pi/2) rad: the bicycle lies on its side before it is flat");
        if (std::abs(x0[BicycleWhipple::kLean]) >= lean_stop)
          p.fail("lean", "the initial lean lies on or beyond 'lean_stop': the bicycle would start on the ground");
        return std::make_unique<BicycleWhipple>(bicycle, x0, lean_stop);
      });
}

}  // namespace rigflow
