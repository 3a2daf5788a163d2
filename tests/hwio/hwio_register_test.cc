// hwio/register.*: the hwio blocks load from YAML with units, and a bad parameter is a placed
// error.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace {

TEST(HwioRegistry, BlocksLoadFromYamlWithUnits) {
  BlockRegistry registry;
  register_standard_blocks(registry);
  register_hwio_blocks(registry);
  auto compiled = std::make_unique<CompiledDiagram>(build_diagram(
      load_diagram_text("rigflow: 1\nname: t\nblocks:\n  a: {type: constant, value: 1}\n"
                        "  gyro: {type: rate_gyro_input, scale: 0.05 deg/s, range: 100 deg/s, period: 1 ms}\n"
                        "wires: [a.out -> gyro.rate]\n",
                        "t.yaml"),
      registry));
  EXPECT_EQ(compiled->sample_times().size(), 1u);
  EXPECT_DOUBLE_EQ(compiled->sample_times()[0].period, 1e-3);
  try {
    build_diagram(load_diagram_text("rigflow: 1\nname: t\nblocks:\n  a: {type: constant, value: 1}\n"
                                    "  e: {type: encoder_input, counts_per_revolution: -5, period: 1 ms}\n"
                                    "wires: [a.out -> e.angle]\n",
                                    "t.yaml"),
                  registry);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("counts_per_revolution"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigflow::hwio
