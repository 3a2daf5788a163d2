// The block registry: YAML `type:` names mapped to factories, with the documentation that
// `rigflow blocks` prints. Users add their own block types with BlockRegistry::add.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/values.h"

namespace rigflow {

// What a parameter's value measures (ParameterDoc::dimension): an SI unit expression ("s", "Hz",
// "rad", "rad/s", "V", "N*m", "kg*m^2", "1" for dimensionless) or one of these words.
inline constexpr const char* kInheritedDimension = "inherited";  // the unit of the signal on a port
inline constexpr const char* kAnyDimension = "any";              // a mix, e.g. a gain matrix
inline constexpr const char* kNotAQuantity = "none";             // text, flags, block names

struct ParameterDoc {
  std::string name;
  std::string type;           // number, integer, boolean, vector, matrix, string, "one of: a, b" (a fixed set of words), ...
  std::string default_value;  // "" means required
  std::string description;
  std::string dimension;      // see above; "" (not stated) is not checked
};

// The dimension a value given for `doc` must have; nullopt where none is checked (inherited, any,
// none, not stated). Throws std::logic_error if `doc.dimension` is not one of the forms above.
std::optional<Dimension> documented_dimension(const ParameterDoc& doc);
// "time (s)", "angular rate (rad/s)", "dimensionless", "inherited from a port", "any", "" for the
// block reference.
std::string dimension_description(const ParameterDoc& doc);

struct PortDoc {
  std::string name;
  std::string width;  // "1", "n", "inherited", ...
  std::string description;
  // The unit of its values where physics fixes it, in SI: "V", "rad/s", "1", or one per element
  // ("rad, rad/s, rad, rad/s"). "" where the block does not fix it: an output's unit may then
  // follow from the inputs' (UnitFlow), and an input takes any. framework/signal_units.h.
  std::string unit = {};
};

// How the units of a block's outputs without a declared unit follow from its inputs and
// parameters (framework/signal_units.cc). Outputs stay unknown where a rule cannot tell.
enum class UnitFlow {
  kNone,          // only the declared units
  kSameAsInputs,  // every output element has the unit of that element of the inputs, which agree (sum)
  kGain,          // the unit of a scalar `k` written with a unit, times the input's
  kIntegrate,     // the input's unit times a second
  kConcatenate,   // the inputs' units one after another (mux)
  kSplit,         // consecutive slices of the input's units (demux)
  kSelect,        // the units of the input's elements the parameter `indices` picks (selector)
  kFromParameter, // the unit the parameter named in BlockDoc::unit_parameter was written in
};

struct BlockDoc {
  std::string type;
  std::string category;  // sources, math, continuous, discrete, control, plants, sinks, ...
  std::string summary;
  std::vector<PortDoc> inputs;
  std::vector<PortDoc> outputs;
  std::vector<ParameterDoc> parameters;
  std::string equations;  // plain text
  UnitFlow unit_flow = UnitFlow::kNone;
  std::string unit_parameter = {};  // for UnitFlow::kFromParameter: parameter names, the first with a unit wins
};

// Choices made when a diagram is built that blocks declare themselves by (build_diagram).
struct BuildOptions {
  // The diagram runs against a rig (`rigflow rt`, `rigflow replay`): the hardware does what an
  // hwio block models offline, so the block passes its input straight through, and says so in
  // its feedthrough (hwio/hardware_block.h).
  bool on_rig = false;
};

// The parameters of one block instance, read from its YAML mapping. Every getter converts to SI
// and reports errors at the key's position. Only keys listed in the block's documentation may be
// read, so the documentation cannot drift from the code.
class BlockParameters {
 public:
  BlockParameters(const YAML::Node& node, std::string file, const Scope& scope, const BlockDoc& doc,
                  std::string block_name, BuildOptions build_options = {});

  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  int integer(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  Eigen::VectorXd vector(const std::string& key) const;
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback) const;
  Eigen::MatrixXd matrix(const std::string& key) const;
  Eigen::MatrixXd matrix(const std::string& key, const Eigen::MatrixXd& fallback) const;
  // Parameters in the unit of a port (a saturation's `lower` and `upper`) cannot be checked
  // against it here, but must agree with one another: throws at the first value of `keys` with a
  // unit other than the first one given ("'upper' must be in the unit of 'lower' (a time), but
  // '5 m/s' is a speed").
  void require_alike(const std::vector<std::string>& keys) const;
  // The raw node, for blocks with structured parameters (e.g. a supervisor's transitions).
  YAML::Node raw(const std::string& key) const;

  // The location of `key`'s value (or of the block, if the key is absent).
  SourceLocation where(const std::string& key = "") const;
  // Throws a UserError at `key`'s position: "block 'NAME': MESSAGE".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  const std::string& block_name() const { return block_name_; }
  const std::string& file() const { return file_; }
  const Scope& scope() const { return scope_; }
  const BuildOptions& build_options() const { return build_options_; }

 private:
  YAML::Node value(const std::string& key) const;  // checks that `key` is documented
  Expected expected(const std::string& key) const;  // the dimension `key` is documented in

  YAML::Node node_;
  std::string file_;
  const Scope& scope_;
  const BlockDoc& doc_;
  std::string block_name_;
  BuildOptions build_options_;
};

using BlockFactory = std::function<std::unique_ptr<Block>(const BlockParameters&)>;

class BlockRegistry {
 public:
  // Registers a block type. Throws std::logic_error if the type name is taken or a parameter's
  // dimension is not a unit or one of the words above.
  void add(BlockDoc doc, BlockFactory factory);
  bool contains(const std::string& type) const { return entries_.count(type) > 0; }
  const BlockDoc& doc(const std::string& type) const;
  const BlockFactory& factory(const std::string& type) const;
  std::vector<std::string> types() const;

 private:
  struct Entry {
    BlockDoc doc;
    BlockFactory factory;
  };
  std::map<std::string, Entry> entries_;
};

// Documentation of the keys every block accepts besides its own (`type`, `initial`).
const std::vector<ParameterDoc>& common_block_keys();

}  // namespace rigflow
