#include "framework/sweep/sweep_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "framework/loader.h"
#include "framework/values.h"
#include "framework/yaml_reader.h"

namespace rigflow::sweep {

namespace {

const std::vector<std::string> kSweepKeys = {"rigflow_sweep", "diagram", "t_end", "variables", "design",
                                             "samples", "seed", "set", "metrics"};
const std::vector<std::string> kMetricKinds = {"final", "max_abs", "settled", "changes", "events", "value"};

Variable read_variable(const std::string& name, const YAML::Node& node, const std::string& file, const Scope& scope) {
  Variable v;
  v.name = name;
  const SourceLocation where = location_of(node, file);
  if (!node.IsMap() || node.size() != 1)
    throw UserError(where, "variable '" + name + "' needs exactly one of grid, list, uniform, normal");
  const std::string kind = node.begin()->first.Scalar();
  const YAML::Node body = node.begin()->second;
  // The values of one variable are all of one dimension: the first given with a unit sets it.
  auto number = [&](const char* key) {
    if (!body[key].IsDefined()) throw UserError(location_of(body, file), "'" + kind + "' needs '" + key + "'");
    const Quantity q = read_quantity(body[key], scope, file);
    const std::optional<Dimension> so_far =
        v.dimension.known ? std::optional<Dimension>(v.dimension.dimension) : std::nullopt;
    check_dimension(q, {key, so_far, "variable '" + name + "': "}, body[key].Scalar(), location_of(body[key], file));
    if (!v.dimension.known) v.dimension = q.dimension;
    return q.value;
  };
  if (kind == "grid") {
    check_keys(body, {"from", "to", "count"}, file, "grid");
    const double from = number("from"), to = number("to");
    if (!body["count"].IsDefined()) throw UserError(location_of(body, file), "'grid' needs 'count'");
    const double count = read_scalar(body["count"], scope, file, {"count", dimension::kNone, ""});
    if (count < 1 || count != std::floor(count)) throw UserError(location_of(body, file), "'count' must be a positive integer");
    v.kind = Variable::Kind::kGrid;
    for (long i = 0; i < static_cast<long>(count); ++i)
      v.values.push_back(count == 1 ? from : from + (to - from) * static_cast<double>(i) / (count - 1));
  } else if (kind == "list") {
    v.kind = Variable::Kind::kList;
    std::vector<YAML::Node> items;  // a single number is a list of one
    if (body.IsScalar()) items.push_back(body);
    if (body.IsSequence())
      for (const auto& item : body) items.push_back(item);
    if (items.empty() && !body.IsSequence())
      throw UserError(location_of(body, file), "expected a number or a list of numbers");
    for (const YAML::Node& item : items) {
      if (!item.IsScalar()) throw UserError(location_of(item, file), "expected a number in this list");
      const Quantity q = read_quantity(item, scope, file);
      const std::optional<Dimension> so_far =
          v.dimension.known ? std::optional<Dimension>(v.dimension.dimension) : std::nullopt;
      check_dimension(q, {"list", so_far, "variable '" + name + "': "}, item.Scalar(), location_of(item, file));
      if (!v.dimension.known) v.dimension = q.dimension;
      v.values.push_back(q.value);
    }
  } else if (kind == "uniform") {
    check_keys(body, {"low", "high"}, file, "uniform");
    v.kind = Variable::Kind::kUniform;
    v.low = number("low");
    v.high = number("high");
    if (!(v.high > v.low)) throw UserError(location_of(body, file), "'high' must exceed 'low'");
  } else if (kind == "normal") {
    check_keys(body, {"mean", "std"}, file, "normal");
    v.kind = Variable::Kind::kNormal;
    v.mean = number("mean");
    v.deviation = number("std");
    if (!(v.deviation > 0)) throw UserError(location_of(body, file), "'std' must be positive");
  } else {
    throw UserError(location_of(node.begin()->first, file),
                    "unknown variable kind '" + kind + "'" + did_you_mean(kind, {"grid", "list", "uniform", "normal"}));
  }
  return v;
}

Metric read_metric(const std::string& name, const YAML::Node& node, const std::string& file, const Scope& scope) {
  Metric m;
  m.name = name;
  const SourceLocation where = location_of(node, file);
  if (!node.IsMap()) throw UserError(where, "metric '" + name + "' must be a mapping, e.g. {final: plant.x[0]}");
  std::string kind;
  for (const auto& k : kMetricKinds)
    if (node[k].IsDefined()) kind = k;
  if (kind.empty()) throw UserError(where, "metric '" + name + "' needs one of final, max_abs, settled, changes, events, value");
  check_keys(node, kind == "settled" ? std::vector<std::string>{"settled", "target", "band", "by"}
                                     : std::vector<std::string>{kind},
             file, "metric '" + name + "'");
  if (kind == "events") {
    m.kind = Metric::Kind::kEvents;
    return m;
  }
  if (kind == "value") {
    m.kind = Metric::Kind::kValue;
    m.expression = node["value"].Scalar();
    m.target_where = location_of(node["value"], file);
    return m;
  }
  m.signal = parse_endpoint(node[kind].Scalar(), location_of(node[kind], file), false);
  if (kind == "final") m.kind = Metric::Kind::kFinal;
  if (kind == "max_abs") m.kind = Metric::Kind::kMaxAbs;
  if (kind == "changes") m.kind = Metric::Kind::kChanges;
  if (kind == "settled") {
    m.kind = Metric::Kind::kSettled;
    for (const char* key : {"target", "band", "by"})
      if (!node[key].IsDefined()) throw UserError(where, "metric '" + name + "' (settled) needs '" + key + "'");
    m.target_where = location_of(node["target"], file);
    if (node["target"].IsSequence()) {
      for (const auto& e : node["target"]) m.target.push_back(e.Scalar());
    } else {
      m.target.push_back(node["target"].Scalar());
    }
    m.band = read_scalar(node["band"], scope, file);  // in the signal's unit
    m.by = read_scalar(node["by"], scope, file, {"by", dimension::kTime, "metric '" + name + "': "});
  }
  return m;
}

// The dimension a `set:` target takes: a diagram parameter written with a unit (`tau: 0.5 s`),
// or, given the registry, a block parameter ("plant.phase") as its block type documents it.
// nullopt: not checked (a bare diagram parameter, a block parameter in the unit of a port, a
// subsystem instance's parameter, or no registry).
std::optional<Dimension> setting_dimension(const std::string& target, const DiagramSpec& diagram,
                                           const BlockRegistry* registry) {
  if (std::optional<Dimension> declared = diagram.scope->dimension(target)) return declared;
  const size_t dot = target.rfind('.');
  if (!registry || dot == std::string::npos) return std::nullopt;
  const std::string block = target.substr(0, dot), parameter = target.substr(dot + 1);
  for (const BlockSpec& spec : diagram.blocks) {
    if (spec.name != block || !registry->contains(spec.type)) continue;
    for (const auto* docs : {&registry->doc(spec.type).parameters, &common_block_keys()})
      for (const ParameterDoc& doc : *docs)
        if (doc.name == parameter) return documented_dimension(doc);
  }
  return std::nullopt;
}

// A `set:` entry must fit what it sets: `tau: 2*T` with T a time, not an angle.
void check_setting_dimension(const Setting& setting, const std::vector<Variable>& variables,
                             const std::optional<Dimension>& declared) {
  Scope scope;
  for (const Variable& v : variables) scope.set_scalar(v.name, 0.0, v.dimension);
  for (const std::string& expression : setting.expressions) {
    const Quantity probe{0.0, value_dimension(expression, scope, setting.where)};
    check_dimension(probe, {setting.target, declared, ""}, expression, setting.where);
  }
}

// SplitMix64-seeded xorshift: the same sequence on every platform and library.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  uint64_t state_;
};

double sample(const Variable& v, double u, Random& random) {
  if (v.kind == Variable::Kind::kUniform) return v.low + (v.high - v.low) * u;
  // normal: Box-Muller with a second uniform from the stream
  const double u1 = std::max(u, 1e-300), u2 = random.uniform();
  return v.mean + v.deviation * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

SweepSpec load_sweep_file(const std::string& path, const BlockRegistry* registry) {
  SweepSpec spec;
  spec.file = path;
  const std::string text = read_yaml_file_text(path, YamlFileKind::kSweep, {path, 0, 0});
  spec.sweep_text = text;
  const YAML::Node root = parse_yaml_text(text, path, YamlFileKind::kSweep);
  if (!root.IsMap()) throw UserError({path, 1, 1}, "a sweep file must be a YAML mapping");
  check_keys(root, kSweepKeys, path, "sweep");
  if (!root["rigflow_sweep"].IsDefined() || root["rigflow_sweep"].Scalar() != "1")
    throw UserError({path, 1, 1}, "a sweep file starts with 'rigflow_sweep: 1'");
  const Scope scope;
  if (!root["diagram"].IsDefined()) throw UserError({path, 1, 1}, "missing 'diagram: FILE'");
  spec.diagram_path =
      (std::filesystem::path(path).parent_path() / root["diagram"].Scalar()).lexically_normal().string();
  spec.diagram_text = read_yaml_file_text(spec.diagram_path, YamlFileKind::kDiagram, location_of(root["diagram"], path));
  if (root["t_end"].IsDefined()) spec.t_end = read_scalar(root["t_end"], scope, path, {"t_end", dimension::kTime, ""});
  const DiagramSpec diagram = load_diagram_text(spec.diagram_text, spec.diagram_path);
  spec.simulation = diagram.simulation;
  if (spec.t_end > 0) spec.simulation.t_end = spec.t_end;
  const YAML::Node variables = root["variables"];
  if (!variables.IsMap() || variables.size() == 0)
    throw UserError({path, 1, 1}, "'variables' must name at least one variable");
  for (auto it = variables.begin(); it != variables.end(); ++it)
    spec.variables.push_back(read_variable(it->first.Scalar(), it->second, path, scope));
  const std::string design = root["design"].IsDefined() ? root["design"].Scalar() : "grid";
  if (design == "grid") {
    spec.design = Design::kGrid;
  } else if (design == "random") {
    spec.design = Design::kRandom;
  } else if (design == "latin_hypercube") {
    spec.design = Design::kLatinHypercube;
  } else {
    throw UserError(location_of(root["design"], path), "unknown design '" + design + "' (grid, random, latin_hypercube)");
  }
  for (const auto& v : spec.variables) {
    const bool sampled = v.kind == Variable::Kind::kUniform || v.kind == Variable::Kind::kNormal;
    if (spec.design == Design::kGrid && sampled)
      throw UserError(location_of(variables[v.name], path),
                      "variable '" + v.name + "' is random: use design: random or latin_hypercube");
    if (spec.design != Design::kGrid && !sampled)
      throw UserError(location_of(variables[v.name], path),
                      "variable '" + v.name + "' is a grid or list: use design: grid");
  }
  if (spec.design != Design::kGrid) {
    if (!root["samples"].IsDefined()) throw UserError({path, 1, 1}, "a " + design + " design needs 'samples'");
    spec.samples = static_cast<long>(read_scalar(root["samples"], scope, path, {"samples", dimension::kNone, ""}));
    if (spec.samples < 1) throw UserError(location_of(root["samples"], path), "'samples' must be at least 1");
  }
  if (root["seed"].IsDefined())
    spec.seed = static_cast<uint64_t>(read_scalar(root["seed"], scope, path, {"seed", dimension::kNone, ""}));
  const YAML::Node settings = root["set"];
  if (settings.IsDefined()) {
    if (!settings.IsMap()) throw UserError(location_of(settings, path), "'set' must map targets to expressions");
    for (auto it = settings.begin(); it != settings.end(); ++it) {
      Setting s;
      s.target = it->first.Scalar();
      s.where = location_of(it->second, path);
      if (it->second.IsSequence()) {
        s.is_list = true;
        const YAML::Node list = it->second;  // a named copy outlives the iterator's proxy
        for (const auto& e : list) s.expressions.push_back(e.Scalar());
      } else {
        s.expressions.push_back(it->second.Scalar());
      }
      check_setting_dimension(s, spec.variables, setting_dimension(s.target, diagram, registry));
      spec.settings.push_back(s);
    }
  }
  const YAML::Node metrics = root["metrics"];
  if (!metrics.IsMap() || metrics.size() == 0) throw UserError({path, 1, 1}, "'metrics' must name at least one metric");
  for (auto it = metrics.begin(); it != metrics.end(); ++it)
    spec.metrics.push_back(read_metric(it->first.Scalar(), it->second, path, scope));
  return spec;
}

std::vector<RunPoint> expand_runs(const SweepSpec& spec) {
  std::vector<RunPoint> runs;
  const size_t n = spec.variables.size();
  if (spec.design == Design::kGrid) {
    long total = 1;
    for (const auto& v : spec.variables) total *= static_cast<long>(v.values.size());
    for (long r = 0; r < total; ++r) {
      RunPoint p{r, std::vector<double>(n)};
      long rest = r;
      for (size_t i = n; i-- > 0;) {  // the last variable varies fastest
        const long size = static_cast<long>(spec.variables[i].values.size());
        p.values[i] = spec.variables[i].values[rest % size];
        rest /= size;
      }
      runs.push_back(p);
    }
    return runs;
  }
  Random random(spec.seed);
  // Latin hypercube: each variable's range cut into `samples` strata, each stratum used once.
  std::vector<std::vector<long>> strata(n);
  if (spec.design == Design::kLatinHypercube) {
    for (auto& order : strata) {
      order.resize(spec.samples);
      std::iota(order.begin(), order.end(), 0);
      for (long i = spec.samples - 1; i > 0; --i) std::swap(order[i], order[random.next() % (i + 1)]);
    }
  }
  for (long r = 0; r < spec.samples; ++r) {
    RunPoint p{r, std::vector<double>(n)};
    for (size_t i = 0; i < n; ++i) {
      double u = random.uniform();
      if (spec.design == Design::kLatinHypercube) u = (static_cast<double>(strata[i][r]) + u) / spec.samples;
      p.values[i] = sample(spec.variables[i], u, random);
    }
    runs.push_back(p);
  }
  return runs;
}

Scope variable_scope(const SweepSpec& spec, const RunPoint& point) {
  Scope scope;
  for (size_t i = 0; i < spec.variables.size(); ++i) scope.set_scalar(spec.variables[i].name, point.values[i]);
  return scope;
}

std::vector<std::vector<double>> setting_values(const SweepSpec& spec, const RunPoint& point) {
  const Scope scope = variable_scope(spec, point);
  std::vector<std::vector<double>> values;
  for (const auto& s : spec.settings) {
    values.emplace_back();
    for (const auto& expression : s.expressions) values.back().push_back(evaluate_scalar(expression, scope, s.where));
  }
  return values;
}

std::map<std::string, std::string> overrides_for(const SweepSpec& spec, const RunPoint& point) {
  return overrides_from(spec, setting_values(spec, point));
}

std::map<std::string, std::string> overrides_from(const SweepSpec& spec, const std::vector<std::vector<double>>& values) {
  std::map<std::string, std::string> overrides;
  char number[32];
  for (size_t k = 0; k < spec.settings.size(); ++k) {
    const Setting& s = spec.settings[k];
    std::string value = s.is_list ? "[" : "";
    for (size_t i = 0; i < values[k].size(); ++i) {
      std::snprintf(number, sizeof number, "%.17g", values[k][i]);
      value += (i ? ", " : "") + std::string(number);
    }
    overrides[s.target] = s.is_list ? value + "]" : value;
  }
  return overrides;
}

std::string content_hash(const std::string& text) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

}  // namespace rigflow::sweep
