// The low_pass, high_pass and notch blocks against SciPy (reference data and the designs in
// tests/blocks/filters/reference/filters_reference.py): the discrete filters sample by sample
// against lfilter of scipy.signal.butter's design (and of the prewarped bilinear notch), the
// continuous ones' step responses against scipy.signal.step; and the design's defining
// properties (unit gain in the pass band, -3 dB at the cutoff, zero gain at the notch).
#include <cmath>
#include <complex>

#include "blocks/discrete/discrete_transfer_function.h"
#include "framework/block_evaluator.h"
#include "framework/control/filter_design.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

const std::string kDiscrete = "tests/blocks/filters/reference/discrete_filters.csv";

void expect_discrete_matches(const Eigen::MatrixXd& sections, double period, int column) {
  const auto rows = read_reference_csv(kDiscrete);
  ASSERT_EQ(rows.size(), 300u);
  const DiscreteTransferFunction block(sections, period);
  BlockEvaluator evaluator(block);
  for (size_t k = 0; k < rows.size(); ++k) {
    evaluator.set_input(0, vec({rows[k][1]}));
    EXPECT_NEAR(evaluator.output(0)[0], rows[k][column], 1e-10) << "k = " << k;
    evaluator.update_discrete_state();
  }
}

TEST(Filters, DiscreteLowPassMatchesScipyButter) {
  expect_discrete_matches(butterworth_sections(FilterKind::kLowPass, 4, 5.0, 0.01), 0.01, 2);
}

TEST(Filters, DiscreteHighPassMatchesScipyButter) {
  expect_discrete_matches(butterworth_sections(FilterKind::kHighPass, 3, 12.0, 0.005), 0.005, 3);
}

TEST(Filters, DiscreteNotchMatchesTheBilinearTransformOfTheAnalogNotch) {
  expect_discrete_matches(notch_sections(50.0, 5.0, 0.001), 0.001, 4);
}

// |H(e^{i w T})| of sections in series.
double discrete_gain(const Eigen::MatrixXd& sections, double frequency_hz, double period) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * frequency_hz * period);  // z^-1
  std::complex<double> h = 1.0;
  for (Eigen::Index s = 0; s < sections.rows(); ++s) {
    const auto& r = sections.row(s);
    h *= (r[0] + r[1] * z1 + r[2] * z1 * z1) / (r[3] + r[4] * z1 + r[5] * z1 * z1);
  }
  return std::abs(h);
}

TEST(Filters, PrewarpingPutsTheCutoffAtMinusThreeDecibels) {
  for (int order = 1; order <= 8; ++order) {
    const Eigen::MatrixXd lp = butterworth_sections(FilterKind::kLowPass, order, 30.0, 0.002);
    const Eigen::MatrixXd hp = butterworth_sections(FilterKind::kHighPass, order, 30.0, 0.002);
    EXPECT_NEAR(discrete_gain(lp, 30.0, 0.002), 1.0 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(discrete_gain(hp, 30.0, 0.002), 1.0 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(discrete_gain(lp, 0.0, 0.002), 1.0, 1e-12) << order;
    EXPECT_NEAR(discrete_gain(hp, 250.0, 0.002), 1.0, 1e-12) << order;  // Nyquist
  }
  EXPECT_NEAR(discrete_gain(notch_sections(50.0, 5.0, 0.001), 50.0, 0.001), 0.0, 1e-12);
}

TEST(Filters, ContinuousStepResponsesMatchScipy) {
  const auto rows = read_reference_csv("tests/blocks/filters/reference/continuous_step_responses.csv");
  ASSERT_EQ(rows.size(), 41u);
  auto compiled = compile_text(R"(
rigflow: 1
name: filters
blocks:
  u: {type: step, time: 0}
  lp: {type: low_pass, cutoff: 2, order: 3}
  hp: {type: high_pass, cutoff: 1, order: 2}
  notch: {type: notch, frequency: 3, quality: 2}
wires: [u.out -> lp.in, u.out -> hp.in, u.out -> notch.in]
log: [lp.out, hp.out, notch.out]
simulation:
  t_end: 2
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-11, atol: 1e-13}
)");
  const ResultTable table = simulate(*compiled);
  ASSERT_EQ(table.rows(), 41);
  const auto lp = table.series("lp.out[0]"), hp = table.series("hp.out[0]"), notch = table.series("notch.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    ASSERT_NEAR(table.times()[r], rows[r][0], 1e-12);
    EXPECT_NEAR(lp[r], rows[r][1], 1e-7) << "t = " << rows[r][0];
    EXPECT_NEAR(hp[r], rows[r][2], 1e-7) << "t = " << rows[r][0];
    EXPECT_NEAR(notch[r], rows[r][3], 1e-7) << "t = " << rows[r][0];
  }
}

TEST(Filters, RefuseAnOrderOrACutoffOutOfRange) {
  EXPECT_NE(filter_design_problem(0, 10.0, 0.01), "");
  EXPECT_NE(filter_design_problem(9, 10.0, 0.01), "");
  EXPECT_NE(filter_design_problem(2, 50.0, 0.01).find("Nyquist"), std::string::npos);
  EXPECT_EQ(filter_design_problem(2, 49.0, 0.01), "");
  EXPECT_NE(load_error("rigflow: 1\nname: f\nblocks:\n  f: {type: low_pass, cutoff: 60, period: 0.01}\n").find("Nyquist"),
            std::string::npos);
  EXPECT_NE(load_error("rigflow: 1\nname: f\nblocks:\n  f: {type: high_pass, cutoff: 5, order: 9}\n").find("1..8"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
