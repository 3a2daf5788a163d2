// A built diagram: block objects and resolved connections, validated (names, widths, every input
// fed once, no algebraic loop). Still a graph; compile() flattens it into a schedule.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/diagram_spec.h"
#include "framework/registry.h"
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
  Block& mutable_block(int index) { return *blocks_[index]; }
  int block_index(const std::string& name) const;  // -1 if none
  const std::vector<std::string>& block_types() const { return types_; }
  // Where the block was written (file:line:col), for messages about it.
  const SourceLocation& block_location(int index) const { return block_locations_[index]; }
  // sources_[b][i]: what feeds input i of block b.
  const SignalSource& source(int block, int input) const { return sources_[block][input]; }
  const std::vector<LoggedSignal>& logged() const { return logged_; }
  std::vector<LoggedSignal>& mutable_logged() { return logged_; }

  SimulationSpec simulation;
  std::vector<TunableMark> tunables;  // parameters marked `tunable:` (framework/tunable.h)
  std::string name;
  std::string file;

  // Resolves inherited widths and checks every input is fed with a matching width and that
  // there is no algebraic loop. Called by build_diagram; call it yourself after add_block/connect.
  void validate();

 private:
  friend class DiagramBuilder;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<std::string> types_;
  std::vector<SourceLocation> block_locations_;
  std::vector<std::vector<SignalSource>> sources_;
  std::vector<std::vector<SourceLocation>> input_locations_;  // the wire that feeds each input
  std::vector<LoggedSignal> logged_;
  std::map<std::string, int> index_;
};

// Builds the blocks of a spec through `registry` and resolves its wires. Throws UserError.
// Every block factory sees `options` (BlockParameters::build_options).
Diagram build_diagram(const DiagramSpec& spec, const BlockRegistry& registry, const BuildOptions& options = {});

}  // namespace rigflow
