#include "framework/simulation_section.h"

#include "framework/units.h"
#include "framework/yaml_reader.h"

namespace rigflow {

namespace {

const std::vector<std::string> kSimulationKeys = {"t_start", "t_end", "dt_out", "solver"};
const std::vector<std::string> kSolverKeys = {"method", "rtol", "atol", "max_step",
                                              "initial_step", "step", "max_steps", "linear_solver"};

// simulation.solver.linear_solver: a name, for BDF only; sparse only where the build has KLU.
void read_linear_solver(const YAML::Node& node, const std::string& file, SolverSpec& solver) {
  const std::string name = node.IsScalar() ? node.Scalar() : "";
  const std::optional<LinearSolverKind> kind = linear_solver_from_name(name);
  if (!kind)
    throw UserError(location_of(node, file), "unknown linear_solver '" + name +
                                                 "' (auto, dense, sparse, banded or krylov)" +
                                                 did_you_mean(name, linear_solver_names()));
  if (*kind == LinearSolverKind::kSparse && !klu_available())
    throw UserError(location_of(node, file),
                    "linear_solver: sparse needs SUNDIALS' KLU solver, and this build has none (configured with "
                    "RIGFLOW_WITH_KLU=OFF); use auto, dense, banded or krylov");
  if (*kind != LinearSolverKind::kAuto && solver.method != SolverMethod::kBdf)
    throw UserError(location_of(node, file), std::string("linear_solver applies to method bdf only (") +
                                                 solver_method_name(solver.method) +
                                                 " solves no linear systems); remove it or use auto");
  solver.linear_solver = *kind;
}

void read_solver(const YAML::Node& node, const std::string& file, const Scope& scope, SolverSpec& solver,
                 ErrorList& errors) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    errors.note(UserError(location_of(node, file), "'solver' must be a mapping"));
    return;
  }
  check_keys(node, kSolverKeys, file, "solver", errors);
  bool method_read = true;
  if (node["method"].IsDefined())
    method_read = errors.attempt([&] {
      const std::string name = node["method"].Scalar();
      const std::optional<SolverMethod> method = solver_method_from_name(name);
      if (!method)
        throw UserError(location_of(node["method"], file), "unknown solver method '" + name +
                                                               "' (bdf, adams, rk4 or euler)" +
                                                               did_you_mean(name, solver_method_names()));
      solver.method = *method;
    });
  auto positive = [&](const char* key, double& target, std::optional<Dimension> dimension) {
    if (!node[key].IsDefined()) return;
    errors.attempt([&] {
      target = read_scalar(node[key], scope, file, {key, dimension, ""});
      if (!(target > 0)) throw UserError(location_of(node[key], file), std::string(key) + " must be positive");
    });
  };
  positive("rtol", solver.rtol, dimension::kNone);
  positive("atol", solver.atol, std::nullopt);  // in the units of the states, which differ
  positive("max_step", solver.max_step, dimension::kTime);
  positive("initial_step", solver.initial_step, dimension::kTime);
  positive("step", solver.step, dimension::kTime);
  if (node["max_steps"].IsDefined())
    errors.attempt([&] {
      const double steps = read_scalar(node["max_steps"], scope, file, {"max_steps", dimension::kNone, ""});
      if (!(steps >= 1)) throw UserError(location_of(node["max_steps"], file), "max_steps must be at least 1");
      solver.max_steps = static_cast<long>(steps);
    });
  // Whether a linear solver applies depends on the method: not judged against one that failed.
  if (node["linear_solver"].IsDefined() && method_read)
    errors.attempt([&] { read_linear_solver(node["linear_solver"], file, solver); });
}

}  // namespace

void read_simulation_section(const YAML::Node& node, const std::string& file, const Scope& scope,
                             SimulationSpec& sim, ErrorList& errors) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    errors.note(UserError(location_of(node, file), "'simulation' must be a mapping"));
    return;
  }
  check_keys(node, kSimulationKeys, file, "simulation", errors);
  bool times_read = true;
  const auto time = [&](const char* key, double& target) {
    if (node[key].IsDefined())
      times_read &= errors.attempt(
          [&] { target = read_scalar(node[key], scope, file, {key, dimension::kTime, ""}); });
  };
  time("t_start", sim.t_start);
  time("t_end", sim.t_end);
  time("dt_out", sim.dt_out);
  if (times_read && !(sim.t_end > sim.t_start)) {
    // Point at whichever of the two the file sets (t_end first), not at the whole section.
    const YAML::Node culprit = node["t_end"].IsDefined() ? node["t_end"] : node["t_start"];
    errors.note(UserError(location_of(culprit.IsDefined() ? culprit : node, file),
                          "t_end must be later than t_start (t_start = " + std::to_string(sim.t_start) +
                              " s, t_end = " + std::to_string(sim.t_end) + " s)"));
  }
  if (times_read && sim.dt_out < 0)
    errors.note(UserError(location_of(node["dt_out"], file), "dt_out must be positive"));
  read_solver(node["solver"], file, scope, sim.solver, errors);
}

}  // namespace rigflow
