// figure_maker: draws one of the papers' figures from what the rigflow commands wrote
// (examples/figures/make_figures.sh runs those commands, then this program). For every figure it
// writes OUT.png, OUT.svg and OUT.csv, the latter holding exactly the drawn series:
//   subplot,series,x,y      (one row per point; subplot 0 is the top one)
// and OUT.axes.csv, the plot rectangle of each subplot in the PNG (pixels) and its data ranges.
//
//   figure_maker nyquist         OUT analyze.json nyquist.csv   paper 000 Fig. 5
//   figure_maker tlip_states     OUT switching_run.csv          paper 000 Fig. 7
//   figure_maker region          OUT region_sweep.csv analyze.json   region of attraction, eq. (19)
//   figure_maker steer_lean      OUT turn_sweep.csv             paper 002 Fig. 4
//   figure_maker lean_torque     OUT turn_sweep.csv             paper 002 Fig. 5
//   figure_maker trajectory      OUT turn_run.csv               paper 002 Fig. 6
//   figure_maker lean_response   OUT turn_run.csv straight_run.csv   paper 002 Fig. 7
//   figure_maker steer_response  OUT turn_run.csv straight_run.csv   paper 002 Fig. 8
//   figure_maker fit             OUT comparison.csv (rigflow fit --compare) issue 17's validation
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>

#include "examples/figures/figure_data.h"
#include "framework/error.h"
#include "framework/plot/figure.h"

namespace rigflow::figures {
namespace {

using plot::Figure;
using plot::LineStyle;
using plot::MarkerShape;

constexpr double kDegree = 3.14159265358979323846 / 180;

plot::SeriesStyle style(LineStyle line, MarkerShape marker = MarkerShape::kNone, double width = 1.8) {
  plot::SeriesStyle s;
  s.style = line;
  s.marker = marker;
  s.width = width;
  return s;
}

std::vector<double> scaled(std::vector<double> values, double factor) {
  for (double& v : values) v *= factor;
  return values;
}

// Writes OUT.png, OUT.svg and OUT.csv (the series as drawn).
void save(const Figure& figure, const std::string& out, int width, int height) {
  figure.save(out + ".png", width, height);
  figure.save(out + ".svg", width, height);
  std::ofstream csv(out + ".csv");
  csv << "subplot,series,x,y\n";
  char number[64];
  for (int a = 0; a < figure.subplot_count(); ++a)
    for (const plot::Series& s : figure.axes(a).series())
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (s.name.find_first_of(",\"\n") != std::string::npos)
          throw UserError("series name '" + s.name + "' cannot go into a CSV cell unquoted");
        std::snprintf(number, sizeof number, "%.17g,%.17g", s.x[i], s.y[i]);
        csv << a << ',' << s.name << ',' << number << '\n';
      }
  if (!csv) throw UserError("cannot write " + out + ".csv");
  // Where each subplot's plot rectangle lies in the PNG and the data ranges at its edges, so
  // that a test can find every exported point in the picture.
  std::ofstream axes(out + ".axes.csv");
  axes << "subplot,left,top,width,height,x_min,x_max,y_min,y_max\n";
  const std::vector<plot::AxesGeometry> layout = figure.layout(width, height);
  for (size_t a = 0; a < layout.size(); ++a) {
    const plot::AxesGeometry& g = layout[a];
    char row[400];
    std::snprintf(row, sizeof row, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", a, g.left, g.top, g.width,
                  g.height, g.x_min, g.x_max, g.y_min, g.y_max);
    axes << row;
  }
  if (!axes) throw UserError("cannot write " + out + ".axes.csv");
  std::cout << "wrote " << out << ".png, .svg, .csv, .axes.csv\n";
}

// Paper 000, Fig. 5: the locus of the right-hand side of equation (9), k2 g2 / (1 + k1 g1 +
// k3 g3 + k4 g4), and the locus of its left-hand side -1/alpha, the half-line from -1 to minus
// infinity (0 < alpha <= 1); they meet at -1/alpha_min.
void nyquist(const std::string& out, const std::vector<std::string>& in) {
  const Table locus = read_table(in.at(1));
  const double alpha_min = json_numbers(in.at(0), "saturation.gyro.alpha_min").at(0);
  const std::vector<double> re = locus.numbers("real"), im = locus.numbers("imag");
  Figure figure;
  figure.title("Paper 000, Fig. 5: Nyquist plot of equation (9)");
  auto& ax = figure.axes(0);
  ax.x_label("real part [–]").y_label("imaginary part [–]");
  ax.line("k2 g2 / (1 + k1 g1 + k3 g3 + k4 g4) for ω > 0", re, im);
  ax.line("the same for ω < 0", re, scaled(im, -1), style(LineStyle::kDashed));
  ax.line("−1/α for 0 < α ≤ 1", {-1.0, -1e6}, {0.0, 0.0}, style(LineStyle::kSolid, MarkerShape::kNone, 3.2));
  char label[64];
  std::snprintf(label, sizeof label, "−1/α_min = −%.4f (α_min = %.4f)", 1 / alpha_min, alpha_min);
  ax.line(label, {-1 / alpha_min}, {0.0}, style(LineStyle::kNone, MarkerShape::kCircle));
  ax.x_range(-1.25, 0.15).y_range(-0.6, 0.85).equal_aspect();  // room for the legend
  save(figure, out, 900, 750);
}

// The instant the supervisor left its first mode: its first zero crossing in the events sidecar
// `rigflow run` writes beside the results; the mode column says which mode it entered.
double first_switch(const std::string& run_path, const Table& run, double* mode_after) {
  const std::vector<double> t = run.numbers("t"), mode = run.numbers("supervisor.mode[0]");
  size_t i = 1;
  while (i < t.size() && mode[i] == mode[0]) ++i;
  if (i == t.size()) return std::nan("");
  *mode_after = mode[i];
  const Table events = read_table(run_path.substr(0, run_path.size() - 4) + ".events.csv");
  const std::vector<std::string> blocks = events.texts("block");
  const std::vector<double> times = events.numbers("t");
  for (size_t e = 0; e < blocks.size(); ++e)
    if (blocks[e] == "supervisor") return times[e];
  throw UserError(events.path + ": the supervisor switched but no event says when");
}

// Paper 000, Fig. 7: the states of the switching experiment; the waist is held until the centre
// of mass passes over the edge, then the momentum LQR takes over.
void tlip_states(const std::string& out, const std::vector<std::string>& in) {
  const Table run = read_table(in.at(0));
  const std::vector<double> t = run.numbers("t");
  Figure figure(2);
  figure.title("Paper 000, Fig. 7: states after switching to momentum balancing");
  figure.axes(0).y_label("angle [rad]").line("θ1", t, run.numbers("plant.x[0]")).line("θ2", t, run.numbers("plant.x[2]"));
  figure.axes(1).y_label("rate [rad/s]").line("θ1'", t, run.numbers("plant.x[1]")).line("θ2'", t, run.numbers("plant.x[3]"));
  figure.axes(1).x_label("time [s]");
  double mode = 0;
  const double switched = first_switch(in.at(0), run, &mode);
  if (std::isfinite(switched)) {
    const std::string what = mode == 1 ? "momentum balancing" : "step needed";
    for (int a = 0; a < 2; ++a) figure.axes(a).event(switched, a == 0 ? what : "");
  }
  save(figure, out, 1000, 700);
}

// The region of attraction: which post-push states balance, next to equation (19) in the
// (theta1 - theta10, theta1') plane (theta2, theta2' at the equilibrium), whose boundary is
// c1 |x1| + c2 |x2| = threshold with the coefficients `rigflow analyze` computed.
void region(const std::string& out, const std::vector<std::string>& in) {
  const Table sweep = read_table(in.at(0));
  const std::vector<double> c = json_numbers(in.at(1), "switching.supervisor.coefficients");
  const double threshold = json_numbers(in.at(1), "switching.supervisor.threshold").at(0);
  const std::vector<double> x1 = sweep.numbers("d_theta1"), x2 = sweep.numbers("d_rate1");
  const std::vector<std::string> status = sweep.texts("status"), balanced = sweep.texts("balanced");
  std::vector<double> ok_x, ok_y, bad_x, bad_y;
  for (size_t i = 0; i < x1.size(); ++i) {
    const bool ok = status[i] == "ok" && std::strtod(balanced[i].c_str(), nullptr) == 1;
    (ok ? ok_x : bad_x).push_back(x1[i]);
    (ok ? ok_y : bad_y).push_back(x2[i]);
  }
  const double a = threshold / c.at(0), b = threshold / c.at(1);
  Figure figure;
  figure.title("Paper 000: region of attraction (Fig. 4 loop) and the switching condition (19)");
  auto& ax = figure.axes(0);
  ax.x_label("θ1 − θ10 [rad]").y_label("θ1' [rad/s]");
  ax.line("balances", ok_x, ok_y, style(LineStyle::kNone, MarkerShape::kCircle));
  ax.line("fails", bad_x, bad_y, style(LineStyle::kNone, MarkerShape::kCross));
  ax.line("boundary of (19)", {a, 0, -a, 0, a}, {0, b, 0, -b, 0}, style(LineStyle::kSolid, MarkerShape::kNone, 2.4));
  save(figure, out, 900, 700);
}

void turn_sweep(const std::string& out, const std::vector<std::string>& in, bool torque) {
  const Table sweep = read_table(in.at(0));
  const std::vector<double> lean = sweep.numbers("lean_deg");
  const double radius = sweep.numbers("turn_radius_m").at(0), speed = sweep.numbers("forward_speed_m_per_s").at(0);
  char title[160];
  std::snprintf(title, sizeof title, "Paper 002, Fig. %d: %s, R = %g m, %g m/s", torque ? 5 : 4,
                torque ? "lean torque against lean" : "steer against lean", radius, speed);
  Figure figure;
  figure.title(title);
  auto& ax = figure.axes(0);
  ax.x_label("lean angle [deg]");
  if (torque) {
    ax.y_label("lean torque [N m]").line("lean torque holding the turn", lean, sweep.numbers("lean_torque_N_m"),
                                         style(LineStyle::kSolid, MarkerShape::kCircle));
  } else {
    ax.y_label("steer angle [deg]").line("steer angle giving R", lean, sweep.numbers("steer_deg"),
                                         style(LineStyle::kSolid, MarkerShape::kCircle));
  }
  save(figure, out, 900, 600);
}

// Paper 002, Fig. 6: the rear contact point in the ground plane during the turn.
void trajectory(const std::string& out, const std::vector<std::string>& in) {
  const Table run = read_table(in.at(0));
  const std::vector<double> x = run.numbers("bike.rear_contact[0]"), y = run.numbers("bike.rear_contact[1]");
  Figure figure;
  figure.title("Paper 002, Fig. 6: rear contact point, R = 5 m turn under the turning LQ");
  auto& ax = figure.axes(0);
  ax.x_label("x [m]").y_label("y [m]");
  ax.line("rear contact point", x, y);
  ax.line("start", {x.at(0)}, {y.at(0)}, style(LineStyle::kNone, MarkerShape::kSquare));
  ax.equal_aspect();
  save(figure, out, 800, 800);
}

// Paper 002, Figs. 7-8: lean or steer from 5 degrees off the turn's posture, under the LQ
// designed in the turn and under the LQ designed at straight running.
void response(const std::string& out, const std::vector<std::string>& in, bool steer) {
  const Table turn = read_table(in.at(0)), straight = read_table(in.at(1));
  const std::string column = steer ? "bike.steer[0]" : "bike.lean[0]";
  Figure figure;
  figure.title(steer ? "Paper 002, Fig. 8: steer angle response" : "Paper 002, Fig. 7: lean angle response");
  auto& ax = figure.axes(0);
  ax.x_label("time [s]").y_label(steer ? "steer angle [deg]" : "lean angle [deg]");
  ax.line("turning LQ", turn.numbers("t"), scaled(turn.numbers(column), 1 / kDegree));
  ax.line("straight-running LQ", straight.numbers("t"), scaled(straight.numbers(column), 1 / kDegree),
          style(LineStyle::kDashed));
  save(figure, out, 900, 600);
}

// The fit's validation (docs/fit.md): the pendulum's measured angle and rate against the model's,
// with the nominal parameters (before) and the fitted ones (after), each segment simulated from
// its own estimated state.
void fit_comparison(const std::string& out, const std::vector<std::string>& in) {
  const Table table = read_table(in.at(0));
  Figure figure;
  figure.title("rigflow fit: the pendulum measured and modelled, before and after the fit (0.5 s segments)");
  const struct {
    const char* element;
    const char* label;
  } panels[] = {{"plant.x[0]", "θ1 [rad]"}, {"plant.x[1]", "θ1' [rad/s]"}};
  for (int p = 0; p < 2; ++p) {
    auto& ax = p == 0 ? figure.axes(0) : figure.add_axes();
    const std::string e = panels[p].element;
    ax.x_label("time [s]").y_label(panels[p].label);
    ax.line("measured", table.numbers("t"), table.numbers(e + ".measured"),
            style(LineStyle::kNone, MarkerShape::kCircle, 1.0));
    ax.line("model with the nominal parameters", table.numbers("t"), table.numbers(e + ".before"), style(LineStyle::kDashed));
    ax.line("model with the fitted parameters", table.numbers("t"), table.numbers(e + ".after"), style(LineStyle::kSolid));
  }
  save(figure, out, 1000, 800);
}

int run(int argc, char** argv) {
  using Maker = std::function<void(const std::string&, const std::vector<std::string>&)>;
  const std::map<std::string, std::pair<int, Maker>> makers = {
      {"nyquist", {2, nyquist}},
      {"tlip_states", {1, tlip_states}},
      {"region", {2, region}},
      {"steer_lean", {1, [](auto& o, auto& i) { turn_sweep(o, i, false); }}},
      {"lean_torque", {1, [](auto& o, auto& i) { turn_sweep(o, i, true); }}},
      {"trajectory", {1, trajectory}},
      {"lean_response", {2, [](auto& o, auto& i) { response(o, i, false); }}},
      {"steer_response", {2, [](auto& o, auto& i) { response(o, i, true); }}},
      {"fit", {1, fit_comparison}},
  };
  if (argc < 3 || !makers.count(argv[1])) {
    std::cerr << "usage: figure_maker FIGURE OUT INPUTS... (see the head of examples/figures/figure_maker.cc); FIGURE:";
    for (const auto& [name, maker] : makers) std::cerr << ' ' << name;
    std::cerr << '\n';
    return 2;
  }
  const auto& [inputs, maker] = makers.at(argv[1]);
  std::vector<std::string> in(argv + 3, argv + argc);
  if (static_cast<int>(in.size()) != inputs) {
    std::cerr << "error: figure " << argv[1] << " takes " << inputs << " input file(s)\n";
    return 2;
  }
  maker(argv[2], in);
  return 0;
}

}  // namespace
}  // namespace rigflow::figures

int main(int argc, char** argv) {
  try {
    return rigflow::figures::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
