#include "framework/non_finite.h"

#include <cmath>

namespace rigflow {

std::string non_finite_signal(const CompiledDiagram& compiled, const Workspace& ws) {
  for (int b : compiled.evaluation_order()) {
    const Block& block = compiled.diagram().block(b);
    for (size_t p = 0; p < block.outputs().size(); ++p) {
      const double* values = ws.signals.data() + compiled.output_offset(b, static_cast<int>(p));
      for (int i = 0; i < block.outputs()[p].width; ++i) {
        if (std::isfinite(values[i])) continue;
        return block.name() + "." + block.outputs()[p].name + "[" + std::to_string(i) + "] became " +
               (std::isnan(values[i]) ? "nan" : values[i] > 0 ? "inf" : "-inf");
      }
    }
  }
  return "";
}

}  // namespace rigflow
