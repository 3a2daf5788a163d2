// Issue 20: README.md's "Your first diagram" runs as written. Its shell block is taken from the
// README itself, `build/rigflow` pointed at this build's binary, and run with `bash -e` in an
// empty folder; the run's y must be the first-order lag's step response
// 1 - exp(-(t - 0.1)/tau), tau = 0.5 s (the README's own statement, solved by hand), and the
// picture must exist.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/support/csv_table.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace readme_test {

std::string first_diagram_commands() {
  const std::string readme = file_text(source_path("README.md"));
  const size_t section = readme.find("\n## Your first diagram\n");
  if (section == std::string::npos) return "";
  const size_t begin = readme.find("```sh\n", section), end = readme.find("\n```", begin + 6);
  if (begin == std::string::npos || end == std::string::npos) return "";
  return std::regex_replace(readme.substr(begin + 6, end - begin - 6), std::regex("build/rigflow"), RIGFLOW_BINARY);
}

TEST(Readme, TheFirstDiagramIsWrittenRunAndPlottedAsTheReadmeSays) {
  const std::string commands = first_diagram_commands();
  ASSERT_NE(commands.find("cat > first.yaml"), std::string::npos) << "no first-diagram block in README.md";
  const auto folder = std::filesystem::temp_directory_path() / ("rigflow-readme-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "commands.sh") << commands;
  const std::string run = "cd '" + folder.string() + "' && bash -e commands.sh > out.txt 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0) << file_text((folder / "out.txt").string());
  const Csv csv = read_csv((folder / "first.csv").string());
  const int t = csv.column("t"), y = csv.column("y.out[0]");
  ASSERT_GE(t, 0);
  ASSERT_GE(y, 0);
  ASSERT_GT(csv.rows.size(), 100u);
  double worst = 0;
  for (const auto& row : csv.rows) {
    const double expected = row[t] < 0.1 ? 0.0 : 1.0 - std::exp(-(row[t] - 0.1) / 0.5);
    worst = std::max(worst, std::abs(row[y] - expected));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(std::filesystem::file_size(folder / "first.png"), 1000u);
  std::filesystem::remove_all(folder);
}

}  // namespace readme_test
}  // namespace rigflow::testing
