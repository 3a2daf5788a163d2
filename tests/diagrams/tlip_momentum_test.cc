// diagrams/tlip_momentum.yaml (paper 000, Fig. 4): from each initial condition of Table 2 the
// nonlinear plant with the saturating gyro returns to the equilibrium of equation (4).
#include <cmath>

#include "blocks/plants/tlip.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Table 2 of the paper: [theta1, theta1', theta2, theta2'] at the switching instant.
const double kTableTwo[7][4] = {
    {0.1370, -0.0015, -0.3517, 0.0000}, {0.1371, -0.0304, -0.3517, 0.0000}, {0.1368, 0.0177, -0.3511, 0.0000},
    {0.1379, -0.0355, -0.3540, 0.0000}, {0.1371, -0.0384, -0.3517, 0.0000}, {0.1394, -0.0351, -0.3580, 0.0000},
    {0.1386, -0.0399, -0.3557, 0.0000}};

TEST(TlipMomentum, EveryTableTwoInitialConditionReturnsToTheEquilibrium) {
  // Equation (4), cos form, with Table 1's values.
  const TlipCoefficients c = tlip_coefficients(TlipParameters{});
  const double theta2 = -20 * 3.14159265358979323846 / 180;
  const double theta1 = std::atan(-c.M5 * std::sin(theta2) / (c.M4 + c.M5 * std::cos(theta2)));
  const double equilibrium[4] = {theta1, 0, theta2, 0};
  for (const auto& row : kTableTwo) {
    LoadOptions options;
    char initial[128];
    std::snprintf(initial, sizeof initial, "[%.4f, %.4f, %.4f, %.4f]", row[0], row[1], row[2], row[3]);
    options.overrides["plant.initial"] = initial;
    auto compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"), options);
    ResultTable table = simulate(*compiled);
    ASSERT_GE(table.times().back(), 5.0);
    EXPECT_NEAR(table.series("plant.x[0]")[0], row[0], 1e-12) << "the override took effect";
    double worst = 0, largest_departure = 0;
    for (int r = 0; r < table.rows(); ++r)
      for (int j = 0; j < 4; ++j) {
        const double deviation = std::abs(table.value(r, table.column("plant.x[" + std::to_string(j) + "]")) -
                                          equilibrium[j]);
        if (table.times()[r] >= 5.0) worst = std::max(worst, deviation);
        largest_departure = std::max(largest_departure, deviation);
      }
    EXPECT_LT(worst, 1e-3) << "from " << initial;
    EXPECT_GT(largest_departure, 1e-3) << "the run started away from the equilibrium";
  }
}

}  // namespace
}  // namespace rigflow::testing
