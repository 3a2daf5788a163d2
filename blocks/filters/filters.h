// low_pass, high_pass and notch: filters designed from a frequency (framework/control/
// filter_design.h), continuous, or discrete with a `period` (prewarped Tustin). A continuous
// filter is a state_space block in controllable canonical form (as transfer_function realises
// its num/den); a discrete one is a discrete_transfer_function of second-order sections.
//   inputs: in (1); outputs: out (1)
//   low_pass, high_pass: cutoff (Hz, the -3 dB point), order (1..8, Butterworth), period (s, 0)
//   notch: frequency (Hz, where the gain is 0), quality (Q = frequency / -3 dB width), period (s, 0)
#pragma once

#include "framework/registry.h"

namespace rigflow {

void register_filter_blocks(BlockRegistry& registry);

}  // namespace rigflow
