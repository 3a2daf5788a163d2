// diagrams/tlip_momentum.yaml loaded by rigflow, and the same problem handed to the
// hand-written program (bench/tlip_handwritten.h): the numbers it needs are read from the
// loaded diagram (plant parameters, initial state, gyro range, LQR gain and design point,
// solver settings), the equations are its own.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "bench/tlip_handwritten.h"
#include "framework/design.h"
#include "blocks/plants/tlip.h"
#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"

namespace tlip_handwritten {

struct Setup {
  std::unique_ptr<rigflow::CompiledDiagram> compiled;
  Problem problem;
};

// Loads the diagram with `overrides` ("block.param" -> value, as `rigflow run --set`), sets
// t_end, dt_out (when > 0) and the tolerances, compiles it and extracts the problem.
inline Setup load_setup(const std::string& path, const std::map<std::string, std::string>& overrides, double t_end,
                        double dt_out, double rtol, double atol) {
  rigflow::LoadOptions options;
  options.overrides = overrides;
  const rigflow::DiagramSpec spec = rigflow::load_diagram_file(path, options);
  rigflow::Diagram diagram = rigflow::build_diagram(spec, rigflow::standard_registry());
  rigflow::SimulationSpec& sim = diagram.simulation;
  sim.t_end = t_end;
  if (dt_out > 0) sim.dt_out = dt_out;
  sim.solver.method = rigflow::SolverMethod::kBdf;
  sim.solver.rtol = rtol;
  sim.solver.atol = atol;

  Setup setup;
  const auto* plant = dynamic_cast<const rigflow::Tlip*>(&diagram.block(diagram.block_index("plant")));
  const int plant_index = diagram.block_index("plant");
  const auto* lqr = dynamic_cast<const rigflow::StateFeedbackDesign*>(diagram.design(diagram.block_index("controller")));
  if (!plant || !lqr) throw std::runtime_error(path + ": expected blocks 'plant' (tlip) and 'controller' (lqr)");
  const rigflow::TlipParameters& t = plant->parameters();
  Problem& p = setup.problem;
  p.p = {t.m1, t.m2, t.m3, t.m4, t.l1, t.l2, t.J1, t.J2, t.J3, t.J4, t.Jm, t.B, t.Kt, t.Kb, t.R, t.g};
  p.gyro_range = spec.scope->scalars().at("gyro_range");
  for (int i = 0; i < 4; ++i) {
    p.K[i] = lqr->K(0, i);
    p.x0[i] = diagram.initial_state(plant_index)[i];
  }
  p.theta2_trim = lqr->x0[2];
  p.t_end = sim.t_end;
  p.dt_out = sim.dt_out;
  p.rtol = rtol;
  p.atol = atol;
  setup.compiled = std::make_unique<rigflow::CompiledDiagram>(std::move(diagram));
  return setup;
}

}  // namespace tlip_handwritten
