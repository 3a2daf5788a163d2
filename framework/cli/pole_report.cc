#include "framework/cli/pole_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "framework/cli/commands.h"
#include "framework/control/poles_zeros.h"

namespace rigflow::cli {
namespace pole_report_detail {

std::string complex_list_json(const std::vector<std::complex<double>>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i)
    text += (i ? ", [" : "[") + json_number(values[i].real()) + ", " + json_number(values[i].imag()) + "]";
  return text + "]";
}

std::string numbers_json(const std::vector<control::PoleDescription>& poles, double control::PoleDescription::*field) {
  std::string text = "[";
  for (size_t i = 0; i < poles.size(); ++i) text += (i ? ", " : "") + json_number(poles[i].*field);
  return text + "]";
}

// Six significant digits; "-" for a value that does not exist (the damping of a pole at 0).
std::string cell(double value) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// The zeros, or the reason there are none to compute.
struct Zeros {
  std::vector<std::complex<double>> values;
  std::string note;  // non-empty: not computed
};
Zeros zeros_of(const ModelMatrices& m) {
  if (m.B.cols() != m.C.rows())
    return {{},
            "not computed: transmission zeros are computed for as many outputs as inputs (here " +
                std::to_string(m.C.rows()) + (m.C.rows() == 1 ? " output, " : " outputs, ") +
                std::to_string(m.B.cols()) + (m.B.cols() == 1 ? " input)" : " inputs)")};
  return {control::transmission_zeros(m.A, m.B, m.C, m.D), ""};
}

const char* stability_word(control::Stability s) {
  return s == control::Stability::kStable ? "stable" : s == control::Stability::kMarginal ? "marginal" : "unstable";
}

}  // namespace pole_report_detail

void print_pole_report(std::ostream& out, const ModelMatrices& model) {
  const control::PoleReport report = control::describe_poles(model.A, model.sample_period);
  const bool discrete = model.sample_period > 0;
  out << (discrete ? "poles of Ad (z; damping, natural frequency and time constant of s = ln(z)/T):\n"
                   : "poles of A (damping, natural frequency, time constant):\n");
  // One row: the columns padded to their widths, no trailing blanks.
  const auto row = [&](const std::vector<std::string>& cells) {
    std::ostringstream line;
    line << "  " << std::left;
    const int widths[] = {30, 14, 16, 14};
    for (size_t i = 0; i < cells.size(); ++i) line << std::setw(i < 4 ? widths[i] : 0) << cells[i];
    std::string text = line.str();
    text.erase(text.find_last_not_of(' ') + 1);
    out << text << "\n";
  };
  row({"pole", "damping", "wn (rad/s)", "tau (s)", discrete ? "|z|" : ""});
  for (const auto& p : report.poles) {
    std::ostringstream pole;
    pole.precision(6);
    pole << p.pole.real();
    if (p.pole.imag() != 0) pole << (p.pole.imag() > 0 ? " + " : " - ") << std::abs(p.pole.imag()) << "i";
    row({pole.str(), pole_report_detail::cell(p.damping), pole_report_detail::cell(p.natural_frequency),
         pole_report_detail::cell(p.time_constant), discrete ? pole_report_detail::cell(p.magnitude) : ""});
  }
  const pole_report_detail::Zeros zeros = pole_report_detail::zeros_of(model);
  out << "transmission zeros (between the chosen inputs and outputs): ";
  if (!zeros.note.empty()) {
    out << zeros.note << "\n";
  } else if (zeros.values.empty()) {
    out << "none\n";
  } else {
    bool first = true;
    for (const auto& zero : zeros.values) {
      if (zero.imag() < 0) continue;  // a conjugate pair is written once
      out << (first ? "" : ", ") << control::pole_text(zero);
      first = false;
    }
    out << "\n";
  }
  out << "verdict: " << report.verdict << "\n";
}

std::string pole_report_json(const ModelMatrices& model, const std::string& prefix) {
  const control::PoleReport report = control::describe_poles(model.A, model.sample_period);
  std::vector<std::complex<double>> poles;
  for (const auto& p : report.poles) poles.push_back(p.pole);
  const auto key = [&](const std::string& name) { return ", " + json_string(prefix + name) + ": "; };
  std::string text =
      key("poles") + pole_report_detail::complex_list_json(poles) + key("damping") +
      pole_report_detail::numbers_json(report.poles, &control::PoleDescription::damping) + key("natural_frequency") +
      pole_report_detail::numbers_json(report.poles, &control::PoleDescription::natural_frequency) +
      key("time_constant") + pole_report_detail::numbers_json(report.poles, &control::PoleDescription::time_constant);
  const pole_report_detail::Zeros zeros = pole_report_detail::zeros_of(model);
  text += key("zeros") + (zeros.note.empty() ? pole_report_detail::complex_list_json(zeros.values) : "null");
  if (!zeros.note.empty()) text += key("zeros_note") + json_string(zeros.note);
  text += key("stability") + json_string(pole_report_detail::stability_word(report.stability)) + key("verdict") +
          json_string(report.verdict) + key("unstable_poles") +
          pole_report_detail::complex_list_json(report.unstable_poles);
  return text;
}

}  // namespace rigflow::cli
