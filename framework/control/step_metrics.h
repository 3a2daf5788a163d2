// Step-response metrics of a sampled signal, with the definitions of MATLAB's `stepinfo` and
// python-control's `step_info` (docs/control.md, "Step metrics", cites both). The step happens
// at step_time; y_initial is the signal there (the last sample at or before it), y_final its
// last sample, A = y_final - y_initial the step's size and sign. Times are from the step.
//
//   rise time       the first time y passes y_initial + 0.9 A, less the first time it passes
//                   y_initial + 0.1 A (both interpolated linearly between samples);
//   settling time   the time after which |y - y_final| stays within band |A| (band 0.02: 2 %),
//                   interpolated where it last enters the band;
//   overshoot       100 (y_peak - y_final) / |A| in the step's direction, at least 0 (percent);
//   undershoot      100 x the largest excursion against the step's direction from y_initial, / |A|;
//   peak, peak time the extreme of y in the step's direction (for a step up from 0, MATLAB's
//                   largest |y|), refined by the parabola through the three samples around it;
//   settling min, max   the extremes of y from the rise (the 90 % crossing) on;
//   steady-state error  r - y at the last sample, given a reference r.
#pragma once

#include <optional>
#include <vector>

namespace rigflow::control {

struct StepMetricsOptions {
  double settling_band = 0.02;  // fraction of |A|
  double rise_low = 0.1, rise_high = 0.9;
};

struct StepMetrics {
  double step_time = 0, initial_value = 0, final_value = 0;
  double rise_time = 0;                       // NaN if y never reaches the upper rise level
  double settling_time = 0;                   // NaN if y is still outside the band before the last sample
  double settling_min = 0, settling_max = 0;  // NaN with the rise time
  double overshoot = 0, undershoot = 0;       // percent
  double peak = 0, peak_time = 0;             // peak_time from the step
  std::optional<double> steady_state_error;   // with a reference
};

// `t` ascending, `y` (and `reference`, if not empty) of the same length. Throws
// std::invalid_argument for sizes that differ, fewer than 3 samples from the step on, or a
// signal that does not move (|A| <= 1e-12 max(1, |y_final|)).
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double step_time,
                         const std::vector<double>& reference = {}, const StepMetricsOptions& options = {});

// The time of the first sample where `reference` differs from its first value, the step's time
// when the signal logs it; nullopt if it never changes.
std::optional<double> first_change_time(const std::vector<double>& t, const std::vector<double>& reference);

}  // namespace rigflow::control
