// The loop margins of rigflow analyze (framework/cli/loop_analysis.h).
#include "framework/cli/loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "framework/cli/commands.h"
#include "framework/cli/operating_point.h"
#include "framework/control/linearize.h"
#include "framework/control/loop_margins.h"
#include "framework/control/poles_zeros.h"
#include "framework/error.h"
#include "framework/simulator.h"

namespace rigflow::cli {
namespace {

// Discards the rows of a run whose final state is all that is wanted.
class NoSink : public ResultSink {
 public:
  void begin(const std::vector<std::string>&) override {}
  void write(double, const double*) override {}
};

// The continuous state the loops are linearised at: the initial one, or the one reached at t_end.
Eigen::VectorXd operating_state(const CompiledDiagram& compiled, bool at_end) {
  if (!at_end) return compiled.make_workspace().states;
  Simulator simulator(compiled, compiled.diagram().simulation);
  NoSink sink;
  try {
    simulator.run(sink);
  } catch (const std::exception& e) {
    throw UserError(std::string("analyze: the run to t_end for the loops' operating point failed: ") + e.what() +
                    " (try --at initial)");
  }
  return simulator.workspace().states;
}

// A UserError naming the block or port of SIGNAL that does not exist, with a did-you-mean.
void check_signal(const Diagram& d, const std::string& signal) {
  std::string name = signal.substr(0, signal.find('['));
  if (d.block_index(name) >= 0) return;
  const size_t dot = name.rfind('.');
  const std::string block = dot == std::string::npos ? name : name.substr(0, dot);
  const int b = d.block_index(block);
  if (b < 0) {
    std::vector<std::string> names;
    for (int i = 0; i < d.num_blocks(); ++i) names.push_back(d.block(i).name());
    throw UserError("--open-at " + signal + ": no block called '" + block + "'" + did_you_mean(block, names));
  }
  std::vector<std::string> ports;
  for (const auto& port : d.block(b).outputs()) ports.push_back(port.name);
  if (std::find(ports.begin(), ports.end(), name.substr(dot + 1)) == ports.end())
    throw UserError("--open-at " + signal + ": block '" + block + "' has no output '" + name.substr(dot + 1) + "'" +
                    did_you_mean(name.substr(dot + 1), ports));
}

// The sensitivity at SIGNAL, every element: linearize_diagram adds the perturbation d to the
// value the block computes and reads the signal after it, so the transfer d -> signal is
// S = (I + L)^-1.
control::LinearModel linearised_at(const CompiledDiagram& compiled, const Eigen::VectorXd& x0,
                                   const std::string& signal) {
  check_signal(compiled.diagram(), signal);
  control::LinearModel model;
  try {
    model = control::linearize_diagram(compiled, x0, {signal}, {signal}, compiled.diagram().simulation.t_start);
  } catch (const std::exception& e) {
    throw UserError("--open-at " + signal + ": the linearisation failed: " + e.what());
  }
  if (!model.A.allFinite() || !model.B.allFinite() || !model.C.allFinite() || !model.D.allFinite())
    throw UserError("--open-at " + signal + ": the linearisation is not finite (a block's derivative or output is "
                    "infinite or NaN near the operating point; try --at initial or --at end)");
  return model;
}

// The diagonal element `element` of that model: the loop opened at one element with the others
// closed, whose S is 1 / (1 + L_element).
control::SensitivityModel element_of(const control::LinearModel& model, int element) {
  return {model.A, model.B.col(element), model.C.row(element), model.D.block(element, element, 1, 1)};
}

// Six significant digits, for the text report.
std::string short_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string frequency_text(double w) { return std::isfinite(w) ? " at " + short_number(w) + " rad/s" : ""; }

// The margins of the loop opened at SIGNAL, as text and JSON keys loops.<signal>.*.
void report_loop(const control::LoopMargins& m, const std::vector<double>& grid, const std::string& signal,
                 std::ostream& text, std::vector<std::pair<std::string, std::string>>& keys) {
  const std::string band = " on " + short_number(grid.front()) + " .. " + short_number(grid.back()) + " rad/s";
  const std::string no_phase_crossover = "the phase of L never reaches -180 deg" + band + " (no phase crossover)";
  const std::string no_gain_crossover = "|L| never crosses 1" + band + " (no gain crossover)";
  if (std::isfinite(m.gain_margin))
    text << "  gain margin " << short_number(m.gain_margin) << " (" << short_number(m.gain_margin_db) << " dB)"
         << frequency_text(m.phase_crossover) << "\n";
  else
    text << "  gain margin infinite: " << no_phase_crossover << "\n";
  if (std::isfinite(m.phase_margin))
    text << "  phase margin " << short_number(m.phase_margin) << " deg" << frequency_text(m.gain_crossover)
         << "; delay margin " << short_number(m.delay_margin) << " s\n";
  else
    text << "  phase and delay margins infinite: " << no_gain_crossover << "\n";
  text << "  disk margin " << short_number(m.disk_margin) << frequency_text(m.disk_margin_frequency) << ": gains "
       << short_number(m.disk_gain_margin_low) << " .. "
       << (std::isfinite(m.disk_gain_margin_high) ? short_number(m.disk_gain_margin_high) : std::string("inf"))
       << ", phase +-" << short_number(m.disk_phase_margin) << " deg\n";
  text << "  Ms = " << short_number(m.sensitivity_peak) << frequency_text(m.sensitivity_peak_frequency)
       << ", Mt = " << short_number(m.complementary_sensitivity_peak)
       << frequency_text(m.complementary_sensitivity_peak_frequency) << "; bandwidth "
       << (std::isfinite(m.bandwidth) ? short_number(m.bandwidth) + " rad/s" : "not reached") << "\n";
  const std::string key = "loops." + signal + ".";
  keys.emplace_back(key + "gain_margin", json_number(m.gain_margin));
  keys.emplace_back(key + "gain_margin_db", json_number(m.gain_margin_db));
  keys.emplace_back(key + "phase_crossover", json_number(m.phase_crossover));
  keys.emplace_back(key + "phase_margin", json_number(m.phase_margin));
  keys.emplace_back(key + "gain_crossover", json_number(m.gain_crossover));
  keys.emplace_back(key + "delay_margin", json_number(m.delay_margin));
  keys.emplace_back(key + "sensitivity_peak", json_number(m.sensitivity_peak));
  keys.emplace_back(key + "sensitivity_peak_frequency", json_number(m.sensitivity_peak_frequency));
  keys.emplace_back(key + "complementary_sensitivity_peak", json_number(m.complementary_sensitivity_peak));
  keys.emplace_back(key + "complementary_sensitivity_peak_frequency",
                    json_number(m.complementary_sensitivity_peak_frequency));
  keys.emplace_back(key + "bandwidth", json_number(m.bandwidth));
  keys.emplace_back(key + "disk_margin", json_number(m.disk_margin));
  keys.emplace_back(key + "disk_margin_frequency", json_number(m.disk_margin_frequency));
  keys.emplace_back(key + "disk_gain_margin", "[" + json_number(m.disk_gain_margin_low) + ", " +
                                                  json_number(m.disk_gain_margin_high) + "]");
  keys.emplace_back(key + "disk_phase_margin", json_number(m.disk_phase_margin));
  if (!std::isfinite(m.gain_margin)) keys.emplace_back(key + "gain_margin_note", json_string(no_phase_crossover));
  if (!std::isfinite(m.phase_margin)) keys.emplace_back(key + "phase_margin_note", json_string(no_gain_crossover));
  keys.emplace_back(key + "frequency_band", json_vector(Eigen::Vector2d(grid.front(), grid.back())));
  keys.emplace_back(key + "gain_crossovers", json_vector(Eigen::Map<const Eigen::VectorXd>(
                                                 m.gain_crossovers.data(), m.gain_crossovers.size())));
  keys.emplace_back(key + "phase_crossovers", json_vector(Eigen::Map<const Eigen::VectorXd>(
                                                  m.phase_crossovers.data(), m.phase_crossovers.size())));
}

}  // namespace

// The loops: every --open-at signal (errors for a signal on no loop), or else the output of
// every continuous pid (a note for one whose loop is open at the operating point).
std::vector<AnalysedLoop> analyze_loops(const CompiledDiagram& compiled, const std::vector<std::string>& open_at,
                                        bool at_end, std::ostream& text,
                                        std::vector<std::pair<std::string, std::string>>& keys) {
  const Diagram& d = compiled.diagram();
  std::vector<std::string> signals = open_at;
  const bool automatic = open_at.empty();
  for (int b = 0; automatic && b < d.num_blocks(); ++b) {
    if (d.block_types()[b] != "pid") continue;
    if (d.block(b).sample_period() != 0.0) {
      text << "loop at " << d.block(b).name() << ".u: not analysed (a discrete pid; the linearisation holds its "
           << "sampled output)\n";
      keys.emplace_back("loops." + d.block(b).name() + ".u.not_analysed", json_string("discrete pid"));
      continue;
    }
    signals.push_back(d.block(b).name() + ".u");
  }
  std::vector<AnalysedLoop> analysed;
  if (signals.empty()) return analysed;
  const Eigen::VectorXd x0 = operating_state(compiled, at_end);
  const std::string where = at_end ? "the state at t_end = " + short_number(d.simulation.t_end) + " s"
                                   : "the initial state";
  for (const auto& requested : signals) {
    const control::LinearModel model = linearised_at(compiled, x0, requested);
    const int width = static_cast<int>(model.B.cols());
    if (width > 1) {
      text << "signal " << requested << " has " << width << " elements: loop-at-a-time margins, each element "
           << "opened with the others closed\n";
      keys.emplace_back("loops." + requested + ".loop_at_a_time", json_number(width));
    }
    const size_t analysed_before = analysed.size();
    for (int element = 0; element < width; ++element) {
      const std::string signal = width > 1 ? requested + "[" + std::to_string(element) + "]" : requested;
      const control::SensitivityModel S = element_of(model, element);
      if (control::loop_is_open(S)) {
        const std::string why =
            "the loop gain is zero at the operating point: the signal is on no feedback loop, or a block on the loop "
            "has zero slope there (a pid or saturation at its limit, a quantizer) or holds a sampled value (a "
            "discrete block)";
        if (!automatic && width == 1) throw UserError("--open-at " + signal + ": " + why + "; at " + where);
        text << "loop at " << signal << ": not analysed; " << why << "\n";
        keys.emplace_back("loops." + signal + ".not_analysed", json_string(why));
        continue;
      }
      text << "loop opened at " << signal << " (L = 1/S - 1, linearised at " << where << "):\n";
      AnalysedLoop loop{signal, S, control::margins_from_sensitivity(S)};
      report_loop(loop.margins, control::loop_grid(S), signal, text, keys);
      // The poles of S are those of the closed loop: margins only guarantee anything if it is stable.
      const control::PoleReport closed = control::describe_poles(S.A);
      text << "  closed loop " << closed.verdict
           << (closed.stability == control::Stability::kStable ? "\n" : "; the margins above guarantee nothing\n");
      keys.emplace_back("loops." + signal + ".closed_loop_verdict", json_string(closed.verdict));
      analysed.push_back(std::move(loop));
    }
    if (!automatic && width > 1 && analysed.size() == analysed_before)
      throw UserError("--open-at " + requested + ": the loop gain is zero at every one of its " +
                      std::to_string(width) + " elements at " + where + ": the signal is on no feedback loop there");
  }
  return analysed;
}

}  // namespace rigflow::cli
