// The design an estimator block (kalman_filter, luenberger_observer) left in a built diagram.
#pragma once

#include <stdexcept>
#include <string>

#include "framework/design.h"
#include "framework/diagram.h"

namespace rigflow::testing {

inline const EstimatorDesign& estimator(const Diagram& diagram, const std::string& name) {
  const auto* design = dynamic_cast<const EstimatorDesign*>(diagram.design(diagram.block_index(name)));
  if (!design) throw std::invalid_argument("block '" + name + "' has no estimator design");
  return *design;
}

}  // namespace rigflow::testing
