// The dimension of an expression such as "2*pi*f" or "1/tau": muParser works out the number,
// this works out what it measures, over the same grammar (numbers, names, + - * / ^, comparisons,
// && ||, ?:, parentheses and muParser's functions).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "framework/error.h"
#include "framework/units.h"

namespace rigflow {

// What a value measures. A value built from bare numbers only is not `known`: it is SI in
// whatever unit the parameter it is given for documents, so it fits any dimension.
struct ValueDimension {
  Dimension dimension;
  bool known = false;
};

// The dimension of a name in the expression; nullopt for a bare one (and for pi and e).
using DimensionOfName = std::function<std::optional<Dimension>(const std::string& name)>;
// The number an exponent's text evaluates to (muParser, over the same names).
using EvaluateText = std::function<double(const std::string& text)>;

// Throws UserError at `where` when the expression mixes dimensions ("cannot add a time and an
// angle in 'tau + theta'"), raises a quantity with a unit to a power that is not a plain number,
// or hands a function an argument it does not take (sin of a time). `text` has already been
// evaluated by muParser, so it is well formed.
ValueDimension expression_dimension(const std::string& text, const DimensionOfName& dimension_of,
                                    const EvaluateText& evaluate, const SourceLocation& where);

}  // namespace rigflow
