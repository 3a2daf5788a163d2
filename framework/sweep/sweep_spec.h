// A sweep file: which diagram, which variables to vary and how (grid, list, random, Latin
// hypercube), what to set in the diagram from them, and which metrics to record per run.
// See docs/sweep.md.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "framework/diagram_spec.h"
#include "framework/registry.h"

namespace rigflow::sweep {

struct Variable {
  std::string name;
  enum class Kind { kGrid, kList, kUniform, kNormal } kind = Kind::kList;
  std::vector<double> values;  // grid and list
  double low = 0, high = 0;    // uniform
  double mean = 0, deviation = 0;  // normal
  ValueDimension dimension;        // what the values measure, when they were given with a unit
};

enum class Design { kGrid, kRandom, kLatinHypercube };

// One `set:` entry: a diagram override whose value is computed from the variables.
struct Setting {
  std::string target;                    // "block.param" or a diagram parameter name
  std::vector<std::string> expressions;  // one for a scalar, several for a list
  bool is_list = false;
  SourceLocation where;
};

struct Metric {
  std::string name;
  enum class Kind { kFinal, kMaxAbs, kSettled, kChanges, kEvents, kValue } kind = Kind::kFinal;
  Endpoint signal;  // unused for kEvents (zero crossings that fired) and kValue
  std::string expression;  // kValue: an expression over the variables (e.g. a region test)
  std::vector<std::string> target;  // settled: expressions over the variables, per element (one applies to all)
  SourceLocation target_where;
  double band = 0;             // settled: |signal - target| <= band ...
  double by = 0;               // ... for every t >= by
};

struct SweepSpec {
  std::string file;
  std::string sweep_text;    // the sweep file itself, for its provenance hash
  std::string diagram_path;
  std::string diagram_text;  // read once
  std::vector<Variable> variables;
  Design design = Design::kGrid;
  long samples = 0;  // random / latin_hypercube
  uint64_t seed = 1;
  std::vector<Setting> settings;
  std::vector<Metric> metrics;
  double t_end = 0;  // 0: the diagram's own
  // The diagram's simulation settings as loaded (t_end above applied), for the provenance. A
  // `set:` entry that changes a parameter the solver settings use is not reflected here.
  SimulationSpec simulation;
};

// Reads a sweep file. Throws UserError with the file position on any problem. With `registry`,
// a `set:` entry for a block parameter is checked against the dimension that block type
// documents (`plant.phase: 2*T` with T a time is refused); without it, only the diagram's own
// parameters are checked.
SweepSpec load_sweep_file(const std::string& path, const BlockRegistry* registry = nullptr);

// One run of the sweep: its index and the value of each variable (in declaration order).
struct RunPoint {
  long index = 0;
  std::vector<double> values;
};

// Every run of the sweep, in order; deterministic for a given file (and seed).
std::vector<RunPoint> expand_runs(const SweepSpec& spec);

// The variables of one run as expression names.
Scope variable_scope(const SweepSpec& spec, const RunPoint& point);

// The value of every `set:` entry for one run, in the order of spec.settings.
std::vector<std::vector<double>> setting_values(const SweepSpec& spec, const RunPoint& point);

// The diagram overrides for one run ("plant.initial" -> "[0.1, 0, ...]").
std::map<std::string, std::string> overrides_for(const SweepSpec& spec, const RunPoint& point);
// The same from values setting_values already computed.
std::map<std::string, std::string> overrides_from(const SweepSpec& spec, const std::vector<std::vector<double>>& values);

// 64-bit FNV-1a of a text, as 16 hex digits (provenance, not security).
std::string content_hash(const std::string& text);

}  // namespace rigflow::sweep
