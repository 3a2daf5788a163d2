// rigflow plot, rigflow run --plot and the scope block, end to end through the binary:
// pictures decode at the asked size with the data where it belongs, errors are clear, the
// events sidecar holds the analytic event times, a scope cannot write outside its folder.
#include <gtest/gtest.h>

#include <QImage>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/plot/figure.h"
#include "framework/plot/result_file.h"
#include "tests/plot/image_probe.h"
#include "tests/support/test_support.h"

namespace rigflow::plot {
namespace {

namespace fs = std::filesystem;
using rigflow::testing::run_rigflow;
using rigflow::testing::source_path;

class PlotCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rigflow_plot_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // t in [0, 4], sig.out[0] = sin(2 t), line.out[0] = 2 t - 1
  std::string write_known_results() const {
    const std::string file = path("known.csv");
    std::ofstream out(file);
    out << "t,sig.out[0],line.out[0]\n";
    for (int i = 0; i <= 400; ++i) {
      const double t = i * 0.01;
      out << t << "," << std::sin(2 * t) << "," << 2 * t - 1 << "\n";
    }
    return file;
  }

  fs::path dir_;
};

// Checks that the curve of the first palette colour passes through y(x) at a few columns.
// The frame is found in the pixels; the ranges are what docs/plot.md promises: x exactly the
// data, y the data padded by 5 % of its span on each side.
void expect_curve(const QImage& image, double x_min, double x_max, double y_min, double y_max,
                  const std::function<double(double)>& y, std::initializer_list<double> xs) {
  const auto f = testing::frame_around(image, image.width() / 2 + 3, image.height() / 2 + 7);
  ASSERT_GT(f.right - f.left, image.width() / 2);
  ASSERT_GT(f.bottom - f.top, image.height() / 3);
  const double pad = 0.05 * (y_max - y_min);
  const double lo = y_min - pad, hi = y_max + pad;
  for (double x : xs) {
    const double px = f.left + 0.5 + (x - x_min) / (x_max - x_min) * (f.right - f.left);
    const double expected = f.top + 0.5 + (hi - y(x)) / (hi - lo) * (f.bottom - f.top);
    const auto row = testing::curve_row(image, static_cast<int>(px), f.top + 1, f.bottom - 1, testing::first_palette_color());
    ASSERT_TRUE(row.has_value()) << "no curve at x = " << x;
    EXPECT_NEAR(*row + 0.5, expected, 2.0) << "x = " << x;
  }
}

TEST_F(PlotCommand, SineFromAResultFileLandsWhereTheDataSays) {
  const std::string results = write_known_results(), picture = path("sine.png");
  const auto r = run_rigflow("plot " + results + " -o " + picture + " --signals sig.out --size 900x520");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const QImage image(QString::fromStdString(picture));
  ASSERT_EQ(image.size(), QSize(900, 520));
  expect_curve(image, 0, 4, -1, 1, [](double t) { return std::sin(2 * t); }, {0.3, 0.8, 1.6, 2.2, 3.1, 3.7});
}

TEST_F(PlotCommand, StraightLineAndSvgText) {
  const std::string results = write_known_results();
  auto r = run_rigflow("plot " + results + " -o " + path("line.png") + " --signals 'line.out[0]'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const QImage image(QString::fromStdString(path("line.png")));
  ASSERT_EQ(image.size(), QSize(1000, 600));  // the default size
  expect_curve(image, 0, 4, -1, 7, [](double t) { return 2 * t - 1; }, {0.2, 1.0, 2.0, 3.0, 3.8});

  r = run_rigflow("plot " + results + " -o " + path("both.svg") + " --title 'Known signals'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("both.svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* text : {"Known signals", "time [s]", "sig.out[0]", "line.out[0]", "<path"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

TEST_F(PlotCommand, UnknownSignalListsTheAvailableOnes) {
  const std::string results = write_known_results();
  const auto r = run_rigflow("plot " + results + " -o " + path("x.png") + " --signals sig.out,sig.ot");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no signal 'sig.ot'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'sig.out'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line.out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("x.png")));
}

// --signals takes one name or a comma-separated list per occurrence, and may be repeated; a
// second bare word is not a signal.
TEST_F(PlotCommand, SignalsCommaSeparatedOrRepeated) {
  const std::string results = write_known_results();
  const auto svg_of = [&](const std::string& options) {
    const auto r = run_rigflow("plot " + results + " -o " + path("s.svg") + " " + options);
    EXPECT_EQ(r.exit_code, 0) << options << ": " << r.err;
    std::ifstream in(path("s.svg"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  for (const std::string options : {"--signals sig.out,line.out", "--signals sig.out --signals line.out"}) {
    const std::string svg = svg_of(options);
    EXPECT_NE(svg.find("sig.out[0]"), std::string::npos) << options;
    EXPECT_NE(svg.find("line.out[0]"), std::string::npos) << options;
  }
  EXPECT_EQ(svg_of("--signals sig.out").find("line.out"), std::string::npos);
  const auto r = run_rigflow("plot " + results + " -o " + path("t.svg") + " --signals sig.out line.out");
  EXPECT_EQ(r.exit_code, 2) << r.err;  // bad usage: line.out is an extra positional
  EXPECT_FALSE(fs::exists(path("t.svg")));
}

TEST_F(PlotCommand, APortsBlockNameSuggestsItsPorts) {
  const std::string results = write_known_results();
  const auto r = run_rigflow("plot " + results + " -o " + path("x.png") + " --signals sig");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no signal 'sig' in " + results + " (did you mean 'sig.out'?)"), std::string::npos) << r.err;
}

// The window [1, 3] of line.out = 2 t - 1: x spans exactly the window, y the values 1 to 5 in it.
TEST_F(PlotCommand, FromAndToDrawATimeWindow) {
  const std::string results = write_known_results(), picture = path("window.png");
  auto r = run_rigflow("plot " + results + " -o " + picture + " --signals line.out --from 1 --to 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_curve(QImage(QString::fromStdString(picture)), 1, 3, 1, 5, [](double t) { return 2 * t - 1; },
               {1.1, 1.6, 2.0, 2.5, 2.9});
  r = run_rigflow("plot " + results + " -o " + picture + " --from 3 --to 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("must start before it ends"), std::string::npos) << r.err;
  r = run_rigflow("plot " + results + " -o " + picture + " --from 7");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("it has rows from 0 to 4"), std::string::npos) << r.err;
}

TEST_F(PlotCommand, BadExtensionsAndSizesAreRefused) {
  const std::string results = write_known_results();
  auto r = run_rigflow("plot " + results + " -o " + path("x.jpg"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(".png or .svg"), std::string::npos) << r.err;
  r = run_rigflow("plot " + results + " -o " + path("x.png") + " --size 800by600");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("WIDTHxHEIGHT"), std::string::npos) << r.err;
  r = run_rigflow("plot " + path("missing.csv") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  std::ofstream(path("bad.csv")) << "t,a.out[0]\n0,1\n0.1,oops\n";
  r = run_rigflow("plot " + path("bad.csv") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:3:5: error: 'oops' is not a number"), std::string::npos) << r.err;
}

TEST_F(PlotCommand, MatAndCsvOfOneRunReadTheSame) {
  const std::string diagram = source_path("diagrams/first_order_lag.yaml");
  ASSERT_EQ(run_rigflow("run " + diagram + " --out " + path("lag.csv")).exit_code, 0);
  ASSERT_EQ(run_rigflow("run " + diagram + " --out " + path("lag.mat")).exit_code, 0);
  const ResultData csv = read_results(path("lag.csv")), mat = read_results(path("lag.mat"));
  ASSERT_EQ(mat.labels, csv.labels);
  ASSERT_EQ(mat.x.size(), csv.x.size());
  const int y = mat.column("y.out[0]");
  ASSERT_GE(y, 0);
  for (size_t i = 0; i < mat.x.size(); i += 37) {
    EXPECT_EQ(mat.x[i], csv.x[i]);  // %.17g in the CSV round-trips exactly
    EXPECT_EQ(mat.columns[y][i], csv.columns[y][i]);
    const double t = mat.x[i];  // and both are the analytic lag
    EXPECT_NEAR(mat.columns[y][i], t < 0.1 ? 0.0 : 1 - std::exp(-(t - 0.1) / 0.5), 1e-6);
  }
  const auto r = run_rigflow("plot " + path("lag.mat") + " -o " + path("lag.png") + " --subplots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(QImage(QString::fromStdString(path("lag.png"))).width(), 1000);
}

TEST_F(PlotCommand, RunWritesEventsAtTheAnalyticTimesAndPlots) {
  // saturated_integrator.yaml: y = sin(pi t)/pi reaches 0.25 at asin(0.25 pi)/pi, leaves it
  // when cos(pi t) turns negative at t = 0.5, reaches -0.25 where sin(pi t) = 1 - 0.5 pi.
  const auto r = run_rigflow("run " + source_path("diagrams/saturated_integrator.yaml") + " --out " +
                             path("sat.csv") + " --plot " + path("sat.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + path("sat.png")), std::string::npos) << r.out;
  const auto events = read_events(path("sat.events.csv"));
  std::vector<double> y_events;
  for (const auto& e : events)
    if (e.block == "y") y_events.push_back(e.t);
  ASSERT_GE(y_events.size(), 3u);
  const double pi = std::acos(-1.0);
  EXPECT_NEAR(y_events[0], std::asin(0.25 * pi) / pi, 1e-6);
  EXPECT_NEAR(y_events[1], 0.5, 1e-6);
  EXPECT_NEAR(y_events[2], (pi - std::asin(1 - 0.5 * pi)) / pi, 1e-6);
  const QImage image(QString::fromStdString(path("sat.png")));
  EXPECT_EQ(image.width(), 1000);  // two ports, two subplots: the default height for two
  EXPECT_EQ(image.height(), 600);
  // plotting the file afterwards reads the sidecar too
  EXPECT_EQ(read_results(path("sat.csv")).events.size(), events.size());
}

const char* kScopeDiagram = R"(rigflow: 1
blocks:
  wave:  {type: sine, amplitude: 2, frequency: 0.25 Hz}
  show:  {type: scope, file: FILE, title: A wave, size: 640x400}
wires: [wave.out -> show.in0]
simulation: {t_end: 4 s, dt_out: 0.01 s}
)";

std::string scope_diagram(const std::string& file) {
  std::string text = kScopeDiagram;
  text.replace(text.find("FILE"), 4, file);
  return text;
}

TEST_F(PlotCommand, ScopeDrawsItsInputAtTheEndOfARun) {
  std::ofstream(path("scope.yaml")) << scope_diagram("pictures/wave.png");
  fs::create_directories(path("out"));
  const auto r = run_rigflow("run " + path("scope.yaml") + " --out " + path("out/r.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string picture = path("out/pictures/wave.png");  // beside the results
  EXPECT_NE(r.out.find("wrote " + picture), std::string::npos) << r.out;
  const QImage image(QString::fromStdString(picture));
  ASSERT_EQ(image.size(), QSize(640, 400));
  // y = 2 sin(pi t / 2) on [0, 4]
  expect_curve(image, 0, 4, -2, 2, [](double t) { return 2 * std::sin(std::acos(-1.0) * t / 2); },
               {0.5, 1.3, 2.5, 3.4});
  // the scope's input is in the results too
  EXPECT_GE(read_results(path("out/r.csv")).column("wave.out[0]"), 0);
}

TEST_F(PlotCommand, ScopeMayNotWriteOutsideTheOutputFolder) {
  for (const std::string bad : {"../escape.png", "/tmp/escape.png", "a/../../escape.png", "wave.gif"}) {
    std::ofstream(path("scope.yaml")) << scope_diagram(bad);
    const auto r = run_rigflow("run " + path("scope.yaml") + " --out " + path("r.csv"));
    EXPECT_EQ(r.exit_code, 1) << bad;
    // placed at the file key: line 4 of the diagram
    EXPECT_NE(r.err.find(path("scope.yaml") + ":4:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_.parent_path() / "escape.png"));
}

// A symbolic link inside the output folder could lead a relative path anywhere: refused,
// whether it is a folder on the way or the picture itself.
TEST_F(PlotCommand, ScopeDoesNotWriteThroughASymbolicLink) {
  fs::create_directories(path("out"));
  fs::create_directories(path("elsewhere"));
  fs::create_directory_symlink(path("elsewhere"), path("out/pictures"));
  fs::create_symlink(path("elsewhere/target.png"), path("out/wave.png"));
  for (const std::string file : {"pictures/wave.png", "wave.png"}) {
    std::ofstream(path("scope.yaml")) << scope_diagram(file);
    const auto r = run_rigflow("run " + path("scope.yaml") + " --out " + path("out/r.csv"));
    EXPECT_EQ(r.exit_code, 1) << file;
    EXPECT_NE(r.err.find(path("scope.yaml") + ":4:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(path("elsewhere")));
  EXPECT_TRUE(fs::exists(path("out/r.csv")));  // the results are kept
}

TEST_F(PlotCommand, LogUnitsReachTheAxisLabels) {
  std::ofstream(path("units.yaml")) << "rigflow: 1\nblocks:\n  wave: {type: sine, amplitude: 2, frequency: 1 Hz}\n"
                                       "wires: []\nlog: [{wave.out: m}]\nsimulation: {t_end: 1 s}\n";
  auto r = run_rigflow("run " + path("units.yaml") + " --out " + path("u.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ResultData data = read_results(path("u.csv"));
  ASSERT_EQ(data.units, std::vector<std::string>{"m"});
  r = run_rigflow("plot " + path("u.csv") + " -o " + path("u.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("u.svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("wave.out [m]"), std::string::npos);
  // values are SI: a non-SI unit is refused where it is written (line 5, column 18)
  std::ofstream(path("units.yaml")) << "rigflow: 1\nblocks:\n  wave: {type: sine, amplitude: 2, frequency: 1 Hz}\n"
                                       "wires: []\nlog: [{wave.out: mm}]\nsimulation: {t_end: 1 s}\n";
  r = run_rigflow("check " + path("units.yaml"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("units.yaml:5:18: error: 'mm' is not an SI unit"), std::string::npos) << r.err;
}

TEST_F(PlotCommand, NoProgressBarWhenStderrIsNotATerminal) {
  // a sweep always shows progress on a terminal; here stderr is a file
  std::ofstream(path("lag_sweep.yaml")) << "rigflow_sweep: 1\ndiagram: " << source_path("diagrams/first_order_lag.yaml")
                                        << "\nvariables:\n  k: {grid: {from: 0.2, to: 0.8, count: 4}}\n"
                                           "set:\n  tau: k\nmetrics:\n  y_end: {final: \"y.out[0]\"}\n";
  const auto r = run_rigflow("sweep " + path("lag_sweep.yaml") + " --out " + path("sweep.csv") + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("sweep ["), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  EXPECT_NE(r.out.find("4 runs"), std::string::npos) << r.out;
  // a run is quiet too
  const auto run = run_rigflow("run " + source_path("diagrams/first_order_lag.yaml") + " --out " + path("lag.csv"));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.err, "");
}

}  // namespace
}  // namespace rigflow::plot
