// A built diagram: block objects and resolved connections, validated (names, widths, every input
// fed once, no algebraic loop). Still a graph; compile() flattens it into a schedule.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/error.h"
#include "framework/design.h"
#include "framework/diagram_spec.h"
#include "framework/registry.h"
#include "framework/signal_units.h"
#include "framework/tunable.h"

namespace rigflow {

// Where an input's values come from: elements [offset, offset + width) of an output port.
struct SignalSource {
  int block = -1;
  int port = -1;
  int offset = 0;
  int width = 0;
};

struct LoggedSignal {
  std::string label;  // "block.port" or "block.port[i:j]"
  SignalSource source;
  std::vector<std::string> units;  // as written in the log entry: none, one for all, or one each
};

class Diagram {
 public:
  Diagram() = default;
  Diagram(Diagram&&) = default;
  Diagram& operator=(Diagram&&) = default;

  // Adds a block (for diagrams assembled in C++). Returns its index.
  int add_block(std::unique_ptr<Block> block);
  // Connects `from_block.from_port[offset:offset+width]` to an input (width -1: whole port).
  void connect(const std::string& from_block, const std::string& from_port, const std::string& to_block,
               const std::string& to_port, int offset = 0, int width = -1);
  void log(const std::string& block, const std::string& port);

  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  const Block& block(int index) const { return *blocks_[index]; }
  int block_index(const std::string& name) const;  // -1 if none
  // The one rule for a block name written in block `from`'s parameters (a plant, an LQR; see
  // docs/yaml.md, "Names"): first inside `from`'s own subsystem, then in each enclosing one
  // outwards, then at the top level. -1 if none.
  int find_block(int from, const std::string& name) const;
  const std::vector<std::string>& block_types() const { return types_; }
  // Where the block was written (file:line:col), for messages about it.
  const SourceLocation& block_location(int index) const { return block_locations_[index]; }
  // sources_[b][i]: what feeds input i of block b.
  const SignalSource& source(int block, int input) const { return sources_[block][input]; }
  // Where the wire that feeds an input was written (line 0 for a diagram assembled in C++).
  const SourceLocation& input_location(int block, int input) const { return input_locations_[block][input]; }
  // The unit of each element of an output, as build_diagram inferred them (framework/
  // signal_units.h); unknown elements are nullopt, and every one is for a diagram assembled in C++.
  ElementUnits output_units(int block, int port) const;
  // The same for an input: its declared unit where it has one, else the unit the wire brings.
  ElementUnits input_units(int block, int input) const;
  const std::vector<LoggedSignal>& logged() const { return logged_; }
  std::vector<LoggedSignal>& mutable_logged() { return logged_; }

  // Per-block values that belong to the diagram, not to the block objects (which never change):
  // initial states (the block's own, or `initial:`), parameter values (declared defaults, or what
  // the design stage set) and design results (null for a block without a design).
  const Eigen::VectorXd& initial_state(int block) const { return initial_states_[block]; }
  // Throws std::invalid_argument for the wrong number of values.
  void set_initial_state(int block, const Eigen::VectorXd& x0);
  const std::vector<Eigen::VectorXd>& parameter_values(int block) const { return parameter_values_[block]; }
  std::vector<Eigen::VectorXd>& mutable_parameter_values(int block) { return parameter_values_[block]; }
  const DesignResult* design(int block) const { return designs_[block].get(); }
  const std::shared_ptr<const DesignResult>& shared_design(int block) const { return designs_[block]; }
  void set_design(int block, std::shared_ptr<const DesignResult> result) { designs_[block] = std::move(result); }
  bool validated() const { return validated_; }
  bool designed() const { return designed_; }
  void mark_designed() { designed_ = true; }

  SimulationSpec simulation;
  std::vector<TunableMark> tunables;  // parameters marked `tunable:` (framework/tunable.h)
  std::string name;
  std::string file;

  // Resolves inherited widths and checks every input is fed with a matching width and that
  // there is no algebraic loop. Called by build_diagram; call it yourself after add_block/connect.
  void validate();

 private:
  friend class DiagramBuilder;
  UserError width_refusal(int block, const std::vector<int>& widths, const std::string& why) const;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<std::string> types_;
  std::vector<SourceLocation> block_locations_;
  std::vector<std::vector<SignalSource>> sources_;
  std::vector<std::vector<SourceLocation>> input_locations_;  // the wire that feeds each input
  std::vector<LoggedSignal> logged_;
  std::map<std::string, int> index_;
  std::vector<Eigen::VectorXd> initial_states_;
  std::vector<std::vector<Eigen::VectorXd>> parameter_values_;
  std::vector<std::shared_ptr<const DesignResult>> designs_;
  SignalUnits units_;  // empty until inferred
  bool validated_ = false;
  bool designed_ = false;
};

// Builds the blocks of a spec through `registry`, resolves its wires, then runs the design
// stage (framework/design.h) and reads the `tunable:` lists, which need the designed values.
// Throws UserError. Every block factory sees `options` (BlockParameters::build_options).
// `reuse` (may be null) carries designs from an earlier build of the same file: a design whose
// inputs' fingerprints (by block name) are unchanged is reused.
struct DesignReuse {
  DesignCache cache;
  std::map<std::string, std::string> fingerprints;  // block name -> what changed in it
};
Diagram build_diagram(const DiagramSpec& spec, const BlockRegistry& registry, const BuildOptions& options = {},
                      DesignReuse* reuse = nullptr);

}  // namespace rigflow
