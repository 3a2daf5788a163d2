#include "blocks/plants/bicycle_parameters.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace rigflow {
namespace {

// One entry per parameter: its YAML key, the member it sets and what it means.
struct ParameterField {
  const char* key;
  double BicycleParameters::*member;
  const char* description;
  const char* dimension;  // ParameterDoc::dimension
};

const std::vector<ParameterField>& parameter_fields() {
  static const std::vector<ParameterField> fields = {
      {"wheelbase", &BicycleParameters::wheelbase, "w: distance between the wheel contact points, m", "m"},
      {"trail", &BicycleParameters::trail, "c: trail, m", "m"},
      {"steer_axis_tilt", &BicycleParameters::steer_axis_tilt, "lambda: steer axis tilt from the vertical, rad", "rad"},
      {"gravity", &BicycleParameters::gravity, "g: gravitational acceleration, m/s^2", "m/s^2"},
      {"rear_wheel_radius", &BicycleParameters::rear_wheel_radius, "r_R, m", "m"},
      {"rear_wheel_mass", &BicycleParameters::rear_wheel_mass, "m_R, kg", "kg"},
      {"rear_wheel_inertia_xx", &BicycleParameters::rear_wheel_inertia_xx, "I_Rxx = I_Rzz, kg m^2", "kg*m^2"},
      {"rear_wheel_inertia_yy", &BicycleParameters::rear_wheel_inertia_yy, "I_Ryy (axle), kg m^2", "kg*m^2"},
      {"rear_body_x", &BicycleParameters::rear_body_x, "x_B: rear body centre of mass, m", "m"},
      {"rear_body_z", &BicycleParameters::rear_body_z, "z_B: rear body centre of mass (z down), m", "m"},
      {"rear_body_mass", &BicycleParameters::rear_body_mass, "m_B, kg", "kg"},
      {"rear_body_inertia_xx", &BicycleParameters::rear_body_inertia_xx, "I_Bxx, kg m^2", "kg*m^2"},
      {"rear_body_inertia_yy", &BicycleParameters::rear_body_inertia_yy, "I_Byy, kg m^2", "kg*m^2"},
      {"rear_body_inertia_zz", &BicycleParameters::rear_body_inertia_zz, "I_Bzz, kg m^2", "kg*m^2"},
      {"rear_body_inertia_xz", &BicycleParameters::rear_body_inertia_xz, "I_Bxz, kg m^2", "kg*m^2"},
      {"front_frame_x", &BicycleParameters::front_frame_x, "x_H: handlebar and fork centre of mass, m", "m"},
      {"front_frame_z", &BicycleParameters::front_frame_z, "z_H, m", "m"},
      {"front_frame_mass", &BicycleParameters::front_frame_mass, "m_H, kg", "kg"},
      {"front_frame_inertia_xx", &BicycleParameters::front_frame_inertia_xx, "I_Hxx, kg m^2", "kg*m^2"},
      {"front_frame_inertia_yy", &BicycleParameters::front_frame_inertia_yy, "I_Hyy, kg m^2", "kg*m^2"},
      {"front_frame_inertia_zz", &BicycleParameters::front_frame_inertia_zz, "I_Hzz, kg m^2", "kg*m^2"},
      {"front_frame_inertia_xz", &BicycleParameters::front_frame_inertia_xz, "I_Hxz, kg m^2", "kg*m^2"},
      {"front_wheel_radius", &BicycleParameters::front_wheel_radius, "r_F, m", "m"},
      {"front_wheel_mass", &BicycleParameters::front_wheel_mass, "m_F, kg", "kg"},
      {"front_wheel_inertia_xx", &BicycleParameters::front_wheel_inertia_xx, "I_Fxx = I_Fzz, kg m^2", "kg*m^2"},
      {"front_wheel_inertia_yy", &BicycleParameters::front_wheel_inertia_yy, "I_Fyy (axle), kg m^2", "kg*m^2"},
  };
  return fields;
}

std::string format_default(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

// A body's inertia in the x-z plane must be positive definite (I_xx I_zz > I_xz^2).
void require_inertia(double xx, double yy, double zz, double xz, const std::string& body) {
  require(xx > 0 && yy > 0 && zz > 0 && xx * zz > xz * xz,
          "the inertia tensor of the " + body + " must be positive definite");
}

}  // namespace

void BicycleParameters::validate() const {
  require(wheelbase > 0, "'wheelbase' must be positive");
  require(std::abs(steer_axis_tilt) < M_PI / 2, "'steer_axis_tilt' must lie within (-90, 90) degrees");
  require(gravity >= 0, "'gravity' must not be negative");
  require(rear_wheel_radius > 0 && front_wheel_radius > 0, "wheel radii must be positive");
  require(rear_wheel_mass > 0 && rear_body_mass > 0 && front_frame_mass > 0 && front_wheel_mass > 0,
          "masses must be positive");
  require_inertia(rear_wheel_inertia_xx, rear_wheel_inertia_yy, rear_wheel_inertia_xx, 0, "rear wheel");
  require_inertia(front_wheel_inertia_xx, front_wheel_inertia_yy, front_wheel_inertia_xx, 0, "front wheel");
  require_inertia(rear_body_inertia_xx, rear_body_inertia_yy, rear_body_inertia_zz, rear_body_inertia_xz,
                  "rear body");
  require_inertia(front_frame_inertia_xx, front_frame_inertia_yy, front_frame_inertia_zz,
                  front_frame_inertia_xz, "front frame");
}

std::vector<ParameterDoc> bicycle_parameter_docs() {
  const BicycleParameters defaults;
  std::vector<ParameterDoc> docs;
  for (const ParameterField& field : parameter_fields())
    docs.push_back({field.key, "number", format_default(defaults.*field.member),
                    std::string(field.description) + " (benchmark default)", field.dimension});
  return docs;
}

BicycleParameters read_bicycle_parameters(const BlockParameters& parameters) {
  BicycleParameters result;
  for (const ParameterField& field : parameter_fields())
    result.*field.member = parameters.number(field.key, result.*field.member);
  return result;
}

BenchmarkMatrices benchmark_matrices(const BicycleParameters& p) {
  const double w = p.wheelbase, c = p.trail, lambda = p.steer_axis_tilt;
  const double r_r = p.rear_wheel_radius, r_f = p.front_wheel_radius;
  const double m_r = p.rear_wheel_mass, m_b = p.rear_body_mass, m_h = p.front_frame_mass,
               m_f = p.front_wheel_mass;
  const double x_b = p.rear_body_x, z_b = p.rear_body_z, x_h = p.front_frame_x, z_h = p.front_frame_z;
  const double sin_l = std::sin(lambda), cos_l = std::cos(lambda);

  // The whole bicycle: mass, centre of mass and inertia about the rear contact point (A1-A6).
  const double total_mass = m_r + m_b + m_h + m_f;
  const double total_x = (x_b * m_b + x_h * m_h + w * m_f) / total_mass;
  const double total_z = (-r_r * m_r + z_b * m_b + z_h * m_h - r_f * m_f) / total_mass;
  const double total_xx = p.rear_wheel_inertia_xx + p.rear_body_inertia_xx + p.front_frame_inertia_xx +
                          p.front_wheel_inertia_xx + m_r * r_r * r_r + m_b * z_b * z_b + m_h * z_h * z_h +
                          m_f * r_f * r_f;
  const double total_xz =
      p.rear_body_inertia_xz + p.front_frame_inertia_xz - m_b * x_b * z_b - m_h * x_h * z_h + m_f * w * r_f;
  // Wheels are axisymmetric: I_zz = I_xx.
  const double total_zz = p.rear_wheel_inertia_xx + p.rear_body_inertia_zz + p.front_frame_inertia_zz +
                          p.front_wheel_inertia_xx + m_b * x_b * x_b + m_h * x_h * x_h + m_f * w * w;

  // The front assembly (handlebar and fork with the front wheel) about its own centre of mass (A7-A11).
  const double front_mass = m_h + m_f;
  const double front_x = (x_h * m_h + w * m_f) / front_mass;
  const double front_z = (z_h * m_h - r_f * m_f) / front_mass;
  const double front_xx = p.front_frame_inertia_xx + p.front_wheel_inertia_xx +
                          m_h * (z_h - front_z) * (z_h - front_z) + m_f * (r_f + front_z) * (r_f + front_z);
  const double front_xz = p.front_frame_inertia_xz - m_h * (x_h - front_x) * (z_h - front_z) +
                          m_f * (w - front_x) * (r_f + front_z);
  const double front_zz = p.front_frame_inertia_zz + p.front_wheel_inertia_xx +
                          m_h * (x_h - front_x) * (x_h - front_x) + m_f * (w - front_x) * (w - front_x);

  // Steer-axis quantities (A12-A15): perpendicular distance of the front centre of mass ahead of
  // the steer axis, and the front assembly's inertia about the steer axis and its products.
  const double front_offset = (front_x - w - c) * cos_l - front_z * sin_l;  // u_A
  const double front_ll = front_mass * front_offset * front_offset + front_xx * sin_l * sin_l +
                          2 * front_xz * sin_l * cos_l + front_zz * cos_l * cos_l;
  const double front_lx = -front_mass * front_offset * front_z + front_xx * sin_l + front_xz * cos_l;
  const double front_lz = front_mass * front_offset * front_x + front_xz * sin_l + front_zz * cos_l;
  const double trail_ratio = c / w * cos_l;  // mu

  // Gyrostatic coefficients (A16-A19).
  const double rear_gyro = p.rear_wheel_inertia_yy / r_r;   // S_R
  const double front_gyro = p.front_wheel_inertia_yy / r_f;  // S_F
  const double total_gyro = rear_gyro + front_gyro;           // S_T
  const double static_moment = front_mass * front_offset + trail_ratio * total_mass * total_x;  // S_A

  BenchmarkMatrices m;
  m.mass << total_xx, front_lx + trail_ratio * total_xz, front_lx + trail_ratio * total_xz,
      front_ll + 2 * trail_ratio * front_lz + trail_ratio * trail_ratio * total_zz;
  m.gravity_stiffness << total_mass * total_z, -static_moment, -static_moment, -static_moment * sin_l;
  m.speed_stiffness << 0, (total_gyro - total_mass * total_z) * cos_l / w, 0,
      (static_moment + front_gyro * sin_l) * cos_l / w;
  m.damping << 0, trail_ratio * total_gyro + front_gyro * cos_l + total_xz * cos_l / w - trail_ratio * total_mass * total_z,
      -(trail_ratio * total_gyro + front_gyro * cos_l),
      front_lz * cos_l / w + trail_ratio * (static_moment + total_zz * cos_l / w);
  return m;
}

void benchmark_state_space(const BicycleParameters& parameters, double speed, Eigen::Matrix4d* a,
                           Eigen::Matrix<double, 4, 2>* b) {
  const BenchmarkMatrices m = benchmark_matrices(parameters);
  const Eigen::Matrix2d mass_inverse = m.mass.inverse();
  const Eigen::Matrix2d stiffness = parameters.gravity * m.gravity_stiffness + speed * speed * m.speed_stiffness;
  a->setZero();
  a->block<2, 2>(0, 2).setIdentity();
  a->block<2, 2>(2, 0) = -mass_inverse * stiffness;
  a->block<2, 2>(2, 2) = -mass_inverse * (speed * m.damping);
  b->setZero();
  b->block<2, 2>(2, 0) = mass_inverse;
}

}  // namespace rigflow
