// A diagram's independent mistakes reported in one pass (framework/diagram.cc, DiagramBuilder):
// every block and every wire is checked before the build gives up; a wire to a block that
// failed is not reported again; a sum fed two widths is reported at the wire, naming both
// sources; an unknown key without a close spelling lists the block's parameters. The
// positions were worked out by reading the YAML below, not taken from the program's output.
#include <gtest/gtest.h>

#include "framework/error.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace diagram_errors_test {

std::vector<std::string> error_lines(const std::string& yaml) { return load_error_lines(yaml, "first.yaml"); }

TEST(DiagramErrors, EveryIndependentMistakeIsReportedAtOnce) {
  const std::string yaml =
      "rigflow: 1\n"                                   // 1
      "blocks:\n"                                      // 2
      "  one: {type: constant, value: 1}\n"            // 3
      "  p: {type: gain, gain: 2}\n"                   // 4: no key 'gain', nothing close
      "  q: {type: gain, kk: 2}\n"                     // 5: 'kk', close to 'k'
      "  r: {type: integratr}\n"                       // 6: no such type
      "wires:\n"                                       // 7
      "  - one.out -> p.in\n"                          // 8: p failed: not reported
      "  - q.out -> r.in\n"                            // 9: q and r failed: not reported
      "  - one.outt -> nowhere.in\n";                  // 10: no block 'nowhere'
  const std::vector<std::string> lines = error_lines(yaml);
  ASSERT_EQ(lines.size(), 4u) << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0], "first.yaml:4:19: error: unknown key 'gain' for block 'p' of type 'gain' (its parameters: k)");
  EXPECT_EQ(lines[1], "first.yaml:5:19: error: unknown key 'kk' for block 'q' of type 'gain' (did you mean 'k'?)");
  EXPECT_EQ(lines[2].rfind("first.yaml:6:13: error: unknown block type 'integratr' (did you mean 'integrator'?)", 0), 0u)
      << lines[2];
  EXPECT_EQ(lines[3].rfind("first.yaml:10:17: error: no block named 'nowhere'", 0), 0u) << lines[3];
}

TEST(DiagramErrors, AtMostTwentyAreReported) {
  std::string yaml = "rigflow: 1\nblocks:\n";
  for (int i = 0; i < 25; ++i) yaml += "  b" + std::to_string(i) + ": {type: no_such_type}\n";
  const std::vector<std::string> lines = error_lines(yaml);
  ASSERT_EQ(lines.size(), 20u);
  EXPECT_EQ(lines.back().rfind("first.yaml:22:", 0), 0u) << lines.back();  // b19's line
}

TEST(DiagramErrors, ASumFedTwoWidthsIsReportedAtTheWireNamingBothSources) {
  const std::string yaml =
      "rigflow: 1\n"
      "blocks:\n"
      "  motor: {type: constant, value: [1, 2, 3]}\n"
      "  one: {type: constant, value: 1}\n"
      "  s: {type: sum}\n"
      "wires:\n"
      "  - one.out -> s.in0\n"
      "  - motor.out -> s.in1\n";  // line 8: the wire whose width differs from in0's
  const std::vector<std::string> lines = error_lines(yaml);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("first.yaml:8:5: error: block 's': ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("motor.out (width 3) -> s.in1, one.out (width 1) -> s.in0"), std::string::npos) << lines[0];
}

TEST(DiagramErrors, EveryUnfedInputAndEveryWidthMismatchIsReportedAtOnce) {
  const std::string unfed =
      "rigflow: 1\n"
      "blocks:\n"
      "  a: {type: gain, k: 1}\n"        // line 3: a.in not fed
      "  b: {type: gain, k: 2}\n"        // line 4: b.in not fed
      "  one: {type: constant, value: 1}\n";
  std::vector<std::string> lines = error_lines(unfed);
  ASSERT_EQ(lines.size(), 2u) << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0].rfind("first.yaml:3:3: error: input a.in is not connected", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("first.yaml:4:3: error: input b.in is not connected", 0), 0u) << lines[1];
  const std::string widths =
      "rigflow: 1\n"
      "blocks:\n"
      "  v: {type: constant, value: [1, 2, 3]}\n"
      "  h1: {type: gain, k: [[1, 1]]}\n"          // a 1 x 2 matrix: its input has width 2
      "  h2: {type: gain, k: [[1, 1, 1, 1]]}\n"    // width 4
      "wires:\n"
      "  - v.out -> h1.in\n"    // line 7: width 3 into 2
      "  - v.out -> h2.in\n";   // line 8: width 3 into 4
  lines = error_lines(widths);
  ASSERT_EQ(lines.size(), 2u) << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0], "first.yaml:7:5: error: width mismatch: v.out has width 3 but h1.in has width 2");
  EXPECT_EQ(lines[1], "first.yaml:8:5: error: width mismatch: v.out has width 3 but h2.in has width 4");
}

}  // namespace diagram_errors_test
}  // namespace rigflow::testing
