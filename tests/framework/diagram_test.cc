// Diagram::validate on diagrams assembled in C++ (framework/diagram.*): inherited widths are
// settled along the wires, and an input fed by nothing, a width that does not match and an
// algebraic loop are each refused with a message naming the ports.
#include <gtest/gtest.h>

#include "framework/error.h"
#include "tests/framework/framework_test_blocks.h"

namespace rigflow::testing {
namespace {

std::string validate_error(Diagram& diagram) {
  try {
    diagram.validate();
  } catch (const UserError& e) {
    return e.message();
  }
  return "";
}

TEST(Diagram, InheritedWidthsFollowTheWiresWhateverTheOrderOfTheBlocks) {
  // Added sink first, so the widths cannot be settled in the order the blocks were added.
  Diagram diagram;
  const int last = add(diagram, "last", std::make_unique<PassThrough>());
  const int middle = add(diagram, "middle", std::make_unique<PassThrough>());
  const int source = add(diagram, "source", std::make_unique<CountingSource>(3));
  diagram.connect("source", "out", "middle", "in");
  diagram.connect("middle", "out", "last", "in");
  diagram.validate();
  EXPECT_EQ(diagram.block(source).outputs()[0].width, 3);
  EXPECT_EQ(diagram.block(middle).inputs()[0].width, 3);
  EXPECT_EQ(diagram.block(middle).outputs()[0].width, 3);
  EXPECT_EQ(diagram.block(last).outputs()[0].width, 3);
}

TEST(Diagram, ASelectionOfElementsSetsTheWidthDownstream) {
  Diagram diagram;
  add(diagram, "source", std::make_unique<CountingSource>(5));
  const int tail = add(diagram, "tail", std::make_unique<PassThrough>());
  diagram.connect("source", "out", "tail", "in", 1, 3);  // elements [1:4]
  diagram.validate();
  EXPECT_EQ(diagram.block(tail).outputs()[0].width, 3);
  EXPECT_EQ(diagram.source(tail, 0).offset, 1);
  EXPECT_EQ(diagram.source(tail, 0).width, 3);
}

TEST(Diagram, AnInputFedByNothingIsRefused) {
  Diagram diagram;
  add(diagram, "source", std::make_unique<CountingSource>(1));
  add(diagram, "orphan", std::make_unique<PassThrough>());
  const std::string message = validate_error(diagram);
  EXPECT_NE(message.find("input orphan.in is not connected"), std::string::npos) << message;
}

TEST(Diagram, AWidthThatDoesNotMatchAFixedInputIsRefused) {
  Diagram diagram;
  add(diagram, "source", std::make_unique<CountingSource>(2));
  add(diagram, "hold", std::make_unique<Hold>());  // its input has width 1
  diagram.connect("source", "out", "hold", "in");
  const std::string message = validate_error(diagram);
  EXPECT_NE(message.find("width mismatch"), std::string::npos) << message;
  EXPECT_NE(message.find("source.out has width 2"), std::string::npos) << message;
  EXPECT_NE(message.find("hold.in has width 1"), std::string::npos) << message;
}

TEST(Diagram, ALoopThroughDirectFeedthroughIsAnAlgebraicLoopNamingItsPorts) {
  Diagram diagram;
  add(diagram, "a", std::make_unique<Comparator>(0, 1, true));
  add(diagram, "b", std::make_unique<Comparator>(0, 1, true));
  diagram.connect("a", "out", "b", "in");
  diagram.connect("b", "out", "a", "in");
  const std::string message = validate_error(diagram);
  ASSERT_NE(message.find("algebraic loop"), std::string::npos) << message;
  for (const char* port : {"a.out", "b.in", "b.out", "a.in"})
    EXPECT_NE(message.find(port), std::string::npos) << port << " is not named in: " << message;
}

TEST(Diagram, ALoopBrokenByABlockWithoutFeedthroughIsAccepted) {
  Diagram diagram;
  add(diagram, "a", std::make_unique<Comparator>(0, 1, true));
  add(diagram, "hold", std::make_unique<Hold>());
  diagram.connect("a", "out", "hold", "in");
  diagram.connect("hold", "out", "a", "in");
  EXPECT_EQ(validate_error(diagram), "");
}

TEST(Diagram, ABlockFeedingItselfDirectlyIsAnAlgebraicLoop) {
  Diagram diagram;
  add(diagram, "self", std::make_unique<Comparator>(0, 1, true));
  diagram.connect("self", "out", "self", "in");
  const std::string message = validate_error(diagram);
  EXPECT_NE(message.find("algebraic loop: self.out -> self.in -> self.out"), std::string::npos) << message;
}

}  // namespace
}  // namespace rigflow::testing
