// `rigflow trim --turn-radius` end to end (paper 002, Fig. 2 and Figs. 4-5): the CSV sweep is
// checked against the nonlinear model itself, not against the code that wrote it: each checked
// row's lean, steer and torques, simulated, keep lean and steer still (the torques do make the
// accelerations vanish) and move the rear contact on a circle of the requested radius (the
// steer does give R); the zero crossing of the lean torque column, interpolated, agrees with
// the optimal posture that trim prints. Then the command's errors.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/support/csv_table.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

constexpr double kDegree = M_PI / 180;

double json_value(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// Simulates the free nonlinear bicycle from a posture with constant torques for 0.3 s; returns
// the largest drift of lean and steer (rad) and of the rear contact's distance from the
// centre (0, radius) of the circle it should follow, relative to the radius.
std::pair<double, double> simulated_drift(double speed, double radius, double lean, double steer, double lean_torque,
                                          double steer_torque) {
  ResultTable table = simulate_text(
      "rigflow: 1\nname: posture\nblocks:\n  zero: {type: constant, value: 0}\n"
      "  lean_torque: {type: constant, value: " + number(lean_torque) + "}\n"
      "  steer_torque: {type: constant, value: " + number(steer_torque) + "}\n"
      "  bike: {type: bicycle_whipple, speed: " + number(speed) + ", lean: " + number(lean) +
      ", steer: " + number(steer) + "}\n"
      "wires:\n  - lean_torque.out -> bike.lean_torque\n  - steer_torque.out -> bike.steer_torque\n"
      "  - zero.out -> bike.drive_torque\nlog: [bike.lean, bike.steer, bike.rear_contact]\n"
      "simulation:\n  t_end: 0.3\n  dt_out: 0.02\n  solver: {method: adams, rtol: 1e-12, atol: 1e-14}\n");
  double posture = 0, circle = 0;
  for (int r = 0; r < table.rows(); ++r) {
    posture = std::max(posture, std::abs(table.value(r, table.column("bike.lean[0]")) - lean));
    posture = std::max(posture, std::abs(table.value(r, table.column("bike.steer[0]")) - steer));
    const double x = table.value(r, table.column("bike.rear_contact[0]"));
    const double y = table.value(r, table.column("bike.rear_contact[1]"));
    circle = std::max(circle, std::abs(std::hypot(x, y - radius) - radius) / radius);
  }
  return {posture, circle};
}

class TurnTrimAtSpeed : public ::testing::TestWithParam<double> {};

TEST_P(TurnTrimAtSpeed, SweepRowsAreSteadyTurnsOfTheNonlinearModel) {
  const double speed = GetParam(), radius = 5.0;
  const std::string csv_path = ::testing::TempDir() + "turn_sweep_" + std::to_string(static_cast<int>(speed)) + ".csv";
  const CommandResult result = run_rigflow("trim " + source_path("diagrams/bicycle_free.yaml") +
                                           " --block bike --turn-radius 5 --speed " + number(speed) +
                                           " --json --sweep " + csv_path + " --sweep-to 40 --sweep-step 1");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv csv = read_csv(csv_path);
  ASSERT_EQ(csv.rows.size(), 41u);
  for (const char* name : {"lean_rad", "steer_rad", "lean_torque_N_m", "steer_torque_N_m", "lean_deg", "steer_deg",
                           "turn_radius_m", "forward_speed_m_per_s"})
    ASSERT_GE(csv.column(name), 0) << "no column " << name;
  const int lean = csv.column("lean_rad"), steer = csv.column("steer_rad");
  const int lean_torque = csv.column("lean_torque_N_m"), steer_torque = csv.column("steer_torque_N_m");
  for (size_t r = 0; r < csv.rows.size(); ++r) {
    EXPECT_NEAR(csv.rows[r][csv.column("lean_deg")], static_cast<double>(r), 1e-9);
    EXPECT_NEAR(csv.rows[r][csv.column("steer_deg")], csv.rows[r][steer] / kDegree, 1e-9);
    EXPECT_EQ(csv.rows[r][csv.column("turn_radius_m")], radius);
    EXPECT_EQ(csv.rows[r][csv.column("forward_speed_m_per_s")], speed);
  }
  for (size_t r = 0; r < csv.rows.size(); r += 8) {
    const auto& row = csv.rows[r];
    const auto [posture, circle] =
        simulated_drift(speed, radius, row[lean], row[steer], row[lean_torque], row[steer_torque]);
    EXPECT_LT(posture, 1e-7) << "lean " << r << " deg: the torques do not hold the posture";
    EXPECT_LT(circle, 1e-7) << "lean " << r << " deg: the steer does not give R = 5 m";
  }
  // The zero crossing of the lean torque, interpolated between rows, is trim's optimal posture.
  double crossing = std::nan("");
  for (size_t r = 1; r < csv.rows.size() && std::isnan(crossing); ++r) {
    const double t0 = csv.rows[r - 1][lean_torque], t1 = csv.rows[r][lean_torque];
    if ((t0 > 0) != (t1 > 0))
      crossing = csv.rows[r - 1][lean] + (csv.rows[r][lean] - csv.rows[r - 1][lean]) * t0 / (t0 - t1);
  }
  ASSERT_FALSE(std::isnan(crossing)) << "the lean torque changes sign within 40 degrees";
  EXPECT_NEAR(crossing, json_value(result.out, "lean"), 0.02 * kDegree);
  EXPECT_LT(std::abs(json_value(result.out, "lean_torque")), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Speeds, TurnTrimAtSpeed, ::testing::Values(3.0, 6.0));

TEST(TurnTrim, WheelRateAndSpeedGiveTheSameTurn) {
  const std::string file = source_path("diagrams/bicycle_free.yaml");
  const CommandResult by_speed = run_rigflow("trim " + file + " --block bike --turn-radius 5 --speed 6 --json");
  // Benchmark sign convention: a wheel rolling forward turns negatively; r_R = 0.3 m.
  const CommandResult by_wheel = run_rigflow("trim " + file + " --block bike --turn-radius 5 --wheel-rate -20 --json");
  ASSERT_EQ(by_speed.exit_code, 0) << by_speed.err;
  ASSERT_EQ(by_wheel.exit_code, 0) << by_wheel.err;
  EXPECT_NEAR(json_value(by_wheel.out, "speed"), 6.0, 1e-12);
  EXPECT_NEAR(json_value(by_wheel.out, "lean"), json_value(by_speed.out, "lean"), 1e-12);
  // The text form names the posture and the matrices.
  const CommandResult text = run_rigflow("trim " + file + " --block bike --turn-radius 5 --speed 6");
  EXPECT_NE(text.out.find("optimal posture"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("B ="), std::string::npos);
}

TEST(TurnTrim, Errors) {
  const std::string file = source_path("diagrams/bicycle_free.yaml");
  CommandResult r = run_rigflow("trim " + file + " --block bike --turn-radius 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block bike --turn-radius 0 --speed 6");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--turn-radius"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block zero --turn-radius 5 --speed 6");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no steady turns"), std::string::npos) << r.err;
  r = run_rigflow("trim " + file + " --block bik --turn-radius 5 --speed 6");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bike"), std::string::npos) << r.err;  // did you mean
  // Options that only make sense together are usage errors.
  EXPECT_EQ(run_rigflow("trim " + file + " --block bike --turn-radius 5 --speed 6 --fix lean=0").exit_code, 2);
  EXPECT_EQ(run_rigflow("trim " + file + " --block bike --speed 6").exit_code, 2);
  EXPECT_EQ(run_rigflow("trim " + file + " --block bike --sweep x.csv").exit_code, 2);
}

}  // namespace
}  // namespace rigflow::testing
