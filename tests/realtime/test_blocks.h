// Blocks used only by the real-time tests: a discrete sample-and-hold (so the tests have a
// second rate) and a block that spends a set time computing (to provoke overruns).
#pragma once

#include <time.h>

#include <memory>
#include <string>

#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"
#include "framework/registry.h"

namespace rigflow::testing {

// sample_hold: out = x; at each hit x <- in. Discrete, period `period`.
class SampleHold : public Block {
 public:
  explicit SampleHold(double period) {
    declare_input("in", 1);
    declare_output("out", 1, Feedthrough::kNone);
    declare_discrete_state(Eigen::VectorXd::Zero(1));
    declare_sample_period(period);
  }
  std::string type_name() const override { return "sample_hold"; }
  void calc_outputs(const Context& context) const override { context.output(0)[0] = context.discrete_state()[0]; }
  void update_discrete_state(const Context& context) const override {
    context.discrete_state()[0] = context.input(0)[0];
  }
};

// busy: out = in, after spinning for `seconds` of the thread's CPU time.
class Busy : public Block {
 public:
  explicit Busy(double seconds) : nanoseconds_(static_cast<long>(seconds * 1e9)) {
    declare_input("in", 1);
    declare_output("out", 1, Feedthrough::kAll);
  }
  std::string type_name() const override { return "busy"; }
  void calc_outputs(const Context& context) const override {
    timespec begin, now;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &begin);
    do {
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    } while ((now.tv_sec - begin.tv_sec) * 1000000000L + (now.tv_nsec - begin.tv_nsec) < nanoseconds_);
    context.output(0)[0] = context.input(0)[0];
  }

 private:
  long nanoseconds_;
};

inline BlockRegistry realtime_test_registry() {
  BlockRegistry registry;
  register_standard_blocks(registry);
  registry.add({"sample_hold", "test", "sample and hold", {{"in", "1", ""}}, {{"out", "1", ""}},
                {{"period", "number", "", "", "s"}}, ""},
               [](const BlockParameters& p) { return std::make_unique<SampleHold>(p.number("period")); });
  registry.add({"busy", "test", "spins", {{"in", "1", ""}}, {{"out", "1", ""}}, {{"seconds", "number", "", "", "s"}}, ""},
               [](const BlockParameters& p) { return std::make_unique<Busy>(p.number("seconds")); });
  return registry;
}

// A diagram given as YAML text, built with the registry above and compiled.
inline std::unique_ptr<CompiledDiagram> compile(const std::string& yaml) {
  static const BlockRegistry registry = realtime_test_registry();
  return std::make_unique<CompiledDiagram>(build_diagram(load_diagram_text(yaml, "test.yaml"), registry));
}

}  // namespace rigflow::testing
