// examples/figures (`make figures`): runs make_figures.sh --quick once into a temporary folder,
// then checks every figure two ways.
// Data: each exported series is compared with an independent re-computation: the same diagram
// simulated through the C++ API, the Nyquist locus of equation (9) evaluated here from the
// printed matrices, the steady-turn sweep recomputed with control::sweep_postures, the region
// states re-simulated and judged here, the (19) boundary from coefficients integrated here.
// Picture: the PNG decodes at the requested size, its plot frame (found from the dark pixels,
// not from the plot library) is where the axes sidecar says, and at the pixel of every exported
// point (sampled) lies the colour of its series.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include <Eigen/Dense>

#include "framework/control/steady_turn.h"
#include "framework/plot/figure.h"
#include "tests/support/test_support.h"
// Qt last: its `signals` macro would clash with the framework's members of that name.
#include <QImage>

#include "tests/plot/image_probe.h"

namespace rigflow::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kDegree = M_PI / 180;

struct Points {
  std::vector<double> x, y;
};

// OUT.csv of figure_maker: subplot,series,x,y.
struct Exported {
  std::vector<std::pair<int, std::string>> order;  // series in drawing order
  std::map<std::pair<int, std::string>, Points> series;
  const Points& at(int subplot, const std::string& name) const {
    auto it = series.find({subplot, name});
    if (it == series.end()) {
      ADD_FAILURE() << "no series '" << name << "' in subplot " << subplot;
      static const Points none;
      return none;
    }
    return it->second;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
  return cells;
}

// One folder per process: the suite may run beside another copy of itself.
std::string out_dir() {
  return (fs::temp_directory_path() / ("rigflow_figures_test_" + std::to_string(::getpid()))).string();
}

Exported read_exported(const std::string& base) {
  Exported e;
  std::ifstream in(out_dir() + "/" + base + ".csv");
  EXPECT_TRUE(in) << base;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "subplot,series,x,y");
  while (std::getline(in, line)) {
    const auto c = split(line);
    const std::pair<int, std::string> key{std::stoi(c.at(0)), c.at(1)};
    if (!e.series.count(key)) e.order.push_back(key);
    e.series[key].x.push_back(std::stod(c.at(2)));
    e.series[key].y.push_back(std::stod(c.at(3)));
  }
  return e;
}

// A CSV with a header (lines starting with '#' skipped), as text cells.
std::vector<std::map<std::string, std::string>> read_rows(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

// Runs the script once; the figures land in out_dir().
bool make_figures() {
  fs::remove_all(out_dir());
  const std::string build = fs::path(RIGFLOW_BINARY).parent_path().string();
  const std::string command = "bash " + source_path("examples/figures/make_figures.sh") + " --quick --build '" +
                              build + "' --out '" + out_dir() + "' > '" + out_dir() + ".log' 2>&1";
  return std::system(command.c_str()) == 0;
}

// The picture check described at the top; `size` the requested one.
void check_picture(const std::string& base, int width, int height) {
  QImage image(QString::fromStdString(out_dir() + "/" + base + ".png"));
  ASSERT_FALSE(image.isNull()) << base;
  EXPECT_EQ(image.width(), width) << base;
  EXPECT_EQ(image.height(), height) << base;
  const Exported exported = read_exported(base);
  const auto axes = read_rows(out_dir() + "/" + base + ".axes.csv");
  ASSERT_FALSE(axes.empty());
  std::map<int, int> colour_index;  // default colours: the palette in turn, per subplot
  for (const auto& key : exported.order) {
    const auto& geometry = axes.at(key.first);
    const double left = std::stod(geometry.at("left")), top = std::stod(geometry.at("top"));
    const double w = std::stod(geometry.at("width")), h = std::stod(geometry.at("height"));
    const double x0 = std::stod(geometry.at("x_min")), x1 = std::stod(geometry.at("x_max"));
    const double y0 = std::stod(geometry.at("y_min")), y1 = std::stod(geometry.at("y_max"));
    // The frame as the picture shows it, from a point inside the rectangle.
    const auto frame = plot::testing::frame_around(image, int(left + 0.5 * w), int(top + 0.37 * h));
    EXPECT_NEAR(frame.left, left, 2.5) << base;
    EXPECT_NEAR(frame.right, left + w, 2.5) << base;
    EXPECT_NEAR(frame.top, top, 2.5) << base;
    EXPECT_NEAR(frame.bottom, top + h, 2.5) << base;

    const plot::Rgb rgb = plot::palette().at(colour_index[key.first]++);
    const QColor colour(rgb.r, rgb.g, rgb.b);
    const Points& p = exported.series.at(key);
    int inside = 0, hit = 0;
    const size_t stride = std::max<size_t>(1, p.x.size() / 200);
    for (size_t i = 0; i < p.x.size(); i += stride) {
      if (p.x[i] < x0 || p.x[i] > x1 || p.y[i] < y0 || p.y[i] > y1) continue;
      const int px = int(std::lround(left + (p.x[i] - x0) / (x1 - x0) * w));
      const int py = int(std::lround(top + (y1 - p.y[i]) / (y1 - y0) * h));
      ++inside;
      if (plot::testing::count_color(image, colour, std::max(px - 3, 0), std::max(py - 3, 0),
                                     std::min(px + 3, width - 1), std::min(py + 3, height - 1)) > 0)
        ++hit;
    }
    // A point may be covered by a later series or fall into a dash's gap, not often.
    EXPECT_GT(inside, 0) << base << ": " << key.second << " has no point inside the axes";
    EXPECT_GE(hit, 0.5 * inside) << base << ": " << key.second << " drawn at " << hit << " of " << inside << " points";
  }
}



// A run's column against the exported series (time and values), elementwise.
void expect_series(const ResultTable& run, const std::string& column, const Points& p, double scale = 1) {
  const std::vector<double> values = run.series(column);
  ASSERT_EQ(p.x.size(), values.size()) << column;
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(p.x[i], run.times()[i], 1e-12) << column;
    EXPECT_NEAR(p.y[i], scale * values[i], 1e-9 * (1 + std::abs(scale * values[i]))) << column << " at row " << i;
  }
}

// Paper 000 as printed: equations (5) and (6).
Eigen::Matrix4d printed_a() {
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0, 37.70, 0, 3.36, 29.4, 0, 0, 0, 1, -8.37, 0, 20.64, -62.71;
  return a;
}
const Eigen::Vector4d kPrintedB(0, -9.86, 0, 21.0);
const Eigen::RowVector4d kPrintedK(-556.3, -95.7, -217.3, -44.3);

// Equation (9)'s right-hand side at s = j w, from g = (sI - A)^-1 B.
std::complex<double> equation_nine(double w) {
  const Eigen::Matrix4cd s_minus_a = std::complex<double>(0, w) * Eigen::Matrix4cd::Identity() - printed_a().cast<std::complex<double>>();
  const Eigen::Vector4cd g = s_minus_a.partialPivLu().solve(kPrintedB.cast<std::complex<double>>());
  const std::complex<double> rest = 1.0 + kPrintedK(0) * g(0) + kPrintedK(2) * g(2) + kPrintedK(3) * g(3);
  return kPrintedK(1) * g(1) / rest;
}

void NyquistLocusIsEquationNineOfThePrintedMatrices() {
  const Exported e = read_exported("paper000_fig5_nyquist");
  const Points& locus = e.at(0, "k2 g2 / (1 + k1 g1 + k3 g3 + k4 g4) for ω > 0");
  ASSERT_GT(locus.x.size(), 100u);
  const int n = static_cast<int>(locus.x.size());
  for (int i = 0; i < n; ++i) {  // rigflow analyze: log-spaced from 1e-2 to 1e3 rad/s
    const std::complex<double> l = equation_nine(std::pow(10.0, -2 + 5.0 * i / (n - 1)));
    EXPECT_NEAR(locus.x[i], l.real(), 1e-9) << i;
    EXPECT_NEAR(locus.y[i], l.imag(), 1e-9) << i;
  }
  const Points& mirror = e.at(0, "the same for ω < 0");
  ASSERT_EQ(mirror.y.size(), locus.y.size());
  for (int i = 0; i < n; ++i) EXPECT_EQ(mirror.y[i], -locus.y[i]);
  // The half-line -1/alpha, 0 < alpha <= 1, and where the locus meets it (the paper: -1.08).
  const Points& half_line = e.at(0, "−1/α for 0 < α ≤ 1");
  ASSERT_EQ(half_line.x.size(), 2u);
  EXPECT_EQ(half_line.x[0], -1.0);
  EXPECT_LT(half_line.x[1], -1e3);
  EXPECT_EQ(half_line.y[0], 0.0);
  EXPECT_EQ(half_line.y[1], 0.0);
  double lo = 10, hi = 100;  // the crossing of the negative real axis left of -1, by bisection
  for (int k = 0; k < 100; ++k) ((equation_nine(lo).imag() > 0) == (equation_nine(0.5 * (lo + hi)).imag() > 0) ? lo : hi) = 0.5 * (lo + hi);
  const double crossing = equation_nine(lo).real();
  EXPECT_NEAR(crossing, -1.08, 0.005);
  bool marked = false;
  for (const auto& key : e.order)
    if (key.second.rfind("−1/α_min", 0) == 0) {
      marked = true;
      EXPECT_NEAR(e.series.at(key).x.at(0), crossing, 1e-6);
    }
  EXPECT_TRUE(marked);
  check_picture("paper000_fig5_nyquist", 900, 750);
}

void PendulumStatesAreTheSwitchingRun() {
  const ResultTable run = simulate(*compile_file(source_path("diagrams/tlip_switching.yaml")));
  const Exported e = read_exported("paper000_fig7_states");
  expect_series(run, "plant.x[0]", e.at(0, "θ1"));
  expect_series(run, "plant.x[2]", e.at(0, "θ2"));
  expect_series(run, "plant.x[1]", e.at(1, "θ1'"));
  expect_series(run, "plant.x[3]", e.at(1, "θ2'"));
  check_picture("paper000_fig7_states", 1000, 700);
}

// max over t of |row 2 of exp((A - B K) t)|, column by column, by RK4 on the printed loop.
Eigen::Vector4d equation_nineteen_coefficients() {
  const Eigen::Matrix4d closed = printed_a() - kPrintedB * kPrintedK;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  Eigen::Vector4d peak = Eigen::Vector4d::Zero();
  const double dt = 1e-5;
  for (int step = 0; step < 200000; ++step) {
    const Eigen::Matrix4d k1 = closed * f, k2 = closed * (f + 0.5 * dt * k1), k3 = closed * (f + 0.5 * dt * k2),
                          k4 = closed * (f + dt * k3);
    f += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    peak = peak.cwiseMax(f.row(1).transpose().cwiseAbs());
  }
  return peak;
}

void RegionStatesBalanceOrFailAsReSimulatedAndBoundaryIsEquationNineteen() {
  const Exported e = read_exported("paper000_region_of_attraction");
  const Eigen::Vector4d c = equation_nineteen_coefficients();
  EXPECT_NEAR(c(0), 63.5, 0.1);  // the paper's printed coefficients
  EXPECT_NEAR(c(1), 10.2, 0.1);
  const Points& boundary = e.at(0, "boundary of (19)");
  ASSERT_EQ(boundary.x.size(), 5u);
  for (size_t i = 0; i < 5; ++i)  // vertices of c1|x1| + c2|x2| = 1.86 rad/s
    EXPECT_NEAR(c(0) * std::abs(boundary.x[i]) + c(1) * std::abs(boundary.y[i]), 1.86, 1e-3);
  const double theta10 = 0.135607, theta20 = -20 * kDegree;
  int checked = 0;
  for (const std::string name : {"balances", "fails"}) {
    const Points& p = e.at(0, name);
    for (size_t i = 0; i < p.x.size(); i += 3, ++checked) {  // every third state
      LoadOptions options;
      char initial[200];
      std::snprintf(initial, sizeof initial, "[%.17g, %.17g, %.17g, 0]", theta10 + p.x[i], p.y[i], theta20);
      options.overrides["plant.initial"] = initial;
      auto compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"), options);
      SimulationSpec settings = compiled->diagram().simulation;
      settings.t_end = 10;
      bool balanced = true;
      try {
        Simulator simulator(*compiled, settings);
        ResultTable run;
        simulator.run(run);
        const double target[4] = {theta10, 0, theta20, 0};
        for (int r = 0; r < run.rows(); ++r)
          for (int k = 0; k < 4; ++k)
            if (run.times()[r] >= 8 - 1e-9 &&
                std::abs(run.value(r, run.column("plant.x[" + std::to_string(k) + "]")) - target[k]) > 1e-3)
              balanced = false;
      } catch (const SimulationError&) {
        balanced = false;  // diverged: the solver gave up
      }
      EXPECT_EQ(balanced, name == "balances") << "state " << p.x[i] << ", " << p.y[i];
    }
  }
  EXPECT_GE(checked, 8);  // of the 25 states of the quick sweep
  check_picture("paper000_region_of_attraction", 900, 700);
}

void TurnSweepIsStepsOneAndTwoOfTheOptimalPosture() {
  auto compiled = compile_file(source_path("diagrams/bicycle_free.yaml"));
  const Block& bike = compiled->diagram().block(compiled->diagram().block_index("bike"));
  const Exported fig4 = read_exported("paper002_fig4_steer_lean");
  const Exported fig5 = read_exported("paper002_fig5_lean_torque");
  const Points& steer = fig4.at(0, "steer angle giving R");
  const Points& torque = fig5.at(0, "lean torque holding the turn");
  ASSERT_EQ(steer.x.size(), 41u);  // 0 .. 40 degrees by 1
  ASSERT_EQ(torque.x, steer.x);
  std::vector<double> leans;
  for (double lean_deg : steer.x) leans.push_back(lean_deg * kDegree);
  const auto postures = control::sweep_postures(bike, 5, 6, leans);
  for (size_t i = 0; i < postures.size(); ++i) {
    EXPECT_NEAR(steer.y[i], postures[i].steer / kDegree, 1e-6) << i;
    EXPECT_NEAR(torque.y[i], postures[i].lean_torque, 1e-6 * (1 + std::abs(postures[i].lean_torque))) << i;
  }
  // The paper (Fig. 4): the steer changes by less than 4 degrees while the lean sweeps 40.
  EXPECT_LT(std::abs(steer.y.back() - steer.y.front()), 4.0);
  EXPECT_NEAR(std::abs(steer.x.back() - steer.x.front()), 40.0, 1e-9);
  check_picture("paper002_fig4_steer_lean", 900, 600);
  check_picture("paper002_fig5_lean_torque", 900, 600);
}

void TrajectoryAndResponsesAreTheTwoLqRuns() {
  const ResultTable turn = simulate(*compile_file(source_path("diagrams/bicycle_turn_lq.yaml")));
  const ResultTable straight = simulate(*compile_file(source_path("diagrams/bicycle_straight_lq.yaml")));
  const Exported fig6 = read_exported("paper002_fig6_trajectory");
  const Points& path = fig6.at(0, "rear contact point");
  const std::vector<double> x = turn.series("bike.rear_contact[0]"), y = turn.series("bike.rear_contact[1]");
  ASSERT_EQ(path.x.size(), x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(path.x[i], x[i], 1e-9);
    EXPECT_NEAR(path.y[i], y[i], 1e-9);
  }
  const Exported fig7 = read_exported("paper002_fig7_lean"), fig8 = read_exported("paper002_fig8_steer");
  expect_series(turn, "bike.lean[0]", fig7.at(0, "turning LQ"), 1 / kDegree);
  expect_series(straight, "bike.lean[0]", fig7.at(0, "straight-running LQ"), 1 / kDegree);
  expect_series(turn, "bike.steer[0]", fig8.at(0, "turning LQ"), 1 / kDegree);
  expect_series(straight, "bike.steer[0]", fig8.at(0, "straight-running LQ"), 1 / kDegree);
  check_picture("paper002_fig6_trajectory", 800, 800);
  check_picture("paper002_fig7_lean", 900, 600);
  check_picture("paper002_fig8_steer", 900, 600);
}

// Issue 17's figure: the measured series are the sampled, noisy measurements of the truth run
// (tests/fit/data/tlip_fit_truth.yaml, seed 3, simulated again here); the model with the fitted
// parameters follows the true state to well within the noise (1e-3 rad, 1e-2 rad/s), the model
// with the nominal ones does not.
void FitComparisonIsTheTruthRunAndTheFittedModelFollowsTheTrueState() {
  std::string truth = file_text(source_path("tests/fit/data/tlip_fit_truth.yaml"));
  truth.replace(truth.find("  seed: 1\n"), 10, "  seed: 3\n");
  const ResultTable run = simulate(*compile_text(truth));
  const Exported fig = read_exported("issue17_fit_before_after");
  const double noise[] = {1e-3, 1e-2};
  for (int p = 0; p < 2; ++p) {
    const std::string element = "[" + std::to_string(p) + "]";
    expect_series(run, "sample.out" + element, fig.at(p, "measured"));
    const std::vector<double> state = run.series("plant.x" + element);
    const Points& after = fig.at(p, "model with the fitted parameters");
    const Points& before = fig.at(p, "model with the nominal parameters");
    ASSERT_EQ(after.y.size(), state.size());
    ASSERT_EQ(before.y.size(), state.size());
    double a = 0, b = 0;
    for (size_t i = 0; i < state.size(); ++i) {
      a += std::pow(after.y[i] - state[i], 2) / state.size();
      b += std::pow(before.y[i] - state[i], 2) / state.size();
    }
    EXPECT_LT(std::sqrt(a), 0.3 * noise[p]) << "state " << p;
    EXPECT_GT(std::sqrt(b), 3 * noise[p]) << "state " << p;
  }
  check_picture("issue17_fit_before_after", 1000, 800);
}

// One test, so that the script runs once (ctest runs every TEST of a binary as its own process).
TEST(Figures, EachFigureMatchesAnIndependentComputationAndIsDrawnWhereItsDataSays) {
  ASSERT_TRUE(make_figures()) << "make_figures.sh failed; see " << out_dir() << ".log";
  {
    SCOPED_TRACE("NyquistLocusIsEquationNineOfThePrintedMatrices");
    NyquistLocusIsEquationNineOfThePrintedMatrices();
  }
  {
    SCOPED_TRACE("PendulumStatesAreTheSwitchingRun");
    PendulumStatesAreTheSwitchingRun();
  }
  {
    SCOPED_TRACE("RegionStatesBalanceOrFailAsReSimulatedAndBoundaryIsEquationNineteen");
    RegionStatesBalanceOrFailAsReSimulatedAndBoundaryIsEquationNineteen();
  }
  {
    SCOPED_TRACE("TurnSweepIsStepsOneAndTwoOfTheOptimalPosture");
    TurnSweepIsStepsOneAndTwoOfTheOptimalPosture();
  }
  {
    SCOPED_TRACE("TrajectoryAndResponsesAreTheTwoLqRuns");
    TrajectoryAndResponsesAreTheTwoLqRuns();
  }
  {
    SCOPED_TRACE("FitComparisonIsTheTruthRunAndTheFittedModelFollowsTheTrueState");
    FitComparisonIsTheTruthRunAndTheFittedModelFollowsTheTrueState();
  }
  fs::remove_all(out_dir());
  fs::remove(out_dir() + ".log");
}

}  // namespace
}  // namespace rigflow::testing
