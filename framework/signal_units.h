// The units of signals (issue 14, part 2): declared on block ports where physics fixes them
// (PortDoc::unit), carried along wires and through the blocks that keep or combine them
// (UnitFlow), and checked where a wire joins two declared units that do not fit. A unit that is
// not known stays unknown and raises no alarm.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/error.h"
#include "framework/units.h"

namespace rigflow {

class BlockRegistry;
class Diagram;
struct BlockSpec;
struct Endpoint;

// One per element of a port; nullopt where the unit is not known.
using ElementUnits = std::vector<std::optional<Dimension>>;

// A PortDoc::unit for a port of `width` elements: "" leaves every element unknown, one unit
// applies to all of them, a comma-separated list gives one each. Units are SI ("V", "rad/s",
// "N*m", "1"). Throws std::logic_error on a malformed declaration or a list of the wrong length.
ElementUnits declared_units(const std::string& unit, int width);
// Throws std::logic_error if `unit` is not a valid declaration (BlockRegistry::add).
void check_unit_declaration(const std::string& unit);

// "V", "rad/s", "N*m", "1" (dimensionless): the SI unit rigflow names a dimension by.
std::string unit_symbol(const Dimension& dimension);
// "rad, rad/s, rad, rad/s", or one unit when every element has it; "?" for an unknown element;
// "" when no element is known.
std::string units_text(const ElementUnits& units);

// [block][port]: the units of each output, and of each input (its declared unit where it has
// one, else the unit the wire brings).
struct SignalUnits {
  std::vector<std::vector<ElementUnits>> outputs, inputs;
};

// The units of a validated diagram whose block `b` was built from `specs[b]`, and the checks: a
// wire into an input with a declared unit must carry a unit it accepts (dimension_accepts), and
// the inputs of a block that keeps their unit must agree. Throws UserError at the wire:
// "controller.u carries rad/s, but plant.V expects V".
SignalUnits infer_signal_units(const Diagram& diagram, const std::vector<const BlockSpec*>& specs,
                               const BlockRegistry& registry);

// A log entry's units ({plant.x: [rad, rad/s, rad, rad/s]}) must fit the units its signal
// carries, where those are known. `source` is the signal's units, already sliced to the entry.
void check_logged_units(const Endpoint& entry, const ElementUnits& source);

}  // namespace rigflow
