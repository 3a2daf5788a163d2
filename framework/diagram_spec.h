// A diagram as written: the YAML file read into typed structs, every item with the place in the
// file it came from. Subsystems are already expanded here (their blocks carry the prefix
// "instance/"), so the builder sees only leaf blocks, wires and pass-through ports.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "framework/error.h"
#include "framework/linear_solver.h"
#include "framework/solver_method.h"
#include "framework/values.h"

namespace rigflow {

// One end of a wire or a logged signal: `block.port`, `block.port[i]`, `block.port[i:j]`
// (j exclusive). Inside a subsystem a bare `name` is one of the subsystem's own ports.
struct Endpoint {
  std::string block;
  std::string port;
  int first = 0;
  int count = -1;  // -1: the whole port
  std::string text;
  SourceLocation where;
  std::vector<std::string> units;  // log entries only: one SI unit for every element, or one each

  std::string port_path() const { return block + "." + port; }
};

struct WireSpec {
  Endpoint from;
  Endpoint to;
};

struct BlockSpec {
  std::string name;  // full name, e.g. "pendulum/plant"
  std::string type;
  YAML::Node node;   // the block's mapping
  std::string file;
  SourceLocation where;
  std::shared_ptr<const Scope> scope;
};

// A port of an expanded subsystem instance, e.g. "arm.u": a pass-through, fed once, read by many.
struct PassThroughSpec {
  std::string block;  // the instance name
  std::string port;
  bool is_input = true;
  SourceLocation where;
};

struct SolverSpec {
  SolverMethod method = SolverMethod::kBdf;
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;       // 0: unlimited
  double initial_step = 0.0;   // 0: chosen by CVODE
  double step = 1e-3;          // fixed-step methods
  long max_steps = 500000;     // CVODE steps between outputs
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;  // BDF's Newton iteration
};

struct SimulationSpec {
  double t_start = 0.0;
  double t_end = 10.0;
  double dt_out = 0.0;  // 0: (t_end - t_start) / 1000
  SolverSpec solver;
};

struct DiagramSpec {
  std::string file;
  std::string name;
  std::string description;
  std::vector<BlockSpec> blocks;
  std::vector<PassThroughSpec> pass_throughs;
  std::vector<WireSpec> wires;
  std::vector<Endpoint> log;
  SimulationSpec simulation;
  std::shared_ptr<Scope> scope;  // top-level parameters
  // Loaded with LoadOptions::errors_to_build: the mistakes the loader found, which build_diagram
  // reports together with its own, and the blocks (or subsystem instances) it left out because
  // of them, whose wires build_diagram does not check again.
  std::vector<UserError> errors;
  std::set<std::string> refused_blocks;
};

// Parses "a.out[0:2]" (or, with `allow_bare`, "u"). Throws UserError at `where` on bad syntax.
Endpoint parse_endpoint(const std::string& text, const SourceLocation& where, bool allow_bare);

}  // namespace rigflow
