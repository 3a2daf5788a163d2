// rigflow schema: docs/schema/KIND.schema.json is its output, the way docs/blocks.md is that of
// `rigflow blocks --markdown`; and the diagram schema covers every block type and parameter of
// the registry. (The schemas are checked against real files by a real validator in the ctest
// schema_validates_repository, scripts/validate_schema.py.)
#include <fstream>
#include <sstream>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

class SchemaFile : public ::testing::TestWithParam<std::string> {};

TEST_P(SchemaFile, IsUpToDate) {
  const std::string kind = GetParam();
  const std::string path = "docs/schema/" + kind + ".schema.json";
  const std::string committed = file_text(source_path(path));
  ASSERT_FALSE(committed.empty()) << path << " is missing";
  const auto generated = run_rigflow("schema --kind " + kind);
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  EXPECT_EQ(committed, generated.out) << path << " is stale: regenerate it with build/rigflow schema --kind " << kind
                                      << " > " << path;
  EXPECT_NE(committed.find("\"$schema\": \"http://json-schema.org/draft-07/schema#\""), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Kinds, SchemaFile, ::testing::Values("diagram", "rig", "sweep"),
                         [](const ::testing::TestParamInfo<std::string>& kind) { return kind.param; });

TEST(Schema, DiagramIsTheDefaultKind) {
  const auto plain = run_rigflow("schema");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out, run_rigflow("schema --kind diagram").out);
}

TEST(Schema, UnknownKindIsAUsageError) {
  const auto result = run_rigflow("schema --kind diagrm");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("diagrm"), std::string::npos) << result.err;
}

// Each block type has its branch (selected by `"const": TYPE`) listing each of its parameters
// with its description; independently of how the generator lays them out, by text search.
TEST(Schema, DiagramSchemaHasEveryBlockTypeAndParameter) {
  const std::string schema = run_rigflow("schema --kind diagram").out;
  const BlockRegistry& registry = hwio::standard_and_hwio_registry();
  int parameters = 0;
  for (const auto& type : registry.types()) {
    const size_t branch = schema.find("\"const\": \"" + type + "\"");
    ASSERT_NE(branch, std::string::npos) << type;
    const size_t next = schema.find("\"if\": {", branch);
    const std::string section = schema.substr(branch, next == std::string::npos ? std::string::npos : next - branch);
    for (const auto& p : registry.doc(type).parameters) {
      EXPECT_NE(section.find("\"" + p.name + "\": {"), std::string::npos) << type << "." << p.name;
      std::string described;  // as JSON writes it: quotes escaped
      for (char c : p.description) described += c == '"' ? std::string("\\\"") : std::string(1, c);
      EXPECT_NE(section.find(described), std::string::npos) << type << "." << p.name;
      ++parameters;
    }
  }
  EXPECT_GT(parameters, 150);
  EXPECT_NE(schema.find("\"const\": \"subsystem\""), std::string::npos);
}

// A parameter with a fixed set of words is an enum; a dimension is stated in the description.
TEST(Schema, DiagramSchemaStatesChoicesAndDimensions) {
  const std::string schema = run_rigflow("schema --kind diagram").out;
  EXPECT_NE(schema.find("\"enum\": [\"thrust\", \"torque\", null]"), std::string::npos);
  EXPECT_NE(schema.find("\"enum\": [\"turn\", \"straight\", null]"), std::string::npos);
  EXPECT_NE(schema.find("\"enum\": [\"bdf\", \"adams\", \"rk4\", \"euler\"]"), std::string::npos);
  EXPECT_NE(schema.find("when the step happens. Dimension: time (s). Default: 1."), std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
