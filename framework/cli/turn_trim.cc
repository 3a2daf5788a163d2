#include "framework/cli/turn_trim.h"

#include <Eigen/Eigenvalues>
#include <fstream>
#include <iostream>

#include "framework/cli/commands.h"
#include "framework/cli/operating_point.h"
#include "framework/control/steady_turn.h"
#include "framework/error.h"

namespace rigflow::cli {
namespace {

constexpr double kDegree = M_PI / 180;

void write_sweep(const TurnTrimOptions& o, const Block& block, double speed) {
  if (!(o.sweep_step_degrees > 0)) throw UserError("--sweep-step must be positive");
  if (!(o.sweep_to_degrees >= 0)) throw UserError("--sweep-to must be zero or positive");
  std::ofstream csv(o.sweep_file);
  if (!csv) throw UserError("--sweep " + o.sweep_file + ": cannot write");
  csv.precision(15);
  csv << turn_sweep_header() << "\n";
  const double direction = o.radius > 0 ? 1.0 : -1.0;
  const int rows = static_cast<int>(std::floor(o.sweep_to_degrees / o.sweep_step_degrees + 1e-9)) + 1;
  for (int row = 0; row < rows; ++row) {
    const double lean = direction * row * o.sweep_step_degrees * kDegree;
    control::TurnPosture p;
    try {
      p = control::hold_posture(block, o.radius, lean, speed);
    } catch (const std::exception& e) {
      throw UserError("--sweep: at lean " + std::to_string(lean / kDegree) + " deg: " + e.what());
    }
    csv << o.radius << "," << speed << "," << p.lean << "," << p.steer << "," << p.lean / kDegree << ","
        << p.steer / kDegree << "," << p.lean_torque << "," << p.steer_torque << "\n";
  }
}

void print_json(const TurnTrimOptions& o, const control::SteadyTurn& turn, const Eigen::VectorXcd& poles) {
  Eigen::MatrixXd pole_pairs(4, 2);
  for (int i = 0; i < 4; ++i) pole_pairs.row(i) << poles[i].real(), poles[i].imag();
  std::cout << "{\"block\": " << json_string(o.block) << ", \"radius\": " << json_number(turn.radius)
            << ", \"speed\": " << json_number(turn.speed) << ", \"lean\": " << json_number(turn.posture.lean)
            << ", \"steer\": " << json_number(turn.posture.steer)
            << ", \"lean_torque\": " << json_number(turn.posture.lean_torque)
            << ", \"steer_torque\": " << json_number(turn.posture.steer_torque)
            << ", \"yaw_rate\": " << json_number(turn.yaw_rate) << ", \"lean_steps\": " << turn.lean_steps
            << ", \"state\": " << json_vector(turn.state) << ", \"A\": " << json_matrix(turn.a)
            << ", \"B\": " << json_matrix(turn.b) << ", \"poles\": " << json_matrix(pole_pairs) << "}\n";
}

void print_text(const TurnTrimOptions& o, const control::SteadyTurn& turn, const Eigen::VectorXcd& poles) {
  const Eigen::IOFormat format(8, 0, ", ", "\n", "    [", "]");
  std::cout << "steady turn of '" << o.block << "': radius " << turn.radius << " m, forward speed " << turn.speed
            << " m/s, yaw rate " << turn.yaw_rate << " rad/s\n"
            << "  optimal posture (lean torque zero; sign change after " << turn.lean_steps
            << " lean steps, refined to 1e-9 rad):\n"
            << "    lean   " << turn.posture.lean << " rad (" << turn.posture.lean / kDegree << " deg)\n"
            << "    steer  " << turn.posture.steer << " rad (" << turn.posture.steer / kDegree << " deg)\n"
            << "    lean torque  " << turn.posture.lean_torque << " N m\n"
            << "    steer torque " << turn.posture.steer_torque << " N m\n"
            << "  linearisation, x = [lean, steer, lean rate, steer rate], u = [lean torque, steer torque]:\n"
            << "  A =\n"
            << turn.a.format(format) << "\n  B =\n"
            << turn.b.format(format) << "\n  poles:";
  for (int i = 0; i < 4; ++i)
    std::cout << " " << poles[i].real() << (poles[i].imag() >= 0 ? "+" : "") << poles[i].imag() << "i";
  std::cout << "\n";
}

}  // namespace

const char* turn_sweep_header() {
  return "turn_radius_m,forward_speed_m_per_s,lean_rad,steer_rad,lean_deg,steer_deg,lean_torque_N_m,"
         "steer_torque_N_m";
}

int run_turn_trim(const TurnTrimOptions& o) {
  if (!(o.radius != 0 && std::isfinite(o.radius))) throw UserError("--turn-radius must be a non-zero number");
  if (std::isnan(o.speed) == std::isnan(o.wheel_rate))
    throw UserError("with --turn-radius give exactly one of --speed and --wheel-rate");
  if (!(o.lean_step_degrees > 0)) throw UserError("--lean-step must be positive");
  LoadedDiagram loaded = load_for_analysis(o.file);
  const Block& block = loaded.compiled->diagram().block(find_block(*loaded.compiled, o.block));
  const auto* plant = dynamic_cast<const control::SteadyTurnPlant*>(&block);
  if (!plant) throw UserError("--block " + o.block + ": a " + block.type_name() + " block has no steady turns");
  const double speed = std::isnan(o.speed) ? plant->forward_speed_of_wheel_rate(o.wheel_rate) : o.speed;
  if (!(speed > 0) || !std::isfinite(speed)) throw UserError("the forward speed must be positive");

  if (!o.sweep_file.empty()) write_sweep(o, block, speed);
  control::SteadyTurnOptions options;
  options.lean_step = o.lean_step_degrees * kDegree;
  control::SteadyTurn turn;
  try {
    turn = control::optimal_posture_turn(block, o.radius, speed, options);
  } catch (const std::exception& e) {
    throw UserError(std::string("no steady turn: ") + e.what());
  }
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::Matrix4d>(turn.a).eigenvalues();
  if (o.json)
    print_json(o, turn, poles);
  else
    print_text(o, turn, poles);
  return 0;
}

}  // namespace rigflow::cli
