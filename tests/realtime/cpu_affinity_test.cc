// --cpu: the loop thread runs pinned to the CPU asked for. The affinity is read back on the
// loop thread itself (its begin hook), for every CPU this process may use.
#include <pthread.h>
#include <sched.h>

#include <vector>

#include "framework/realtime/realtime_executor.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(CpuAffinity, TheLoopThreadRunsOnlyOnTheRequestedCpu) {
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
  ASSERT_FALSE(cpus.empty());
  auto compiled = compile_text(R"(rigflow: 1
blocks:
  u: {type: constant, value: 1}
  y: {type: integrator}
wires: [u.out -> y.in]
log: [y.out]
)");
  for (int cpu : cpus) {
    realtime::RealtimeOptions options;
    options.period = 1e-3;
    options.duration = 0.02;
    options.realtime_priority = false;
    options.cpu = cpu;
    realtime::RealtimeExecutor executor(*compiled, options);
    cpu_set_t seen;
    CPU_ZERO(&seen);
    int calling_cpu = -1;
    realtime::LoopHooks hooks;
    hooks.loop_begin = [&] {
      pthread_getaffinity_np(pthread_self(), sizeof(seen), &seen);
      calling_cpu = sched_getcpu();
    };
    executor.start(hooks);
    executor.wait();
    EXPECT_EQ(CPU_COUNT(&seen), 1) << "cpu " << cpu;
    EXPECT_TRUE(CPU_ISSET(cpu, &seen)) << "cpu " << cpu;
    EXPECT_EQ(calling_cpu, cpu);
    for (const auto& warning : executor.warnings()) EXPECT_EQ(warning.find("cannot pin"), std::string::npos) << warning;
  }
  // A CPU this process may not use: the run goes on unpinned, with a warning that says so.
  int forbidden = -1;
  for (int cpu = 0; cpu < CPU_SETSIZE && forbidden < 0; ++cpu)
    if (!CPU_ISSET(cpu, &allowed)) forbidden = cpu;
  ASSERT_GE(forbidden, 0);
  realtime::RealtimeOptions options;
  options.period = 1e-3;
  options.duration = 0.01;
  options.realtime_priority = false;
  options.cpu = forbidden;
  std::vector<std::string> warnings;
  options.warn = [&](const std::string& message) { warnings.push_back(message); };
  realtime::RealtimeExecutor executor(*compiled, options);
  executor.start();
  executor.wait();
  bool warned = false;
  for (const auto& w : warnings) warned |= w.find("cannot pin the loop to CPU " + std::to_string(forbidden)) != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace rigflow::testing
