// rigflow turn FILE --block NAME --radius R --speed V: the optimal-posture steady turn of a
// bicycle block (paper 002, Fig. 2) and the linearisation about it; optionally the posture
// sweep of Figs. 4-5 as CSV. See framework/control/steady_turn.h and docs/bicycle.md.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>

#include "blocks/standard_blocks.h"
#include "framework/block_evaluator.h"
#include "framework/cli/commands.h"
#include "framework/control/steady_turn.h"
#include "framework/diagram.h"
#include "framework/error.h"
#include "framework/loader.h"

namespace rigflow::cli {
namespace {

struct TurnOptions {
  std::string file, block, sweep_file;
  double radius = 0, speed = std::nan(""), wheel_rate = std::nan("");
  double lean_step_degrees = 0.5, sweep_to_degrees = 40, sweep_step_degrees = 1;
  bool json = false;
};

template <class Matrix>
void print_json_matrix(const Matrix& m) {
  std::cout << "[";
  for (int i = 0; i < m.rows(); ++i) {
    std::cout << (i ? ", " : "") << "[";
    for (int j = 0; j < m.cols(); ++j) std::cout << (j ? ", " : "") << json_number(m(i, j));
    std::cout << "]";
  }
  std::cout << "]";
}

int run_turn(const TurnOptions& o) {
  Diagram diagram = build_diagram(load_diagram_file(o.file), standard_registry());
  const int index = diagram.block_index(o.block);
  if (index < 0) throw UserError("--block " + o.block + ": no block of that name in " + o.file);
  const Block& block = diagram.block(index);
  const control::SteadyTurnPlant* plant = dynamic_cast<const control::SteadyTurnPlant*>(&block);
  if (!plant) throw UserError("--block " + o.block + ": a " + block.type_name() + " block has no steady turns");
  if (!(o.radius != 0 && std::isfinite(o.radius))) throw UserError("--radius must be a non-zero number");
  if (std::isnan(o.speed) == std::isnan(o.wheel_rate)) throw UserError("give exactly one of --speed and --wheel-rate");
  const double speed = std::isnan(o.speed) ? plant->forward_speed_of_wheel_rate(o.wheel_rate) : o.speed;
  if (!(speed > 0)) throw UserError("the forward speed must be positive");

  if (!o.sweep_file.empty()) {
    std::ofstream csv(o.sweep_file);
    if (!csv) throw UserError("--sweep " + o.sweep_file + ": cannot write");
    csv.precision(12);
    csv << "lean_deg,steer_deg,lean_torque,steer_torque\n";
    const double direction = o.radius > 0 ? 1.0 : -1.0;
    for (double lean = 0; lean <= o.sweep_to_degrees + 1e-9; lean += o.sweep_step_degrees) {
      const control::TurnPosture p = control::hold_posture(block, o.radius, direction * lean * M_PI / 180, speed);
      csv << p.lean * 180 / M_PI << "," << p.steer * 180 / M_PI << "," << p.lean_torque << "," << p.steer_torque
          << "\n";
    }
  }

  control::SteadyTurnOptions options;
  options.lean_step = o.lean_step_degrees * M_PI / 180;
  control::SteadyTurn turn;
  try {
    turn = control::optimal_posture_turn(block, o.radius, speed, options);
  } catch (const std::exception& e) {
    throw UserError(std::string("no steady turn: ") + e.what());
  }
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::Matrix4d>(turn.a).eigenvalues();
  if (o.json) {
    std::cout << "{\"block\": " << json_string(o.block) << ", \"radius\": " << json_number(turn.radius)
              << ", \"speed\": " << json_number(turn.speed) << ", \"lean\": " << json_number(turn.posture.lean)
              << ", \"steer\": " << json_number(turn.posture.steer)
              << ", \"lean_torque\": " << json_number(turn.posture.lean_torque)
              << ", \"steer_torque\": " << json_number(turn.posture.steer_torque)
              << ", \"yaw_rate\": " << json_number(turn.yaw_rate) << ", \"state\": [";
    for (int i = 0; i < turn.state.size(); ++i) std::cout << (i ? ", " : "") << json_number(turn.state[i]);
    std::cout << "], \"A\": ";
    print_json_matrix(turn.a);
    std::cout << ", \"B\": ";
    print_json_matrix(turn.b);
    std::cout << ", \"poles\": [";
    for (int i = 0; i < 4; ++i)
      std::cout << (i ? ", " : "") << "[" << json_number(poles[i].real()) << ", " << json_number(poles[i].imag()) << "]";
    std::cout << "]}\n";
    return 0;
  }
  const Eigen::IOFormat format(8, 0, ", ", "\n", "    [", "]");
  std::cout << "steady turn of '" << o.block << "': radius " << turn.radius << " m, forward speed " << speed
            << " m/s, yaw rate " << turn.yaw_rate << " rad/s\n"
            << "  optimal posture (lean torque zero):\n"
            << "    lean   " << turn.posture.lean << " rad (" << turn.posture.lean * 180 / M_PI << " deg)\n"
            << "    steer  " << turn.posture.steer << " rad (" << turn.posture.steer * 180 / M_PI << " deg)\n"
            << "    lean torque  " << turn.posture.lean_torque << " N m\n"
            << "    steer torque " << turn.posture.steer_torque << " N m\n"
            << "  linearisation, x = [lean, steer, lean rate, steer rate], u = [lean torque, steer torque]:\n"
            << "  A =\n" << turn.a.format(format) << "\n  B =\n" << turn.b.format(format) << "\n  poles:";
  for (int i = 0; i < 4; ++i) std::cout << " " << poles[i].real() << (poles[i].imag() >= 0 ? "+" : "") << poles[i].imag() << "i";
  std::cout << "\n";
  return 0;
}

}  // namespace

Action add_turn_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("turn", "Optimal-posture steady turn of a bicycle block and its linearisation");
  auto o = std::make_shared<TurnOptions>();
  cmd->add_option("FILE", o->file, "diagram file")->required();
  cmd->add_option("--block", o->block, "the bicycle block")->required();
  cmd->add_option("--radius", o->radius, "turn radius of the rear contact, m (positive turns right)")->required();
  cmd->add_option("--speed", o->speed, "forward speed, m/s");
  cmd->add_option("--wheel-rate", o->wheel_rate, "rear wheel rate, rad/s (instead of --speed; benchmark sign)");
  cmd->add_option("--lean-step", o->lean_step_degrees, "step of the sign-change search, deg (default 0.5)");
  cmd->add_option("--sweep", o->sweep_file, "also write lean, steer and torques against lean as CSV (Figs. 4-5)");
  cmd->add_option("--sweep-to", o->sweep_to_degrees, "largest lean of the sweep, deg (default 40)");
  cmd->add_option("--sweep-step", o->sweep_step_degrees, "lean step of the sweep, deg (default 1)");
  cmd->add_flag("--json", o->json, "machine-readable output");
  return [o]() { return run_turn(*o); };
}

}  // namespace rigflow::cli
