// Filter design for the low_pass, high_pass and notch blocks: Butterworth low- and high-pass
// filters of order 1 to 8 and a second-order notch, as continuous transfer functions or as
// discrete second-order sections by the bilinear (Tustin) transform, prewarped so that the
// discrete filter has its analog prototype's gain at the cutoff (or notch) frequency.
//
// Butterworth: the analog prototype's poles are cutoff * exp(i pi (2k + N + 1) / (2N)),
// k = 0 .. N-1 (Butterworth, 1930; the form scipy.signal.butter uses). Tustin maps s to
// (2/T) (z - 1)/(z + 1), a pole p to z = (1 + p T/2)/(1 - p T/2), and the prewarped cutoff is
// (2/T) tan(pi f T) for a cutoff f in Hz. A low-pass has all its zeros at z = -1 and unit gain at
// z = 1; a high-pass zeros at z = 1 and unit gain at z = -1.
// Notch: (s^2 + w0^2) / (s^2 + (w0/Q) s + w0^2), which has zero gain at w0 and a -3 dB width of w0/Q.
#pragma once

#include <Eigen/Core>
#include <string>

namespace rigflow {

enum class FilterKind { kLowPass, kHighPass };

// num and den of the analog filter, highest power of s first. cutoff in rad/s.
struct AnalogFilter {
  Eigen::VectorXd num, den;
};
AnalogFilter butterworth_analog(FilterKind kind, int order, double cutoff);
AnalogFilter notch_analog(double center, double quality);

// Rows [b0 b1 b2 a0 a1 a2] in z^-1, in series (discrete_transfer_function's `sos`). Frequencies in
// Hz, period in s.
Eigen::MatrixXd butterworth_sections(FilterKind kind, int order, double cutoff_hz, double period);
Eigen::MatrixXd notch_sections(double center_hz, double quality, double period);

// What is wrong with a design ("" if nothing): an order outside 1..8, a frequency not positive,
// or at or above the Nyquist frequency 1/(2 period) when period > 0.
std::string filter_design_problem(int order, double frequency_hz, double period);

}  // namespace rigflow
