#include "blocks/plants/bicycle_kinematics.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

namespace rigflow {
namespace {

const Eigen::Vector3d kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);  // z points down

Eigen::Matrix3d rotation_x(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Eigen::Matrix3d rotation_y(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Eigen::Matrix3d planar_inertia(double xx, double yy, double zz, double xz) {
  Eigen::Matrix3d inertia;
  inertia << xx, 0, xz, 0, yy, 0, xz, 0, zz;
  return inertia;
}

// Step of the central differences along the lean-steer direction of motion (rad). With the
// fourth-order stencil the truncation error is ~h^4/30 ~ 3e-14 and rounding ~1e-16/h ~ 1e-13.
constexpr double kDifferenceStep = 1e-3;

}  // namespace

BicycleDynamics::BicycleDynamics(const BicycleParameters& parameters) : p_(parameters) {
  p_.validate();
  mass_[0] = p_.rear_wheel_mass;
  mass_[1] = p_.rear_body_mass;
  mass_[2] = p_.front_frame_mass;
  mass_[3] = p_.front_wheel_mass;
  inertia_[0] = planar_inertia(p_.rear_wheel_inertia_xx, p_.rear_wheel_inertia_yy, p_.rear_wheel_inertia_xx, 0);
  inertia_[1] = planar_inertia(p_.rear_body_inertia_xx, p_.rear_body_inertia_yy, p_.rear_body_inertia_zz,
                               p_.rear_body_inertia_xz);
  inertia_[2] = planar_inertia(p_.front_frame_inertia_xx, p_.front_frame_inertia_yy, p_.front_frame_inertia_zz,
                               p_.front_frame_inertia_xz);
  inertia_[3] = planar_inertia(p_.front_wheel_inertia_xx, p_.front_wheel_inertia_yy, p_.front_wheel_inertia_xx, 0);
  // Points of the reference configuration (upright, straight, both contacts on the ground).
  rear_center_reference_ = Eigen::Vector3d(0, 0, -p_.rear_wheel_radius);
  rear_body_reference_ = Eigen::Vector3d(p_.rear_body_x, 0, p_.rear_body_z);
  // The steer axis meets the ground the trail ahead of the front contact; tilted back by lambda.
  steer_point_reference_ = Eigen::Vector3d(p_.wheelbase + p_.trail, 0, 0);
  steer_axis_reference_ = Eigen::Vector3d(std::sin(p_.steer_axis_tilt), 0, std::cos(p_.steer_axis_tilt));
  front_body_reference_ = Eigen::Vector3d(p_.front_frame_x, 0, p_.front_frame_z);
  front_center_reference_ = Eigen::Vector3d(p_.wheelbase, 0, -p_.front_wheel_radius);
}

Eigen::Vector3d BicycleDynamics::front_contact_of(const Eigen::Matrix3d& front_frame,
                                                  const Eigen::Vector3d& front_center) const {
  // The lowest point of the wheel's rim: from the centre, along the direction in the wheel's
  // plane that points most downward.
  const Eigen::Vector3d axle = front_frame * kY;
  const Eigen::Vector3d down = kZ - axle.z() * axle;
  return front_center + p_.front_wheel_radius * down.normalized();
}

void BicycleDynamics::place(double lean, double pitch, double steer, BicycleGeometry* g) const {
  g->lean = lean;
  g->pitch = pitch;
  g->steer = steer;
  g->lean_frame = rotation_x(lean);
  g->rear_frame = g->lean_frame * rotation_y(pitch);
  g->front_frame = g->rear_frame * Eigen::AngleAxisd(steer, steer_axis_reference_).toRotationMatrix();
  g->rear_center = g->lean_frame * rear_center_reference_;
  g->rear_body = g->rear_center + g->rear_frame * (rear_body_reference_ - rear_center_reference_);
  g->steer_point = g->rear_center + g->rear_frame * (steer_point_reference_ - rear_center_reference_);
  g->front_body = g->steer_point + g->front_frame * (front_body_reference_ - steer_point_reference_);
  g->front_center = g->steer_point + g->front_frame * (front_center_reference_ - steer_point_reference_);
  g->front_contact = front_contact_of(g->front_frame, g->front_center);
  g->steer_axis = g->rear_frame * steer_axis_reference_;
  g->rear_axle = g->lean_frame * kY;
  g->front_axle = g->front_frame * kY;
}

BicycleGeometry BicycleDynamics::geometry(double lean, double steer) const {
  BicycleGeometry g;
  double pitch = 0.0;
  g.converged = false;
  for (int iteration = 0; iteration < 40; ++iteration) {
    place(lean, pitch, steer, &g);
    // d(contact height)/d(pitch): the contact is the rim's lowest point, so its height changes
    // like that of the material point there, rotated about the rear axle.
    const double slope = g.rear_axle.cross(g.front_contact - g.rear_center).z();
    if (!(std::abs(slope) > 1e-12)) break;
    const double step = g.front_contact.z() / slope;
    pitch -= step;
    if (std::abs(step) < 1e-15 * (1.0 + std::abs(pitch))) {
      g.converged = true;
      break;
    }
    if (std::abs(step) < 1e-11) {  // quadratic convergence: one more step reaches rounding
      place(lean, pitch, steer, &g);
      const double last = g.front_contact.z() / g.rear_axle.cross(g.front_contact - g.rear_center).z();
      pitch -= last;
      g.converged = std::isfinite(pitch);
      break;
    }
  }
  place(lean, pitch, steer, &g);
  return g;
}

void BicycleDynamics::body_velocities(const BicycleGeometry& g, const Eigen::Matrix<double, 6, 1>& s,
                                      BicycleVelocities* out, Eigen::Vector3d* front_contact_velocity) const {
  const Eigen::Vector3d lean_frame_rate = s[0] * kZ + s[1] * kX;
  const Eigen::Vector3d rear_frame_rate = lean_frame_rate + s[2] * g.rear_axle;
  const Eigen::Vector3d rear_wheel_rate = rear_frame_rate + s[4] * g.rear_axle;
  const Eigen::Vector3d front_frame_rate = rear_frame_rate + s[3] * g.steer_axis;
  const Eigen::Vector3d front_wheel_rate = front_frame_rate + s[5] * g.front_axle;
  // The rear wheel's material point at the contact is at rest (rolling without slip).
  const Eigen::Vector3d rear_center_velocity = rear_wheel_rate.cross(g.rear_center);
  const Eigen::Vector3d steer_point_velocity =
      rear_center_velocity + rear_frame_rate.cross(g.steer_point - g.rear_center);
  out->speeds = s;
  out->angular[0] = rear_wheel_rate;
  out->angular[1] = rear_frame_rate;
  out->angular[2] = front_frame_rate;
  out->angular[3] = front_wheel_rate;
  out->linear[0] = rear_center_velocity;
  out->linear[1] = rear_center_velocity + rear_frame_rate.cross(g.rear_body - g.rear_center);
  out->linear[2] = steer_point_velocity + front_frame_rate.cross(g.front_body - g.steer_point);
  out->linear[3] = steer_point_velocity + front_frame_rate.cross(g.front_center - g.steer_point);
  *front_contact_velocity = out->linear[3] + front_wheel_rate.cross(g.front_contact - g.front_center);
}

BicycleVelocities BicycleDynamics::velocities(const BicycleGeometry& g, const Eigen::Vector3d& u) const {
  // The front contact's velocity is linear in the six speeds: one column per speed.
  static constexpr int kDependent[3] = {0, 2, 5}, kIndependent[3] = {1, 3, 4};
  BicycleVelocities scratch;
  Eigen::Matrix3d dependent_columns;
  Eigen::Vector3d independent_part = Eigen::Vector3d::Zero(), column;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix<double, 6, 1> unit = Eigen::Matrix<double, 6, 1>::Zero();
    unit[kDependent[k]] = 1.0;
    body_velocities(g, unit, &scratch, &column);
    dependent_columns.col(k) = column;
    unit.setZero();
    unit[kIndependent[k]] = 1.0;
    body_velocities(g, unit, &scratch, &column);
    independent_part += u[k] * column;
  }
  const Eigen::Vector3d dependent = dependent_columns.partialPivLu().solve(-independent_part);
  Eigen::Matrix<double, 6, 1> s;
  s << dependent[0], u[0], dependent[1], u[1], u[2], dependent[2];
  BicycleVelocities result;
  body_velocities(g, s, &result, &column);
  return result;
}

bool BicycleDynamics::accelerations(double lean, double steer, const Eigen::Vector3d& u,
                                    const Eigen::Vector3d& inputs, Eigen::Vector3d* acceleration,
                                    Eigen::Matrix<double, 6, 1>* speeds) const {
  const BicycleGeometry g = geometry(lean, steer);
  if (!g.converged) return false;
  // Partial velocities: the bodies' velocities per unit independent speed.
  Eigen::Matrix3d partial_linear[4], partial_angular[4];
  for (int j = 0; j < 3; ++j) {
    const BicycleVelocities unit = velocities(g, Eigen::Vector3d::Unit(j));
    for (int i = 0; i < 4; ++i) {
      partial_linear[i].col(j) = unit.linear[i];
      partial_angular[i].col(j) = unit.angular[i];
    }
  }
  const BicycleVelocities now = velocities(g, u);
  *speeds = now.speeds;
  // Accelerations at u' = 0: d/dt of the velocities with u held, along the motion of lean and
  // steer (the configuration they depend on), plus the turning of the yaw frame.
  Eigen::Vector3d linear_rate[4], angular_rate[4];
  for (int i = 0; i < 4; ++i) {
    linear_rate[i].setZero();
    angular_rate[i].setZero();
  }
  const double shape_rate = std::hypot(u[0], u[1]);
  if (shape_rate > 0) {
    const double lean_direction = u[0] / shape_rate, steer_direction = u[1] / shape_rate;
    static constexpr double kOffsets[4] = {-2, -1, 1, 2}, kWeights[4] = {1, -8, 8, -1};
    for (int k = 0; k < 4; ++k) {
      const double h = kOffsets[k] * kDifferenceStep;
      const BicycleGeometry moved = geometry(lean + h * lean_direction, steer + h * steer_direction);
      if (!moved.converged) return false;
      const BicycleVelocities there = velocities(moved, u);
      const double weight = kWeights[k] * shape_rate / (12.0 * kDifferenceStep);
      for (int i = 0; i < 4; ++i) {
        linear_rate[i] += weight * there.linear[i];
        angular_rate[i] += weight * there.angular[i];
      }
    }
  }
  const Eigen::Vector3d yaw_rate = now.speeds[0] * kZ;
  const Eigen::Matrix3d* orientation[4] = {&g.lean_frame, &g.rear_frame, &g.front_frame, &g.front_frame};
  Eigen::Matrix3d mass_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d forcing(inputs[0], inputs[1], -inputs[2]);  // generalised forces of the inputs
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix3d inertia = *orientation[i] * inertia_[i] * orientation[i]->transpose();
    const Eigen::Vector3d acceleration_rest = linear_rate[i] + yaw_rate.cross(now.linear[i]);
    const Eigen::Vector3d angular_rest = angular_rate[i] + yaw_rate.cross(now.angular[i]);
    mass_matrix.noalias() += mass_[i] * partial_linear[i].transpose() * partial_linear[i];
    mass_matrix.noalias() += partial_angular[i].transpose() * inertia * partial_angular[i];
    forcing.noalias() += partial_linear[i].transpose() * (mass_[i] * (p_.gravity * kZ - acceleration_rest));
    forcing.noalias() -= partial_angular[i].transpose() *
                         (inertia * angular_rest + now.angular[i].cross(inertia * now.angular[i]));
  }
  *acceleration = mass_matrix.ldlt().solve(forcing);
  return acceleration->allFinite();
}

double BicycleDynamics::energy(const BicycleGeometry& g, const BicycleVelocities& v) const {
  const Eigen::Matrix3d* orientation[4] = {&g.lean_frame, &g.rear_frame, &g.front_frame, &g.front_frame};
  const double height[4] = {-g.rear_center.z(), -g.rear_body.z(), -g.front_body.z(), -g.front_center.z()};
  double total = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix3d inertia = *orientation[i] * inertia_[i] * orientation[i]->transpose();
    total += 0.5 * mass_[i] * v.linear[i].squaredNorm() + 0.5 * v.angular[i].dot(inertia * v.angular[i]) +
             mass_[i] * p_.gravity * height[i];
  }
  return total;
}

double BicycleDynamics::forward_speed(const BicycleVelocities& v) const {
  // The rear contact moves along the heading at -r_R (pitch rate + rear wheel rate).
  return -p_.rear_wheel_radius * (v.speeds[2] + v.speeds[4]);
}

}  // namespace rigflow
