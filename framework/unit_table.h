// The units a value may be written in (docs/yaml.md, "Units"): the symbols of the SI brochure
// (9th edition, 2019) for the SI base and derived units this framework's dimensions can hold,
// the units accepted for use with the SI that engineers type (min, h, deg, rpm, ...), every SI
// prefix on the units that take one, and the spellings a keyboard allows (u for µ, ohm for Ω).
// parse_unit (units.h) reads its factors from this table, and the dimension checks use them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/units.h"

namespace rigflow {

struct UnitEntry {
  std::string symbol;                // as printed in the SI brochure: "Ω", "µ" never appears here
  std::vector<std::string> aliases;  // other spellings of the same unit: "ohm", "Ohm"
  std::string name;                  // "ohm"
  std::string definition;            // the definition the scale comes from: "V/A", "π/180 rad"
  Unit unit;                         // its SI scale and dimension
  bool takes_prefixes = false;       // whether kΩ, mH, µs, ... exist
};

// In documentation order: SI base units, SI derived units, units accepted for use with the SI.
const std::vector<UnitEntry>& unit_entries();

// Every spelling parse_unit accepts for one factor, prefixed ones included: "mH", "kohm", "us".
const std::map<std::string, Unit>& unit_symbols();

// The SI prefixes: symbol (with its keyboard spelling when there is one) and power of ten.
struct UnitPrefix {
  std::vector<std::string> spellings;  // {"µ", "μ", "u"}: the micro sign, the Greek mu, ASCII
  std::string name;
  int exponent;
};
const std::vector<UnitPrefix>& unit_prefixes();

// The section of docs/yaml.md between its "units" markers (`rigflow blocks --units`).
std::string units_markdown();

}  // namespace rigflow
