// Kinematics and equations of motion of the nonlinear Whipple bicycle, evaluated numerically
// (used by the bicycle_whipple block and by steady-turn analysis). See docs/bicycle.md.
//
// Frames: a yaw frame with x along the heading, y to the right, z down, origin at the rear
// contact point (the dynamics do not depend on position or heading). The rear frame is rotated
// from it by lean (about x) then pitch (about the leaned y axis); the front frame by steer
// about the steer axis. Pitch follows from lean and steer through the front wheel's ground
// contact (a holonomic constraint, solved by Newton's method).
// Speeds: s = [yaw rate, lean rate, pitch rate, steer rate, rear wheel rate, front wheel rate]
// (wheel rates relative to their frames). Rolling of the rear wheel is built in; rolling of
// the front wheel (three equations) gives the dependent speeds [yaw, pitch, front wheel] from
// the independent ones u = [lean rate, steer rate, rear wheel rate]. Kane's equations
// M(q) u' = f(q, u) + [lean torque, steer torque, -drive torque] follow numerically.
// Nothing here allocates.
#pragma once

#include <Eigen/Core>

#include "blocks/plants/bicycle_parameters.h"

namespace rigflow {

struct BicycleGeometry {
  double lean = 0, steer = 0, pitch = 0;
  Eigen::Matrix3d lean_frame, rear_frame, front_frame;  // orientations in the yaw frame
  Eigen::Vector3d rear_center, rear_body, steer_point, front_body, front_center, front_contact;
  Eigen::Vector3d steer_axis, rear_axle, front_axle;  // unit vectors
  bool converged = false;  // whether the contact constraint could be solved
};

// Velocities of the four bodies: 0 rear wheel, 1 rear body, 2 front frame, 3 front wheel.
struct BicycleVelocities {
  Eigen::Vector3d linear[4];   // of the centres of mass
  Eigen::Vector3d angular[4];
  Eigen::Matrix<double, 6, 1> speeds;  // s, all six
};

class BicycleDynamics {
 public:
  explicit BicycleDynamics(const BicycleParameters& parameters);
  const BicycleParameters& parameters() const { return p_; }

  // Pitch from the front wheel's contact with the ground, then every point and axis.
  BicycleGeometry geometry(double lean, double steer) const;
  // The six speeds and the bodies' velocities for independent speeds u (rolling imposed).
  BicycleVelocities velocities(const BicycleGeometry& geometry, const Eigen::Vector3d& u) const;
  // u' for inputs [lean torque, steer torque, drive torque] (drive positive forward).
  // Also returns the six speeds. Returns false if the configuration is not physical.
  bool accelerations(double lean, double steer, const Eigen::Vector3d& u, const Eigen::Vector3d& inputs,
                     Eigen::Vector3d* acceleration, Eigen::Matrix<double, 6, 1>* speeds) const;
  // Kinetic plus potential energy (zero potential with every centre of mass on the ground).
  double energy(const BicycleGeometry& geometry, const BicycleVelocities& velocities) const;
  // Forward speed of the rear contact point along the heading.
  double forward_speed(const BicycleVelocities& velocities) const;

 private:
  Eigen::Vector3d front_contact_of(const Eigen::Matrix3d& front_frame, const Eigen::Vector3d& front_center) const;
  void place(double lean, double pitch, double steer, BicycleGeometry* g) const;
  // Velocities for all six speeds given, no constraint applied.
  void body_velocities(const BicycleGeometry& g, const Eigen::Matrix<double, 6, 1>& s, BicycleVelocities* out,
                       Eigen::Vector3d* front_contact_velocity) const;

  BicycleParameters p_;
  double mass_[4];
  Eigen::Matrix3d inertia_[4];  // in body axes of the reference configuration
  Eigen::Vector3d rear_center_reference_, rear_body_reference_, steer_point_reference_, front_body_reference_,
      front_center_reference_, steer_axis_reference_;
};

}  // namespace rigflow
