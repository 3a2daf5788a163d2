// The loader's own mistakes reported in one pass with the builder's (framework/loader.cc,
// LoadOptions::errors_to_build): an unknown top-level key, a
// bad block name, a wire or log entry that cannot be read, a wrong simulation setting (each judged on its own:
// simulation_section_test.cc), and an
// unknown block type found by the builder, all in one message; the wires of a block the loader
// left out are not reported again. Every position below was worked out by reading the YAML, not
// taken from the program's output.
#include <gtest/gtest.h>

#include "framework/error.h"
#include "framework/loader.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace loader_errors_test {

bool starts_with(const std::string& line, const std::string& prefix) { return line.rfind(prefix, 0) == 0; }

TEST(LoaderErrors, TheLoadersAndTheBuildersMistakesAreReportedTogether) {
  const std::string yaml =
      "rigflow: 1\n"                                        // 1
      "colour: red\n"                                       // 2: no such top-level key
      "blocks:\n"                                           // 3
      "  one: {type: constant, value: 1}\n"                 // 4
      "  2bad: {type: gain, k: 1}\n"                        // 5: invalid name
      "  g: {type: gian, k: 1}\n"                           // 6: no such type (the builder)
      "  s: {type: gain, k: 1}\n"                            // 7
      "wires:\n"                                            // 8
      "  - one.out => s.in\n"                               // 9: no arrow
      "  - one.out -> g.in\n"                               // 10: g failed: not reported
      "log:\n"                                              // 11
      "  - one\n"                                           // 12: no port
      "simulation:\n"                                       // 13
      "  t_end: -1\n"                                       // 14: before t_start
      "  solver: {method: bdff}\n";                         // 15: no such method
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 7u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:2:1: error: unknown key 'colour' in diagram")) << lines[0];
  EXPECT_TRUE(starts_with(lines[1], "first.yaml:5:3: error: invalid block name '2bad'")) << lines[1];
  EXPECT_TRUE(starts_with(lines[2], "first.yaml:9:5: error: a wire is written")) << lines[2];
  EXPECT_TRUE(starts_with(lines[3], "first.yaml:12:5: error: signal 'one' needs a port")) << lines[3];
  EXPECT_TRUE(starts_with(lines[4], "first.yaml:14:10: error: t_end must be later than t_start")) << lines[4];
  EXPECT_TRUE(starts_with(lines[5], "first.yaml:15:20: error: unknown solver method 'bdff'")) << lines[5];
  EXPECT_TRUE(starts_with(lines[6], "first.yaml:6:13: error: unknown block type 'gian'")) << lines[6];
}

TEST(LoaderErrors, TheWiresOfABlockTheLoaderLeftOutAreNotReported) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  one: {type: constant, value: 1}\n"
      "  g: [gain]\n"                 // line 4: not a mapping
      "  s: {type: gain, k: 1}\n"
      "wires:\n"
      "  - one.out -> g.in\n"         // both are g's: an error would only follow from line 4
      "  - g.out -> s.in\n";
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:4:6: error: block 'g' must be a mapping with a 'type'")) << lines[0];
}

TEST(LoaderErrors, ASubsystemThatFailsIsLeftOutWithItsContentsAndItsWires) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  one: {type: constant, value: 1}\n"
      "  arm:\n"                                       // line 4
      "    type: subsystem\n"
      "    blocks: {k: {type: gain, k: 2}}\n"
      "    wires: [u -> k.in, k.out -> y]\n"           // no ports declared: refused at line 4
      "  s: {type: gain, k: 1}\n"
      "wires:\n"
      "  - one.out -> arm.u\n"
      "  - arm.y -> s.in\n"
      "  - one.out -> s.inn\n";                        // line 12: independent, reported
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 2u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:5:5: error: subsystem 'arm' needs 'ports")) << lines[0];
  EXPECT_TRUE(starts_with(lines[1], "first.yaml:12:16: error: block 's' has no input 'inn'")) << lines[1];
}

TEST(LoaderErrors, WithoutTheBuilderTheLoaderStillReportsAllItFound) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  one: {type: constant, value: 1}\n"
      "wires:\n"
      "  - one.out\n"                // 5: no arrow
      "  - -> one.in\n";             // 6: no source
  try {
    load_diagram_text(yaml, "first.yaml");
    FAIL() << "loaded";
  } catch (const UserError& e) {
    const std::vector<std::string> lines = split_lines(e.what());
    ASSERT_EQ(lines.size(), 2u) << e.what();
    EXPECT_TRUE(starts_with(lines[0], "first.yaml:5:5: error: a wire is written")) << lines[0];
    EXPECT_TRUE(starts_with(lines[1], "first.yaml:6:5: error: cannot read signal ''")) << lines[1];
  }
}

TEST(LoaderErrors, AWrongParameterStopsTheReadingSinceTheBlocksMayUseIt) {
  const std::string yaml =
      "rigflow: 1\n"
      "parameters: {k: 2 furlong}\n"      // 2: not a unit
      "blocks:\n"
      "  g: {type: gain, k: k}\n"         // would follow from line 2: not reported
      "  h: {type: gian}\n";              // not reached
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines[0], "first.yaml:2:17: error:")) << lines[0];
}

TEST(LoaderErrors, AtMostTwentyLoaderMistakesAreReported) {
  std::string yaml = "rigflow: 1\nblocks:\n  one: {type: constant, value: 1}\nwires:\n";
  for (int i = 0; i < 30; ++i) yaml += "  - one.out to b" + std::to_string(i) + ".in\n";
  const std::vector<std::string> lines = load_error_lines(yaml, "first.yaml");
  ASSERT_EQ(lines.size(), 20u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(starts_with(lines.back(), "first.yaml:24:")) << lines.back();  // the 20th wire's line
}

}  // namespace loader_errors_test
}  // namespace rigflow::testing
