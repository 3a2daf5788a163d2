// rigflow analyze FILE [--json] [--nyquist-csv FILE]: the analysis of paper 000 for any diagram.
// It reads the design stage's results (framework/design.h), never a block's own class:
//   - every state-feedback design (lqr, bicycle_turn_lqr) with a linear model: K and the
//     closed-loop eigenvalues of A - B K; for a discrete design (dlqr) those of Ad - Bd K and
//     their magnitudes, which must lie inside the unit circle;
//   - every saturation on the measurement path of such a continuous lqr (fed into its input x directly or
//     through a mux): the describing-function margin alpha_min of equations (8)-(10), the sine
//     amplitude bound obtained by inverting alpha(A) = alpha_min, and the paper's convention
//     level / alpha_min, each labelled; the Nyquist locus of equation (9) to a CSV file;
//   - every estimator (luenberger_observer, kalman_filter): its gain L and the estimator poles,
//     the eigenvalues of A - L C (Ad - L C and their magnitudes when discrete);
//   - every switching design (switch_supervisor): its coefficients (typed or from the closed
//     loop) and threshold;
//   - the loops opened at each --open-at SIGNAL, or without it at every continuous pid's output:
//     gain, phase and delay margins with their crossovers, Ms, Mt and the bandwidth
//     (framework/cli/loop_analysis.h), from the diagram linearised at the state it reaches at
//     t_end (--at end) or at its initial state (--at initial); --bode, --nyquist and --nichols
//     draw them (framework/cli/loop_pictures.h);
//   - with none of these, the feedback wires rigflow draw finds, as places to --open-at.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "blocks/standard_blocks.h"
#include "framework/block_evaluator.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/cli/loop_analysis.h"
#include "framework/cli/loop_pictures.h"
#include "framework/cli/operating_point.h"
#include "framework/compiled_diagram.h"
#include "framework/control/describing_function.h"
#include "framework/design.h"
#include "framework/draw/picture.h"
#include "framework/error.h"
#include "framework/loader.h"
#include "framework/overlay.h"

namespace rigflow::cli {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

struct SaturatedChannel {
  std::string saturation;
  int channel = -1;   // element of the lqr's x
  double level = 0;   // min(upper, -lower) of that element
  bool symmetric = true;
};

// The block and element that produce element `element` of input `input` of block `block`,
// looking through mux blocks (their output is their inputs stacked in order).
std::pair<int, int> producer(const Diagram& d, int block, int input, int element) {
  const SignalSource& s = d.source(block, input);
  int b = s.block, e = s.offset + element;
  while (d.block_types()[b] == "mux") {
    const Block& mux = d.block(b);
    int port = 0;
    while (port < static_cast<int>(mux.inputs().size()) && e >= mux.inputs()[port].width) e -= mux.inputs()[port++].width;
    if (port == static_cast<int>(mux.inputs().size())) break;
    const SignalSource& inner = d.source(b, port);
    b = inner.block;
    e = inner.offset + e;
  }
  return {b, e};
}

// The limits of a saturation block, found by driving it far past them.
std::pair<double, double> saturation_limits(const Block& saturation, int element) {
  BlockEvaluator evaluator(saturation);
  const int width = saturation.inputs()[0].width;
  auto drive = [&](double value) {
    evaluator.set_input(0, Eigen::VectorXd::Constant(width, value));
    evaluator.update_modes();
    return evaluator.output(0)[element];
  };
  return {drive(-std::numeric_limits<double>::max()), drive(std::numeric_limits<double>::max())};
}

// With nothing else to report: the wires that close a loop (as rigflow draw marks them), each
// source a signal to give --open-at.
void name_feedback_loops(const DiagramSpec& spec, const Diagram& d, std::ostream& text,
                         std::vector<std::pair<std::string, std::string>>& keys) {
  std::vector<std::string> wires, signals;
  for (const auto& wire : draw::describe_picture(spec, d).wires) {
    if (!wire.feedback) continue;
    wires.push_back(wire.text);
    const std::string source = wire.text.substr(0, wire.text.find(" -> "));
    if (std::find(signals.begin(), signals.end(), source) == signals.end()) signals.push_back(source);
  }
  text << "nothing to analyse: no lqr, estimator, switching design or continuous pid, and no --open-at.\n";
  if (wires.empty()) {
    text << "no feedback loop found: no wire closes a loop.\n";
  } else {
    text << "feedback loops found (the wires rigflow draw marks as feedback):\n";
    for (const auto& wire : wires) text << "  " << wire << "\n";
    text << "analyse one with";
    for (const auto& signal : signals) text << (signal == signals.front() ? " " : ", or ") << "--open-at " << signal;
    text << "\n";
  }
  keys.emplace_back("feedback_wires", json_strings(wires));
  keys.emplace_back("open_at_candidates", json_strings(signals));
}

}  // namespace

Action add_analyze_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "analyze",
      "LQR gains and closed-loop eigenvalues, estimator poles, saturation margins (describing function), switching "
      "coefficients, and the gain, phase and delay margins of loops opened at a signal or at a pid");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto overlays = std::make_shared<std::vector<std::string>>();
  auto nyquist_csv = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "diagram file")->required();
  cmd->add_flag("--json", *json, "machine-readable output (flat keys lqr.<block>.K, ...)");
  add_overlay_option(cmd, *overlays);
  cmd->add_option("--nyquist-csv", *nyquist_csv, "write the Nyquist locus of equation (9) for every saturated loop");
  auto open_at = std::make_shared<std::vector<std::string>>();
  auto at = std::make_shared<std::string>("end");
  cmd->add_option("--open-at", *open_at,
                  "open the loop at SIGNAL (block, block.port or block.port[i]; repeatable) and report its margins, "
                  "one element at a time for a wider signal; without it, every continuous pid's output u")
      ->allow_extra_args(false);  // one signal per --open-at: FILE may follow it
  cmd->add_option("--at", *at,
                  "operating point of the loops: end (the state the run reaches at t_end) or initial")
      ->check(CLI::IsMember({"end", "initial"}));
  auto pictures = std::make_shared<std::map<LoopPicture, std::string>>();
  cmd->add_option_function<std::string>(
      "--bode", [pictures](const std::string& f) { (*pictures)[LoopPicture::kBode] = f; },
      "draw the Bode diagram of the loops analysed, margins marked (.png or .svg; .csv for the points)");
  cmd->add_option_function<std::string>(
      "--nyquist", [pictures](const std::string& f) { (*pictures)[LoopPicture::kNyquist] = f; },
      "draw the Nyquist diagram of the loops analysed, with the unit circle and -1 (.png, .svg or .csv)");
  cmd->add_option_function<std::string>(
      "--nichols", [pictures](const std::string& f) { (*pictures)[LoopPicture::kNichols] = f; },
      "draw the Nichols chart of the loops analysed (.png, .svg or .csv)");
  return [file, json, overlays, nyquist_csv, open_at, at, pictures]() {
    const DiagramSpec spec = load_diagram_with_overlays(*file, *overlays, {}, command_registry());
    CompiledDiagram compiled(build_diagram(spec, command_registry()));
    const Diagram& d = compiled.diagram();
    std::vector<std::pair<std::string, std::string>> keys;  // JSON key, value
    std::ostringstream text;
    std::ofstream csv;
    if (!nyquist_csv->empty()) {
      csv.open(*nyquist_csv);
      if (!csv) throw UserError("cannot write '" + *nyquist_csv + "'");
      csv << "lqr,saturation,w,real,imag\n";
      csv.precision(17);
    }
    for (int b = 0; b < d.num_blocks(); ++b) {
      const auto* lqr = dynamic_cast<const StateFeedbackDesign*>(d.design(b));
      if (!lqr) continue;
      const std::string name = d.block(b).name();
      text << "lqr " << name << ":\n  K = " << lqr->K.format(Eigen::IOFormat(6, 0, ", ", "; ", "", "", "[", "]"))
           << (!lqr->designed         ? "  (given)\n"
               : lqr->is_discrete() ? "  (designed: discrete LQR (DARE) on the discrete model)\n"
                                    : "  (designed: LQR on the linear model)\n");
      keys.emplace_back("lqr." + name + ".K", json_matrix(lqr->K));
      if (!lqr->has_model()) {
        text << "  no linear model (a fixed state feedback): nothing more to analyse\n";
        continue;
      }
      const Eigen::MatrixXd closed_loop = lqr->A - lqr->B * lqr->K;
      const Eigen::VectorXcd eigenvalues = closed_loop.eigenvalues();
      std::string eigen_json = "[";
      text << (lqr->is_discrete() ? "  closed-loop eigenvalues of Ad - Bd K:" : "  closed-loop eigenvalues of A - B K:");
      for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
        text << " " << eigenvalues[i].real() << (eigenvalues[i].imag() >= 0 ? "+" : "") << eigenvalues[i].imag() << "i";
        eigen_json += std::string(i ? ", " : "") + "[" + json_number(eigenvalues[i].real()) + ", " +
                      json_number(eigenvalues[i].imag()) + "]";
      }
      text << "\n";
      keys.emplace_back("lqr." + name + ".eigenvalues", eigen_json + "]");
      if (lqr->is_discrete()) {
        // A discrete loop is stable when every |eigenvalue| < 1; the describing-function analysis
        // below is for continuous loops.
        std::string magnitudes = "[";
        text << "  discrete, sample period " << lqr->sample_period << " s; |eigenvalues|:";
        for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
          text << " " << std::abs(eigenvalues[i]);
          magnitudes += std::string(i ? ", " : "") + json_number(std::abs(eigenvalues[i]));
        }
        const bool inside = eigenvalues.cwiseAbs().maxCoeff() < 1.0;
        text << (inside ? " (inside the unit circle)\n" : " (NOT inside the unit circle)\n");
        keys.emplace_back("lqr." + name + ".sample_period", json_number(lqr->sample_period));
        keys.emplace_back("lqr." + name + ".eigenvalue_magnitudes", magnitudes + "]");
        continue;
      }

      // Saturations on the measurement path.
      const int n = static_cast<int>(lqr->K.cols());
      for (int j = 0; j < n; ++j) {
        const auto [source, element] = producer(d, b, 0, j);
        if (d.block_types()[source] != "saturation") continue;
        const auto [lower, upper] = saturation_limits(d.block(source), element);
        const double level = std::min(upper, -lower);
        const std::string sat = d.block(source).name();
        text << "saturation " << sat << " (element " << element << ") on " << name << ".x[" << j << "]:\n";
        if (lqr->B.cols() != 1 || !(level > 0)) {
          text << "  not analysed: the describing-function analysis needs one actuator and limits around 0\n";
          continue;
        }
        if (upper != -lower) text << "  limits not symmetric; using the smaller, " << level << "\n";
        const control::LoopGainMargin margin = control::saturation_gain_margin(lqr->A, lqr->B, lqr->K, j);
        const double alpha = margin.alpha_min_nyquist;
        text << "  alpha_min = " << alpha << " (Nyquist, equation (9)); " << margin.alpha_min_eigen
             << " (eigenvalues of A - B K_alpha); -1/alpha_min = " << (alpha > 0 ? -1 / alpha : -INFINITY) << "\n";
        keys.emplace_back("saturation." + sat + ".alpha_min", json_number(alpha));
        keys.emplace_back("saturation." + sat + ".alpha_min_eigen", json_number(margin.alpha_min_eigen));
        keys.emplace_back("saturation." + sat + ".level", json_number(level));
        if (alpha > 0) {
          const double bound = control::saturation_amplitude_for_gain(alpha, level);
          const double paper = level / alpha;
          text << "  amplitude bound, alpha(A) = alpha_min inverted: |A| < " << bound << " ("
               << bound * kDegreesPerRadian << " deg/s if the signal is in rad/s)\n"
               << "  amplitude bound, paper's convention level / alpha_min: |A| < " << paper << " ("
               << paper * kDegreesPerRadian << " deg/s if in rad/s)\n";
          keys.emplace_back("saturation." + sat + ".amplitude_bound", json_number(bound));
          keys.emplace_back("saturation." + sat + ".amplitude_bound_paper_convention", json_number(paper));
        } else {
          text << "  stable for every alpha in (0, 1]: no amplitude bound\n";
          keys.emplace_back("saturation." + sat + ".amplitude_bound", "null");
          keys.emplace_back("saturation." + sat + ".amplitude_bound_paper_convention", "null");
        }
        if (csv.is_open())
          for (const auto& [w, value] : control::nyquist_locus(lqr->A, lqr->B, lqr->K, j, 1e-2, 1e3, 2000))
            csv << name << "," << sat << "," << w << "," << value.real() << "," << value.imag() << "\n";
      }
    }
    for (int b = 0; b < d.num_blocks(); ++b) {
      const auto* estimator = dynamic_cast<const EstimatorDesign*>(d.design(b));
      if (!estimator) continue;
      const std::string name = d.block(b).name(), key = "estimator." + d.block(b).name();
      text << "estimator " << name << " (" << d.block_types()[b] << "):\n";
      if (estimator->L.size() == 0) {
        text << "  " << estimator->gain << ": no fixed gain to analyse\n";
        continue;
      }
      text << "  L = " << estimator->L.format(Eigen::IOFormat(6, 0, ", ", "; ", "", "", "[", "]")) << "  ("
           << estimator->gain << ")\n";
      keys.emplace_back(key + ".L", json_matrix(estimator->L));
      const Eigen::VectorXcd poles = (estimator->A - estimator->L * estimator->C).eigenvalues();
      const bool discrete = estimator->is_discrete();
      std::string poles_json = "[", magnitudes = "[";
      text << (discrete ? "  estimator poles, eigenvalues of Ad - L C:" : "  estimator poles, eigenvalues of A - L C:");
      for (Eigen::Index i = 0; i < poles.size(); ++i) {
        text << " " << poles[i].real() << (poles[i].imag() >= 0 ? "+" : "") << poles[i].imag() << "i";
        poles_json += std::string(i ? ", " : "") + "[" + json_number(poles[i].real()) + ", " +
                      json_number(poles[i].imag()) + "]";
        magnitudes += std::string(i ? ", " : "") + json_number(std::abs(poles[i]));
      }
      text << "\n";
      keys.emplace_back(key + ".poles", poles_json + "]");
      if (discrete) {
        text << "  discrete, sample period " << estimator->sample_period << " s; |poles|:";
        for (Eigen::Index i = 0; i < poles.size(); ++i) text << " " << std::abs(poles[i]);
        text << (poles.cwiseAbs().maxCoeff() < 1.0 ? " (inside the unit circle)\n" : " (NOT inside the unit circle)\n");
        keys.emplace_back(key + ".sample_period", json_number(estimator->sample_period));
        keys.emplace_back(key + ".pole_magnitudes", magnitudes + "]");
      } else {
        text << (poles.real().maxCoeff() < 0.0 ? "  (in the left half plane)\n" : "  (NOT in the left half plane)\n");
      }
    }
    for (int b = 0; b < d.num_blocks(); ++b) {
      const auto* supervisor = dynamic_cast<const SwitchingDesign*>(d.design(b));
      if (!supervisor) continue;
      const std::string name = d.block(b).name();
      text << "switching " << name << ":\n  coefficients = "
           << supervisor->coefficients.transpose().format(Eigen::IOFormat(6, 0, ", ", "", "", "", "[", "]"));
      if (supervisor->times.size())
        text << " at t = "
             << supervisor->times.transpose().format(Eigen::IOFormat(4, 0, ", ", "", "", "", "[", "]"))
             << " s (max over t >= 0 of |exp((A - B K) t)| in the chosen row)";
      text << "\n";
      keys.emplace_back("switching." + name + ".coefficients", json_vector(supervisor->coefficients));
      if (supervisor->times.size())
        keys.emplace_back("switching." + name + ".coefficient_times", json_vector(supervisor->times));
      keys.emplace_back("switching." + name + ".threshold",
                        supervisor->has_threshold ? json_number(supervisor->threshold) : "null");
      if (supervisor->has_threshold) text << "  threshold = " << supervisor->threshold << "\n";
    }
    const std::vector<AnalysedLoop> loops = analyze_loops(compiled, *open_at, *at == "end", text, keys);
    for (const auto& [kind, picture] : *pictures) write_loop_picture(kind, loops, picture);
    if (keys.empty()) name_feedback_loops(spec, d, text, keys);
    if (*json) {
      std::cout << "{";
      for (size_t i = 0; i < keys.size(); ++i)
        std::cout << (i ? ",\n " : "") << json_string(keys[i].first) << ": " << keys[i].second;
      std::cout << "}\n";
    } else {
      std::cout << text.str();
    }
    return 0;
  };
}

}  // namespace rigflow::cli
