#include "framework/diagram.h"

#include <algorithm>
#include <functional>
#include <set>
#include <stdexcept>

namespace rigflow {

namespace {

std::string port_label(const Block& block, int port, bool output) {
  return block.name() + "." + (output ? block.outputs()[port].name : block.inputs()[port].name);
}

std::vector<std::string> port_names(const std::vector<PortDeclaration>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return names;
}

}  // namespace

int Diagram::add_block(std::unique_ptr<Block> block) {
  const std::string block_name = block->name();
  if (block_name.empty()) throw std::invalid_argument("a block needs a name before it is added");
  if (index_.count(block_name)) throw std::invalid_argument("block name '" + block_name + "' is used twice");
  const int index = num_blocks();
  index_[block_name] = index;
  types_.push_back(block->type_name());
  block_locations_.push_back({file, 0, 0});
  sources_.emplace_back(block->inputs().size());
  input_locations_.emplace_back(block->inputs().size());
  initial_states_.emplace_back();
  parameter_values_.emplace_back();
  designs_.emplace_back();
  blocks_.push_back(std::move(block));
  return index;
}

int Diagram::block_index(const std::string& block_name) const {
  auto it = index_.find(block_name);
  return it == index_.end() ? -1 : it->second;
}

void Diagram::connect(const std::string& from_block, const std::string& from_port, const std::string& to_block,
                      const std::string& to_port, int offset, int width) {
  const int from = block_index(from_block), to = block_index(to_block);
  if (from < 0 || to < 0) throw std::invalid_argument("connect: unknown block");
  const int out = blocks_[from]->output_index(from_port), in = blocks_[to]->input_index(to_port);
  if (out < 0 || in < 0) throw std::invalid_argument("connect: unknown port");
  sources_[to][in] = {from, out, offset, width};
}

void Diagram::log(const std::string& block, const std::string& port) {
  const int b = block_index(block);
  if (b < 0) throw std::invalid_argument("log: unknown block '" + block + "'");
  const int p = blocks_[b]->output_index(port);
  if (p < 0) throw std::invalid_argument("log: unknown port '" + port + "'");
  logged_.push_back({block + "." + port, {b, p, 0, -1}, {}});
}

// A block refused the widths of its inputs. Where it wants them all alike ("... must have one
// width", the message convention of sum, product, min_max, switch, logic, relational), the error
// is placed at the wire of the first input whose width differs from input 0's (and, since a
// product takes width-1 inputs too, is not 1 where another width is possible), naming both wires'
// sources and widths. Other refusals (a gain matrix that does not fit) stay at the block.
UserError Diagram::width_refusal(int b, const std::vector<int>& widths, const std::string& why) const {
  const Block& block = *blocks_[b];
  const std::string prefix = "block '" + block.name() + "': ";
  if (why.find("must have one width") == std::string::npos) return UserError(block_locations_[b], prefix + why);
  int culprit = -1;
  for (int pass = 0; pass < 2 && culprit < 0; ++pass)
    for (size_t i = 1; i < widths.size() && culprit < 0; ++i)
      if (widths[i] != widths[0] && input_locations_[b][i].line > 0 && (pass == 1 || widths[i] != 1))
        culprit = static_cast<int>(i);
  if (culprit < 0) return UserError(block_locations_[b], prefix + why);
  const auto wire = [&](int k) {
    const SignalSource& s = sources_[b][k];
    return port_label(*blocks_[s.block], s.port, true) + " (width " + std::to_string(widths[k]) + ") -> " +
           port_label(block, k, false);
  };
  return UserError(input_locations_[b][culprit], prefix + why + "; the wires: " + wire(culprit) + ", " + wire(0));
}

void Diagram::validate() {
  // 1. Every input fed. Checked first, so that an unfed input is reported as such rather than
  // as a width that cannot be inferred.
  // Every unfed input is reported at once.
  ErrorList unfed;
  for (size_t b = 0; b < blocks_.size(); ++b)
    for (size_t i = 0; i < blocks_[b]->inputs().size(); ++i)
      if (sources_[b][i].block < 0)
        unfed.note(UserError(block_locations_[b], "input " + port_label(*blocks_[b], static_cast<int>(i), false) +
                                                      " is not connected: every input must be fed by one wire"));
  unfed.throw_if_any();
  // 2. Algebraic loops, before widths: a loop of inherited-width blocks would otherwise be
  // reported as a width that cannot be inferred, hiding the real problem.
  // Found on ports: output -> fed input -> (feedthrough) -> output.
  const int n = num_blocks();
  std::vector<std::vector<std::pair<int, int>>> consumers(n);  // per block: (block, input) it feeds, by output
  std::vector<std::vector<std::vector<std::pair<int, int>>>> fed_by_output(n);
  for (int b = 0; b < n; ++b) fed_by_output[b].resize(blocks_[b]->outputs().size());
  for (int b = 0; b < n; ++b)
    for (size_t i = 0; i < sources_[b].size(); ++i)
      fed_by_output[sources_[b][i].block][sources_[b][i].port].push_back({b, static_cast<int>(i)});
  enum Colour { kWhite, kGrey, kBlack };
  std::vector<std::vector<Colour>> colour(n);
  for (int b = 0; b < n; ++b) colour[b].assign(blocks_[b]->outputs().size(), kWhite);
  std::vector<std::string> path;
  std::function<void(int, int)> visit = [&](int b, int out) {
    colour[b][out] = kGrey;
    path.push_back(port_label(*blocks_[b], out, true));
    for (auto [to, input] : fed_by_output[b][out]) {
      path.push_back(port_label(*blocks_[to], input, false));
      for (size_t o = 0; o < blocks_[to]->outputs().size(); ++o) {
        if (!blocks_[to]->has_direct_feedthrough(static_cast<int>(o), input)) continue;
        if (colour[to][o] == kGrey) {
          std::string cycle;
          const std::string start = port_label(*blocks_[to], static_cast<int>(o), true);
          auto first = std::find(path.begin(), path.end(), start);
          for (auto it = first; it != path.end(); ++it) cycle += *it + " -> ";
          cycle += start;
          throw UserError(block_locations_[to], "algebraic loop: " + cycle +
                                                    "; every block on it passes its input straight to its output. "
                                                    "Break it with a unit_delay, or with a block whose output does not "
                                                    "depend on its input at the same instant: an integrator, a strictly "
                                                    "proper transfer_function, a state_space with D = 0");
        }
        if (colour[to][o] == kWhite) visit(to, static_cast<int>(o));
      }
      path.pop_back();
    }
    path.pop_back();
    colour[b][out] = kBlack;
  };
  for (int b = 0; b < n; ++b)
    for (size_t o = 0; o < blocks_[b]->outputs().size(); ++o)
      if (colour[b][o] == kWhite) visit(b, static_cast<int>(o));
  // 3. Widths: settle inherited widths in dependency order.
  auto source_width_known = [&](const SignalSource& s) {
    return s.block >= 0 && blocks_[s.block]->outputs()[s.port].width != kInheritedWidth;
  };
  std::vector<bool> resolved(blocks_.size());
  for (size_t b = 0; b < blocks_.size(); ++b) resolved[b] = blocks_[b]->widths_resolved();
  for (bool progress = true; progress;) {
    progress = false;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (resolved[b]) continue;
      std::vector<int> widths;
      bool ready = true;
      for (size_t i = 0; i < sources_[b].size() && ready; ++i) {
        const SignalSource& s = sources_[b][i];
        ready = source_width_known(s);
        if (ready) widths.push_back(s.width >= 0 ? s.width : blocks_[s.block]->outputs()[s.port].width - s.offset);
      }
      if (!ready) continue;
      try {
        blocks_[b]->resolve_widths(widths);
      } catch (const std::invalid_argument& e) {
        throw width_refusal(static_cast<int>(b), widths, e.what());
      }
      resolved[b] = true;
      progress = true;
    }
  }
  // 4. Every width matching; every mismatched input is reported at once.
  ErrorList mismatches;
  const auto refuse = [&](const SourceLocation& where, const std::string& message) {
    mismatches.note(UserError(where, message));
  };
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = *blocks_[b];
    for (size_t i = 0; i < block.inputs().size(); ++i) {
      SignalSource& s = sources_[b][i];
      const std::string input = port_label(block, static_cast<int>(i), false);
      const Block& from = *blocks_[s.block];  // every input is fed (step 1)
      const int source_width = from.outputs()[s.port].width;
      const SourceLocation& where = input_locations_[b][i].line ? input_locations_[b][i] : block_locations_[b];
      if (source_width == kInheritedWidth || block.inputs()[i].width == kInheritedWidth) {
        refuse(where, "cannot infer the width of " + input + ": it depends on itself through a loop; give the block a 'width'");
        continue;
      }
      const std::string output = port_label(from, s.port, true);
      if (s.width < 0) s.width = source_width - s.offset;
      if (s.offset + s.width > source_width)
        refuse(where, "elements [" + std::to_string(s.offset) + ":" + std::to_string(s.offset + s.width) +
                          "] are out of range: " + output + " has width " + std::to_string(source_width));
      else if (s.width != block.inputs()[i].width)
        refuse(where, "width mismatch: " + output + (s.width != source_width ? " (selected elements)" : "") +
                          " has width " + std::to_string(s.width) + " but " + input + " has width " +
                          std::to_string(block.inputs()[i].width));
    }
  }
  mismatches.throw_if_any();
  for (auto& logged : logged_) {
    SignalSource& s = logged.source;
    const int width = blocks_[s.block]->outputs()[s.port].width;
    if (s.width < 0) s.width = width - s.offset;
  }
  // Widths, and with them state and parameter sizes, are final now: the diagram's own copies
  // start from what each block declared (unless already set: validate may run twice).
  for (int b = 0; b < n; ++b) {
    const Block& block = *blocks_[b];
    if (initial_states_[b].size() != block.num_states()) initial_states_[b] = block.initial_state();
    if (parameter_values_[b].size() != block.declared_parameters().size()) {
      parameter_values_[b].clear();
      for (const auto& p : block.declared_parameters()) parameter_values_[b].push_back(p.value);
    }
  }
  validated_ = true;
}

ElementUnits Diagram::output_units(int block, int port) const {
  if (static_cast<size_t>(block) < units_.outputs.size()) return units_.outputs[block][port];
  return ElementUnits(blocks_[block]->outputs()[port].width);
}

ElementUnits Diagram::input_units(int block, int input) const {
  if (static_cast<size_t>(block) < units_.inputs.size()) return units_.inputs[block][input];
  return ElementUnits(blocks_[block]->inputs()[input].width);
}

void Diagram::set_initial_state(int block, const Eigen::VectorXd& x0) {
  const Block& b = *blocks_.at(block);
  if (x0.size() != b.num_states())
    throw std::invalid_argument("initial state of '" + b.name() + "' needs " + std::to_string(b.num_states()) +
                                " values, got " + std::to_string(x0.size()));
  initial_states_[block] = x0;
}

int Diagram::find_block(int from, const std::string& wanted) const {
  // "arm/inner/lqr" looks for "arm/inner/NAME", then "arm/NAME", then "NAME".
  std::string scope = from >= 0 ? blocks_.at(from)->name() : std::string();
  for (;;) {
    const size_t slash = scope.rfind('/');
    if (slash == std::string::npos) return block_index(wanted);
    scope.resize(slash);
    const int found = block_index(scope + "/" + wanted);
    if (found >= 0) return found;
  }
}

// " (did you mean 'k'?)", or without a close spelling the keys the block takes: its parameters
// (the keys every block takes, such as `initial`, are in docs/yaml.md).
std::string key_hint(const std::string& key, const BlockDoc& doc) {
  std::vector<std::string> allowed;
  for (const auto& p : doc.parameters) allowed.push_back(p.name);
  for (const auto& p : common_block_keys()) allowed.push_back(p.name);
  const std::string close = did_you_mean(key, allowed);
  if (!close.empty() || doc.parameters.empty()) return close;
  std::string list;
  for (const auto& p : doc.parameters) list += (list.empty() ? "" : ", ") + p.name;
  return " (its parameters: " + list + ")";
}

namespace {
// Whether `block` failed, or lies inside a subsystem instance that did ("arm/motor" in "arm").
bool refused(const std::set<std::string>& failed, const std::string& block) {
  if (failed.count(block)) return true;
  for (size_t slash = block.find('/'); slash != std::string::npos; slash = block.find('/', slash + 1))
    if (failed.count(block.substr(0, slash))) return true;
  return false;
}
}  // namespace

class DiagramBuilder {
 public:
  DiagramBuilder(const DiagramSpec& spec, const BlockRegistry& registry, const BuildOptions& options)
      : spec_(spec), registry_(registry), options_(options) {}

  Diagram build() {
    diagram_.file = spec_.file;
    diagram_.name = spec_.name;
    diagram_.simulation = spec_.simulation;
    // Every block and every wire is checked before reporting, so that a file with several
    // mistakes gets them all at once, after those the loader found; a wire to a block that
    // failed here or in the loader is not checked (its error would only follow from the block's).
    ErrorList errors;
    for (const UserError& e : spec_.errors) errors.note(e);
    std::set<std::string> failed = spec_.refused_blocks;
    for (const auto& b : spec_.blocks) {
      try {
        create_block(b);
      } catch (const UserError& e) {
        failed.insert(b.name);
        errors.note(e);
      }
    }
    for (const auto& p : spec_.pass_throughs) pass_throughs_[p.block + "." + p.port] = &p;
    for (const auto& w : spec_.wires) {
      if (refused(failed, w.from.block) || refused(failed, w.to.block)) continue;
      try {
        add_wire(w);
      } catch (const UserError& e) {
        errors.note(e);
      }
    }
    errors.throw_if_any();
    for (size_t b = 0; b < diagram_.blocks_.size(); ++b) {
      for (size_t i = 0; i < diagram_.sources_[b].size(); ++i) {
        const Block& block = *diagram_.blocks_[b];
        auto it = feeds_.find(block.name() + "." + block.inputs()[i].name);
        if (it == feeds_.end()) continue;  // reported by validate()
        diagram_.sources_[b][i] = resolve(it->second->from, 0);
        diagram_.input_locations_[b][i] = it->second->from.where;
      }
    }
    for (const auto& e : spec_.log) diagram_.logged_.push_back({e.text, resolve(e, 0), e.units});
    if (spec_.log.empty()) log_everything();
    diagram_.validate();
    for (size_t i = 0; i < spec_.log.size(); ++i) {  // widths are known now
      const size_t n = spec_.log[i].units.size(), width = static_cast<size_t>(diagram_.logged_[i].source.width);
      if (n > 1 && n != width)
        throw UserError(spec_.log[i].where, std::to_string(n) + " units for " + spec_.log[i].text + ", which has " +
                                                std::to_string(width) + " elements (give one unit, or one each)");
    }
    diagram_.units_ = infer_signal_units(diagram_, specs_, registry_);
    for (size_t i = 0; i < spec_.log.size(); ++i) {
      const SignalSource& s = diagram_.logged_[i].source;
      const ElementUnits units = diagram_.output_units(s.block, s.port);
      check_logged_units(spec_.log[i], ElementUnits(units.begin() + s.offset, units.begin() + s.offset + s.width));
    }
    apply_initial_states();
    return std::move(diagram_);
  }

  // The `tunable:` lists, read once the design stage has set the values they range over.
  void read_tunable_lists(Diagram& diagram) const {
    for (std::size_t i = 0; i < specs_.size(); ++i)
      for (auto& mark : read_tunables(*specs_[i], registry_.doc(specs_[i]->type), diagram, static_cast<int>(i)))
        diagram.tunables.push_back(std::move(mark));
  }

 private:
  void create_block(const BlockSpec& b) {
    if (!registry_.contains(b.type))
      throw UserError(location_of(b.node["type"], b.file),
                      "unknown block type '" + b.type + "'" + did_you_mean(b.type, registry_.types()));
    const BlockDoc& doc = registry_.doc(b.type);
    std::vector<std::string> allowed;
    for (const auto& p : doc.parameters) allowed.push_back(p.name);
    for (const auto& p : common_block_keys()) allowed.push_back(p.name);
    // Keys set with --set BLOCK.KEY=VALUE have no position in the file; errors in them are
    // reported against the --set option instead.
    std::string set_on_command_line;
    for (auto it = b.node.begin(); it != b.node.end(); ++it) {
      const std::string key = it->first.Scalar();
      const bool from_set = it->first.Mark().line < 0 || it->second.Mark().line < 0;
      if (from_set) set_on_command_line = key;
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        if (from_set)
          throw UserError("--set " + b.name + "." + key + ": block '" + b.name + "' of type '" + b.type +
                          "' has no parameter '" + key + "'" + did_you_mean(key, allowed));
        throw UserError(location_of(it->first, b.file), "unknown key '" + key + "' for block '" + b.name +
                                                            "' of type '" + b.type + "'" + key_hint(key, doc));
      }
    }
    BlockParameters params(b.node, b.file, *b.scope, doc, b.name, options_);
    std::unique_ptr<Block> block;
    try {
      block = registry_.factory(b.type)(params);
    } catch (const std::invalid_argument& e) {
      throw UserError(b.where, "block '" + b.name + "': " + e.what());
    } catch (const YAML::Exception& e) {  // a factory inspecting a parameter of an unexpected shape
      throw UserError(b.where, "block '" + b.name + "': a parameter has an unexpected form (" + e.msg + ")");
    } catch (const UserError& e) {
      if (e.where().line > 0 || set_on_command_line.empty()) throw;
      throw UserError("--set " + b.name + "." + set_on_command_line + ": " + e.message());
    }
    block->set_name(b.name);
    const int index = diagram_.add_block(std::move(block));
    diagram_.block_locations_[index] = b.where;
    specs_.push_back(&b);
  }

  void apply_initial_states() {
    for (size_t i = 0; i < specs_.size(); ++i) {
      const BlockSpec& b = *specs_[i];
      const YAML::Node initial = b.node["initial"];
      const Block& block = *diagram_.blocks_[i];
      if (!initial.IsDefined()) {
        const std::string problem = block.initial_state_problem(block.initial_state());
        if (!problem.empty())
          throw UserError(b.where, "block '" + b.name + "': " + problem + " (the declared initial state; give 'initial')");
        continue;
      }
      Eigen::VectorXd x0 = read_vector(initial, *b.scope, b.file);
      if (x0.size() != block.num_states())
        throw UserError(location_of(initial, b.file), "block '" + b.name + "': 'initial' has " +
                                                          std::to_string(x0.size()) + " values but the block has " +
                                                          std::to_string(block.num_states()) + " states");
      const std::string problem = block.initial_state_problem(x0);
      if (!problem.empty()) throw UserError(location_of(initial, b.file), "block '" + b.name + "': " + problem);
      diagram_.set_initial_state(static_cast<int>(i), x0);
    }
  }

  void log_everything() {
    for (int b = 0; b < diagram_.num_blocks(); ++b) {
      const Block& block = diagram_.block(b);
      for (size_t p = 0; p < block.outputs().size(); ++p)
        diagram_.logged_.push_back({block.name() + "." + block.outputs()[p].name, {b, static_cast<int>(p), 0, -1}, {}});
    }
  }

  std::vector<std::string> block_names() const {
    std::vector<std::string> names;
    for (const auto& b : spec_.blocks) names.push_back(b.name);
    for (const auto& p : spec_.pass_throughs) names.push_back(p.block);
    return names;
  }

  bool is_instance(const std::string& name) const {
    return std::any_of(spec_.pass_throughs.begin(), spec_.pass_throughs.end(),
                       [&](const PassThroughSpec& p) { return p.block == name; });
  }

  [[noreturn]] void no_such_port(const Endpoint& e, bool want_output) {
    const int b = diagram_.block_index(e.block);
    if (b < 0 && !is_instance(e.block))
      throw UserError(e.where, "no block named '" + e.block + "'" + did_you_mean(e.block, block_names()));
    std::vector<std::string> candidates;
    if (b >= 0) {
      const Block& block = diagram_.block(b);
      candidates = port_names(want_output ? block.outputs() : block.inputs());
      const auto& other = want_output ? block.inputs() : block.outputs();
      for (const auto& p : other)
        if (p.name == e.port)
          throw UserError(e.where, e.port_path() + " is an " + (want_output ? "input" : "output") +
                                       "; a wire runs from an output to an input");
    } else {
      for (const auto& p : spec_.pass_throughs)
        if (p.block == e.block) candidates.push_back(p.port);
    }
    // Without a close match, list what there is ("out" is too far from "output" to be suggested).
    std::string hint = did_you_mean(e.port, candidates);
    const std::string kind = want_output ? "output" : "input";
    if (hint.empty() && candidates.empty()) hint = " (it has no " + kind + "s)";
    if (hint.empty()) {
      hint = " (its " + kind + "s: ";
      for (size_t i = 0; i < candidates.size(); ++i) hint += (i ? ", " : "") + candidates[i];
      hint += ")";
    }
    throw UserError(e.where, "block '" + e.block + "' has no " + kind + " '" + e.port + "'" + hint);
  }

  void add_wire(const WireSpec& w) {
    const std::string to = w.to.port_path();
    if (w.to.count >= 0)
      throw UserError(w.to.where, "a wire's destination takes the whole port; select elements at the source instead");
    const int b = diagram_.block_index(w.to.block);
    if (b >= 0) {
      if (diagram_.block(b).input_index(w.to.port) < 0) no_such_port(w.to, false);
    } else if (!pass_throughs_.count(to)) {
      no_such_port(w.to, false);
    }
    check_source_exists(w.from);
    auto [it, inserted] = feeds_.emplace(to, &w);
    if (!inserted)
      throw UserError(w.to.where, "input " + to + " is fed twice: also by the wire at " + it->second->from.where.str() +
                                      "; every input takes exactly one wire");
  }

  void check_source_exists(const Endpoint& e) {
    const int b = diagram_.block_index(e.block);
    if (b >= 0) {
      if (diagram_.block(b).output_index(e.port) < 0) no_such_port(e, true);
    } else if (!pass_throughs_.count(e.port_path())) {
      no_such_port(e, true);
    }
  }

  // Follows pass-through ports back to a block output, composing element selections.
  SignalSource resolve(const Endpoint& e, int depth) {
    if (depth > 64) throw UserError(e.where, "subsystem ports form a loop through " + e.port_path());
    check_source_exists(e);
    const int b = diagram_.block_index(e.block);
    SignalSource s;
    if (b >= 0) {
      s = {b, diagram_.block(b).output_index(e.port), 0, -1};
    } else {
      auto feed = feeds_.find(e.port_path());
      if (feed == feeds_.end())
        throw UserError(e.where, "subsystem port " + e.port_path() + " is read but nothing feeds it");
      s = resolve(feed->second->from, depth + 1);
    }
    if (e.count >= 0) {
      if (s.width >= 0 && e.first + e.count > s.width)
        throw UserError(e.where, "elements [" + std::to_string(e.first) + ":" + std::to_string(e.first + e.count) +
                                     "] are out of range: " + e.port_path() + " has width " + std::to_string(s.width));
      s.offset += e.first;
      s.width = e.count;
    }
    return s;
  }

  const DiagramSpec& spec_;
  const BlockRegistry& registry_;
  BuildOptions options_;
  Diagram diagram_;
  std::vector<const BlockSpec*> specs_;
  std::map<std::string, const PassThroughSpec*> pass_throughs_;
  std::map<std::string, const WireSpec*> feeds_;  // destination port path -> wire
};

Diagram build_diagram(const DiagramSpec& spec, const BlockRegistry& registry, const BuildOptions& options,
                      DesignReuse* reuse) {
  DiagramBuilder builder(spec, registry, options);
  Diagram diagram = builder.build();
  if (reuse) {
    run_design_stage(diagram, &reuse->cache, reuse->fingerprints);
  } else {
    run_design_stage(diagram);
  }
  builder.read_tunable_lists(diagram);
  return diagram;
}

}  // namespace rigflow
