// Registering your own block type from C++.
//
// The program defines `leaky_integrator` (dx/dt = in - x/tau, out = x), adds it to a registry
// next to the standard blocks, loads a YAML diagram that uses it, simulates, and prints the
// output at a few times beside the analytic answer.
//
//   usage: custom_block_example [DIAGRAM.yaml]   (default: leaky_integrator.yaml beside this file)
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/error.h"
#include "framework/loader.h"
#include "framework/registry.h"
#include "framework/simulator.h"

namespace {

// leaky_integrator: an integrator that forgets with time constant tau.
//   inputs: in (1)
//   outputs: out (1) = x
//   parameters: tau (s, > 0), x0 (initial state, default 0)
//   equation: dx/dt = in - x / tau
class LeakyIntegrator : public rigflow::Block {
 public:
  LeakyIntegrator(double tau, double x0) : tau_(tau) {
    // A bad parameter is an std::invalid_argument; the builder reports it at the block's line.
    if (!(tau > 0)) throw std::invalid_argument("'tau' must be positive");
    declare_input("in", 1);
    // The output is the state, not the input: no direct feedthrough, so it may close a loop.
    declare_output("out", 1, Feedthrough::kNone);
    declare_continuous_state(Eigen::VectorXd::Constant(1, x0), {"x"});
  }
  std::string type_name() const override { return "leaky_integrator"; }

  void calc_outputs(const rigflow::Context& context) const override { context.output(0)[0] = context.state()[0]; }
  void calc_derivatives(const rigflow::Context& context) const override {
    context.derivative()[0] = context.input(0)[0] - context.state()[0] / tau_;
  }

 private:
  double tau_;
};

void register_leaky_integrator(rigflow::BlockRegistry& registry) {
  registry.add({"leaky_integrator", "continuous", "An integrator that forgets with time constant tau.",
                {{"in", "1", "the rate"}},
                {{"out", "1", "the state x"}},
                {{"tau", "number (s)", "", "time constant, > 0", "s"},
                 {"x0", "number", "0", "initial state", rigflow::kInheritedDimension}},
                "dx/dt = in - x / tau"},
               [](const rigflow::BlockParameters& p) {
                 return std::make_unique<LeakyIntegrator>(p.number("tau"), p.number("x0", 0.0));
               });
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(CUSTOM_BLOCK_DIR) + "/leaky_integrator.yaml";
  try {
    rigflow::BlockRegistry registry;
    rigflow::register_standard_blocks(registry);
    register_leaky_integrator(registry);

    const rigflow::CompiledDiagram compiled(rigflow::build_diagram(rigflow::load_diagram_file(path), registry));
    rigflow::Simulator simulator(compiled, compiled.diagram().simulation);
    rigflow::ResultTable table;
    simulator.run(table);

    // The analytic answer for the example diagram (tau 0.5, x0 1, step 0 -> 3 at 0.5 s).
    auto exact = [](double t) {
      const double tau = 0.5, t_step = 0.5, after = 3.0;
      if (t < t_step) return std::exp(-t / tau);
      const double at_step = std::exp(-t_step / tau);
      return tau * after + (at_step - tau * after) * std::exp(-(t - t_step) / tau);
    };
    const auto x = table.series("lag.out[0]");
    std::printf("%s: %d rows, %ld steps\n", compiled.diagram().name.c_str(), table.rows(), simulator.statistics().steps);
    for (int r = 0; r < table.rows(); r += 50) {
      std::printf("t=%.3f lag.out=%.12f", table.times()[r], x[r]);
      if (argc <= 1) std::printf(" analytic=%.12f", exact(table.times()[r]));  // only for the default file
      std::printf("\n");
    }
    return 0;
  } catch (const rigflow::UserError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
