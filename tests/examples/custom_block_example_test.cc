// Runs examples/custom_block and checks what it prints against the analytic solution of
// dx/dt = u - x/tau, computed here independently of the example's own "analytic" column.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// The example binary sits in <build>/examples, beside <build>/rigflow.
std::string example_binary() {
  return (std::filesystem::path(RIGFLOW_BINARY).parent_path() / "examples" / "custom_block_example").string();
}

std::string run(const std::string& command, int* exit_code) {
  std::string output;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = ::pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

// Piecewise solution: x = tau*u + (x_k - tau*u) exp(-(t - t_k)/tau) on each constant piece of u.
double leaky_integrator_exact(double t) {
  const double tau = 0.5, x0 = 1.0, t_step = 0.5, before = 0.0, after = 3.0;
  const double at_step = tau * before + (x0 - tau * before) * std::exp(-std::min(t, t_step) / tau);
  if (t < t_step) return at_step;
  return tau * after + (at_step - tau * after) * std::exp(-(t - t_step) / tau);
}

TEST(CustomBlockExample, PrintsTheAnalyticResponse) {
  ASSERT_TRUE(std::filesystem::exists(example_binary())) << example_binary() << " is not built";
  int exit_code = -1;
  const std::string output = run(example_binary() + " 2>&1", &exit_code);
  ASSERT_EQ(exit_code, 0) << output;
  std::istringstream lines(output);
  std::string line;
  int checked = 0;
  double last_time = -1;
  while (std::getline(lines, line)) {
    double t = 0, x = 0;
    if (std::sscanf(line.c_str(), "t=%lf lag.out=%lf", &t, &x) != 2) continue;
    EXPECT_NEAR(x, leaky_integrator_exact(t), 1e-7) << line;
    last_time = t;
    ++checked;
  }
  EXPECT_GE(checked, 8) << output;    // t = 0, 0.5, ..., 4
  EXPECT_NEAR(last_time, 4.0, 1e-9);  // and it ran to the end
  // By t = 4 the state has settled near tau * after = 1.5: the block's leak is really in effect.
  EXPECT_NEAR(leaky_integrator_exact(4.0), 1.5, 2e-3);
}

TEST(CustomBlockExample, ABadParameterOfTheUserBlockIsPlacedInTheFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "custom_block_bad_tau.yaml").string();
  {
    std::FILE* file = std::fopen(path.c_str(), "w");
    ASSERT_NE(file, nullptr);
    std::fputs("rigflow: 1\nname: bad\nblocks:\n  u: {type: step}\n  lag: {type: leaky_integrator, tau: -1}\n"
               "wires:\n  - u.out -> lag.in\n",
               file);
    std::fclose(file);
  }
  int exit_code = -1;
  const std::string output = run(example_binary() + " " + path + " 2>&1", &exit_code);
  std::filesystem::remove(path);
  EXPECT_EQ(exit_code, 1) << output;
  EXPECT_NE(output.find("custom_block_bad_tau.yaml:5:"), std::string::npos) << output;
  EXPECT_NE(output.find("'tau' must be positive"), std::string::npos) << output;
}

}  // namespace
}  // namespace rigflow::testing
