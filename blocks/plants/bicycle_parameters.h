// The parameters of the Whipple bicycle model and the benchmark's linearised coefficient matrices.
//   Defaults: the benchmark bicycle of Meijaard, Papadopoulos, Ruina and Schwab (2007),
//   Proc. R. Soc. A 463:1955, Table 1 (SI units, axes of the reference configuration: x forward,
//   y to the right, z down, origin at the rear contact point).
//   Bodies: rear wheel R, rear body and frame B (with rider), front handlebar and fork H,
//   front wheel F. Wheels are axisymmetric (I_xx = I_zz).
//   benchmark_matrices() evaluates the closed-form expressions of the paper's Appendix A:
//     M q'' + v C1 q' + (g K0 + v^2 K2) q = f,   q = [lean, steer], f = [lean torque, steer torque].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

struct BicycleParameters {
  double wheelbase = 1.02;                 // w
  double trail = 0.08;                     // c
  double steer_axis_tilt = 0.31415926535897932;  // lambda = pi/10, from the vertical
  double gravity = 9.81;                   // g
  double rear_wheel_radius = 0.3;          // r_R
  double rear_wheel_mass = 2.0;            // m_R
  double rear_wheel_inertia_xx = 0.0603;   // I_Rxx = I_Rzz
  double rear_wheel_inertia_yy = 0.12;     // I_Ryy (about the axle)
  double rear_body_x = 0.3;                // x_B
  double rear_body_z = -0.9;               // z_B
  double rear_body_mass = 85.0;            // m_B
  double rear_body_inertia_xx = 9.2;
  double rear_body_inertia_yy = 11.0;
  double rear_body_inertia_zz = 2.8;
  double rear_body_inertia_xz = 2.4;
  double front_frame_x = 0.9;              // x_H
  double front_frame_z = -0.7;             // z_H
  double front_frame_mass = 4.0;           // m_H
  double front_frame_inertia_xx = 0.05892;
  double front_frame_inertia_yy = 0.06;
  double front_frame_inertia_zz = 0.00708;
  double front_frame_inertia_xz = -0.00756;
  double front_wheel_radius = 0.35;        // r_F
  double front_wheel_mass = 3.0;           // m_F
  double front_wheel_inertia_xx = 0.1405;  // I_Fxx = I_Fzz
  double front_wheel_inertia_yy = 0.28;    // I_Fyy (about the axle)

  // Throws std::invalid_argument on a physically meaningless set (non-positive masses or
  // radii, inertia tensors that are not positive definite, a steer axis tilted 90 degrees or more).
  void validate() const;
};

// The documentation of every parameter (name, default, meaning), to append to a block's docs.
std::vector<ParameterDoc> bicycle_parameter_docs();
// Reads the parameters a block's YAML gives, falling back to the benchmark values.
BicycleParameters read_bicycle_parameters(const BlockParameters& parameters);

struct BenchmarkMatrices {
  Eigen::Matrix2d mass;           // M
  Eigen::Matrix2d damping;        // C1 (multiplied by v)
  Eigen::Matrix2d gravity_stiffness;  // K0 (multiplied by g)
  Eigen::Matrix2d speed_stiffness;    // K2 (multiplied by v^2)
};

// Meijaard et al. 2007, Appendix A, computed from the parameters.
BenchmarkMatrices benchmark_matrices(const BicycleParameters& parameters);

// The first-order form x' = A x + B u of the benchmark equations at speed v,
// x = [lean, steer, lean rate, steer rate], u = [lean torque, steer torque].
void benchmark_state_space(const BicycleParameters& parameters, double speed, Eigen::Matrix4d* a,
                           Eigen::Matrix<double, 4, 2>* b);

}  // namespace rigflow
