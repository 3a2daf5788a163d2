// framework/simulation_section.cc: each setting of `simulation:` and its `solver:` read on its
// own, so that all their mistakes come in one message. The columns were counted in the YAML
// below, not taken from the program's output.
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace simulation_section_test {

bool starts_with(const std::string& line, const std::string& prefix) { return line.rfind(prefix, 0) == 0; }

TEST(SimulationSection, EverySettingIsJudgedOnItsOwn) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  one: {type: constant, value: 1}\n"
      "simulation:\n"
      "  t_end: 2 kg\n"                                                    // 5: not a time
      "  dt_outt: 0.1\n"                                                   // 6: misspelt
      "  solver: {rtol: -1, max_steps: 0, linear_solver: sprase}\n";       // 7: three mistakes
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 5u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:6:3: error: unknown key 'dt_outt' in simulation (did you mean 'dt_out'?)"))
      << lines[0];
  EXPECT_TRUE(starts_with(lines[1], "first.yaml:5:10: error:")) << lines[1];
  EXPECT_TRUE(starts_with(lines[2], "first.yaml:7:18: error: rtol must be positive")) << lines[2];
  EXPECT_TRUE(starts_with(lines[3], "first.yaml:7:33: error: max_steps must be at least 1")) << lines[3];
  EXPECT_TRUE(starts_with(lines[4], "first.yaml:7:51: error: unknown linear_solver 'sprase'")) << lines[4];
}

TEST(SimulationSection, ALinearSolverIsNotJudgedAgainstAWrongMethod) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  one: {type: constant, value: 1}\n"
      "simulation:\n"
      "  solver: {method: rk5, linear_solver: dense}\n";  // dense is for bdf: not said of rk5
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:5:20: error: unknown solver method 'rk5'")) << lines[0];
  const std::string adams =
      "rigflow: 1\nblocks:\n  one: {type: constant, value: 1}\nsimulation:\n"
      "  solver: {method: adams, linear_solver: dense}\n";
  EXPECT_NE(load_error(adams, "first.yaml").find("linear_solver applies to method bdf only"), std::string::npos);
}

}  // namespace simulation_section_test
}  // namespace rigflow::testing
