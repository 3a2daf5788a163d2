// MonitorChannel's external columns (what `rt --twin` adds: each sensor's residual, read from the
// twin rather than from the diagram's signals): listed after the signals, and sampled from their
// source at each sample.
#include "framework/monitor/monitor_channel.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace monitor_channel_test {

TEST(MonitorChannel, AnExternalColumnIsListedAndSampledFromItsSource) {
  auto compiled = compile_text(
      "rigflow: 1\nname: external\nblocks:\n  c: {type: constant, value: 2.5}\nwires: []\nlog: [c.out]\n");
  monitor::ChannelOptions options;
  options.sample_every = 1;
  monitor::MonitorChannel channel(*compiled, options);
  double residual = 0.125;
  channel.add_external_column("twin.residual.plant.x[0]", &residual);
  ASSERT_EQ(channel.columns().size(), 2u);
  EXPECT_EQ(channel.columns()[0], "c.out");
  EXPECT_EQ(channel.columns()[1], "twin.residual.plant.x[0]");
  Workspace workspace = compiled->make_workspace();
  compiled->reset(workspace);
  compiled->calc_outputs(workspace, 0.0);
  channel.attach(workspace);
  channel.after_tick(0, 0.0, 0, 0, false);
  residual = -0.5;
  channel.after_tick(1, 0.001, 0, 0, false);
  const double* first = channel.samples().front();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first[2], 2.5);
  EXPECT_EQ(first[3], 0.125);
  channel.samples().pop();
  const double* second = channel.samples().front();
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second[0], 1.0);
  EXPECT_EQ(second[3], -0.5);
}

}  // namespace monitor_channel_test
}  // namespace rigflow::testing
