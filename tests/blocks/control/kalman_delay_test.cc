// kalman_filter's `measurement_delay`, checked by a second method. A measurement d samples late
// carries nothing about the last d steps' process noise, so the optimal estimate of x[k] is the
// ordinary filter's estimate of x[k-d] (from the measurements up to y[k-d]) predicted d steps
// ahead with the known inputs:
//   x_hat[k] = Ad^d x_hat0[k-d] + sum_{i<d} Ad^(d-1-i) Bd u[k-d+i].
// The diagram runs both on the same noisy measurement: `delayed` (measurement_delay: 2) and
// `plain` (no delay, fed the input two samples late as well, so it filters x[k-2]). Their steady
// states differ only in the start-up, which decays with the filter's poles.
#include <cmath>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace kalman_delay {

const char* const kModel = "Ad: [[1.02, 0.01], [0, 0.95]], Bd: [[0], [0.01]], C: [[1, 0]], Qn: [1e-6, 1e-4], Rn: 1e-4";

std::string delayed_measurement_diagram() {
  const std::string filter = std::string("{type: kalman_filter, period: 0.01, ") + kModel;
  return "rigflow: 1\nname: kalman_delay\nblocks:\n"
         "  u: {type: sine, amplitude: 1, frequency: 0.7}\n"
         "  w: {type: noise, power: 1e-4, period: 0.01, seed: 3}\n"
         "  pushed: {type: sum, signs: \"++\"}\n"
         "  plant: {type: discrete_state_space, A: [[1.02, 0.01], [0, 0.95]], B: [[0], [0.01]], C: [[1, 0]], "
         "period: 0.01}\n"
         "  v: {type: noise, power: 1e-6, period: 0.01, seed: 4}\n"
         "  measured: {type: sum, signs: \"++\"}\n"
         "  y1: {type: unit_delay, period: 0.01}\n  y2: {type: unit_delay, period: 0.01}\n"
         "  u1: {type: unit_delay, period: 0.01}\n  u2: {type: unit_delay, period: 0.01}\n"
         "  delayed: " + filter + ", measurement_delay: 2}\n"
         "  plain: " + filter + "}\n"
         "wires: [u.out -> pushed.in0, w.out -> pushed.in1, pushed.out -> plant.in, plant.out -> measured.in0,\n"
         "        v.out -> measured.in1, measured.out -> y1.in, y1.out -> y2.in, u.out -> u1.in, u1.out -> u2.in,\n"
         "        u.out -> delayed.u, y2.out -> delayed.y, u2.out -> plain.u, y2.out -> plain.y]\n"
         "log: [delayed.x_hat, plain.x_hat, u1.out, u2.out]\n"
         "simulation: {t_end: 4, dt_out: 0.01}\n";
}

TEST(KalmanDelay, EstimateIsTheUndelayedFiltersEstimatePredictedAhead) {
  const ResultTable table = simulate_text(delayed_measurement_diagram());
  Eigen::Matrix2d Ad;
  Ad << 1.02, 0.01, 0, 0.95;
  const Eigen::Vector2d Bd(0, 0.01);
  int compared = 0;
  double worst = 0, largest = 0;
  for (int row = 0; row < table.rows(); ++row) {
    if (table.times()[row] < 2.0) continue;  // the two start-ups differ
    auto at = [&](const std::string& label) { return table.value(row, table.column(label)); };
    const Eigen::Vector2d plain(at("plain.x_hat[0]"), at("plain.x_hat[1]"));
    const Eigen::Vector2d delayed(at("delayed.x_hat[0]"), at("delayed.x_hat[1]"));
    const Eigen::Vector2d predicted = Ad * Ad * plain + Ad * Bd * at("u2.out[0]") + Bd * at("u1.out[0]");
    worst = std::max(worst, (delayed - predicted).lpNorm<Eigen::Infinity>());
    largest = std::max(largest, delayed.lpNorm<Eigen::Infinity>());
    ++compared;
  }
  ASSERT_GT(compared, 150);
  ASSERT_GT(largest, 1e-3);  // the states move: the comparison is not of zeros
  EXPECT_LT(worst, 1e-9 * largest) << "largest state " << largest;
}

TEST(KalmanDelay, TheEstimateHasThePlantsWidth) {
  auto compiled = compile_text(delayed_measurement_diagram());
  const Diagram& diagram = compiled->diagram();
  const Block& delayed = diagram.block(diagram.block_index("delayed"));
  EXPECT_EQ(delayed.outputs()[0].width, 2);
  EXPECT_EQ(delayed.outputs()[1].width, 1);  // the innovation
  const auto* design = dynamic_cast<const EstimatorDesign*>(diagram.design(diagram.block_index("delayed")));
  ASSERT_NE(design, nullptr);
  EXPECT_EQ(design->A.rows(), 4);  // the plant's 2 states and the 2 pending measurements
}

std::string filter_with(const std::string& extra) {
  return "rigflow: 1\nname: kalman_delay\nblocks:\n  u: {type: constant, value: 0}\n  y: {type: constant, value: 0}\n"
         "  kf: {type: kalman_filter, period: 0.01, " + std::string(kModel) + ", " + extra +
         "}\nwires: [u.out -> kf.u, y.out -> kf.y]\n";
}

TEST(KalmanDelay, BadDelaysArePlacedErrors) {
  // The filter is on line 6.
  std::string error = load_error(filter_with("measurement_delay: -1"));
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  EXPECT_NE(error.find("'measurement_delay' must be a whole number of samples in 0..100, not -1"), std::string::npos)
      << error;
  error = load_error(filter_with("measurement_delay: 1.5"));
  EXPECT_NE(error.find("measurement_delay"), std::string::npos) << error;
  error = load_error(filter_with("measurement_delay: 2, gain: time_varying, P0: [1, 1]"));
  EXPECT_NE(error.find("'measurement_delay' needs the steady-state gain"), std::string::npos) << error;
  error = load_error(filter_with("measurement_delay: 2, N: [[0], [0]]"));
  EXPECT_NE(error.find("'N' cannot be combined with 'measurement_delay'"), std::string::npos) << error;
}

}  // namespace kalman_delay
}  // namespace rigflow::testing
