// The pictures of rigflow analyze's loops (--bode, --nyquist, --nichols FILE): L(jw) of every
// loop analysed, on the grid its margins were computed on (control::loop_grid), drawn with the
// Qt plotter (framework/plot). FILE.png or FILE.svg; FILE.csv writes the points instead
// (loop, w, real, imag, magnitude_db, phase_deg). docs/control.md, "Loop pictures".
//   Bode:    |L| in dB and the phase in degrees against log10 w, two subplots; the 0 dB and
//            -180 deg lines dashed; the phase margin drawn at the gain crossover (from -180 deg
//            to the phase) and the gain margin at the phase crossover (from |L| to 0 dB), labelled.
//   Nyquist: L(jw) for w > 0 (solid) and its mirror for w < 0 (dashed), the unit circle and the
//            critical point -1, equal axes, the view held to |L| <= 5.5.
//   Nichols: the phase against |L| in dB, the critical point (-180 deg, 0 dB).
#pragma once

#include <string>
#include <vector>

#include "framework/control/loop_margins.h"

namespace rigflow::cli {

struct AnalysedLoop {
  std::string signal;
  control::SensitivityModel sensitivity;
  control::LoopMargins margins;
};

enum class LoopPicture { kBode, kNyquist, kNichols };

// Writes FILE for `loops` (at least one). UserError for an extension other than .png, .svg or
// .csv, or a file that cannot be written.
void write_loop_picture(LoopPicture kind, const std::vector<AnalysedLoop>& loops, const std::string& file);

// The phase of `values` in degrees, unwrapped along the grid (no jump above 180 deg between
// neighbours), the first value taken in (-270, 90] so a loop with integrators starts below 0.
std::vector<double> unwrapped_phase_degrees(const std::vector<std::complex<double>>& values);

}  // namespace rigflow::cli
