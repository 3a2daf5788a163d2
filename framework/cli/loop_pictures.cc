#include "framework/cli/loop_pictures.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "framework/error.h"
#include "framework/plot/figure.h"

namespace rigflow::cli {
namespace loop_pictures_detail {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr double kNyquistView = 5.5;    // |L| shown on the Nyquist plot
const plot::Rgb kGuide{150, 150, 150};  // the 0 dB, -180 deg lines, the unit circle
const plot::Rgb kMarker{213, 94, 0};    // margins and the critical point (Okabe & Ito vermilion)

struct LoopCurve {
  std::vector<double> w;
  std::vector<std::complex<double>> L;
  std::vector<double> magnitude_db, phase_deg;
};

LoopCurve curve_of(const AnalysedLoop& loop) {
  LoopCurve c;
  c.w = control::loop_grid(loop.sensitivity);
  for (double w : c.w) c.L.push_back(control::loop_response(loop.sensitivity, w));
  for (const auto& L : c.L) c.magnitude_db.push_back(20 * std::log10(std::abs(L)));
  c.phase_deg = unwrapped_phase_degrees(c.L);
  return c;
}

std::string extension_of(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

std::string short_number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

plot::SeriesStyle guide(plot::LineStyle style = plot::LineStyle::kDashed) {
  return {.color = kGuide, .style = style, .width = 1.0, .in_legend = false};
}

plot::SeriesStyle marker(const plot::MarkerShape shape, plot::LineStyle style = plot::LineStyle::kNone,
                         bool in_legend = false) {
  return {.color = kMarker, .style = style, .width = 1.6, .marker = shape, .in_legend = in_legend};
}

// The phase of L at w on the curve's unwrapped branch (nearest grid point's branch).
double phase_on_curve(const LoopCurve& c, const AnalysedLoop& loop, double w) {
  const auto at = std::lower_bound(c.w.begin(), c.w.end(), w);
  const size_t i = std::min<size_t>(at - c.w.begin(), c.w.size() - 1);
  double phase = std::arg(control::loop_response(loop.sensitivity, w)) * kDegrees;
  while (phase - c.phase_deg[i] > 180) phase -= 360;
  while (phase - c.phase_deg[i] < -180) phase += 360;
  return phase;
}

plot::Figure bode(const std::vector<AnalysedLoop>& loops, const std::vector<LoopCurve>& curves) {
  plot::Figure figure(2);
  figure.title("Bode diagram of the loop transfer L");
  auto& magnitude = figure.axes(0).y_label("|L| [dB]");
  auto& phase = figure.axes(1).y_label("phase of L [deg]").x_label("log10 of the frequency [rad/s]");
  const double lo = std::log10(curves.front().w.front()), hi = std::log10(curves.front().w.back());
  double w_lo = lo, w_hi = hi;
  for (const auto& c : curves)
    w_lo = std::min(w_lo, std::log10(c.w.front())), w_hi = std::max(w_hi, std::log10(c.w.back()));
  for (size_t k = 0; k < loops.size(); ++k) {
    std::vector<double> x;
    for (double w : curves[k].w) x.push_back(std::log10(w));
    magnitude.line("L at " + loops[k].signal, x, curves[k].magnitude_db);
    phase.line("L at " + loops[k].signal, x, curves[k].phase_deg);
  }
  magnitude.line("0 dB", {w_lo, w_hi}, {0, 0}, guide());
  phase.line("-180 deg", {w_lo, w_hi}, {-180, -180}, guide());
  for (size_t k = 0; k < loops.size(); ++k) {
    const auto& m = loops[k].margins;
    if (std::isfinite(m.gain_crossover)) {  // the phase margin: from -180 deg up to the phase
      const double x = std::log10(m.gain_crossover), at = phase_on_curve(curves[k], loops[k], m.gain_crossover);
      const double base = at - std::remainder(at + 180.0, 360.0);  // the -180 + 360 k line nearest
      phase.line("", {x, x}, {base, at}, marker(plot::MarkerShape::kCircle, plot::LineStyle::kSolid));
      magnitude.line("", {x}, {0.0}, marker(plot::MarkerShape::kCircle));
      phase.event(x, "PM " + short_number(m.phase_margin) + " deg at " + short_number(m.gain_crossover) + " rad/s");
    }
    if (std::isfinite(m.phase_crossover)) {  // the gain margin: from |L| up to 0 dB
      const double x = std::log10(m.phase_crossover);
      magnitude.line("", {x, x}, {-m.gain_margin_db, 0.0}, marker(plot::MarkerShape::kSquare, plot::LineStyle::kSolid));
      magnitude.event(x,
                      "GM " + short_number(m.gain_margin_db) + " dB at " + short_number(m.phase_crossover) + " rad/s");
    }
  }
  return figure;
}

plot::Figure nyquist(const std::vector<AnalysedLoop>& loops, const std::vector<LoopCurve>& curves) {
  plot::Figure figure(1);
  figure.title("Nyquist diagram of the loop transfer L");
  auto& ax = figure.axes(0).x_label("Re L").y_label("Im L").equal_aspect();
  for (size_t k = 0; k < loops.size(); ++k) {
    std::vector<double> re, im, mirror;
    for (const auto& L : curves[k].L) {
      const bool shown = std::isfinite(std::abs(L));
      re.push_back(shown ? L.real() : NAN);
      im.push_back(shown ? L.imag() : NAN);
      mirror.push_back(shown ? -L.imag() : NAN);
    }
    ax.line("L(jw) at " + loops[k].signal + ", w > 0", re, im);
    ax.line(
        "w < 0", re, mirror,
        {.color = plot::palette()[k % plot::palette().size()], .style = plot::LineStyle::kDashed, .in_legend = k == 0});
  }
  std::vector<double> cx, cy;
  for (int i = 0; i <= 360; ++i) cx.push_back(std::cos(i / kDegrees)), cy.push_back(std::sin(i / kDegrees));
  ax.line("unit circle", cx, cy, guide(plot::LineStyle::kDotted));
  ax.line("critical point -1", {-1.0}, {0.0}, marker(plot::MarkerShape::kCross, plot::LineStyle::kNone, true));
  ax.x_range(-kNyquistView, kNyquistView).y_range(-kNyquistView, kNyquistView);
  return figure;
}

plot::Figure nichols(const std::vector<AnalysedLoop>& loops, const std::vector<LoopCurve>& curves) {
  plot::Figure figure(1);
  figure.title("Nichols chart of the loop transfer L");
  auto& ax = figure.axes(0).x_label("phase of L [deg]").y_label("|L| [dB]");
  double lo = 0, hi = 0;
  for (size_t k = 0; k < loops.size(); ++k) {
    ax.line("L at " + loops[k].signal, curves[k].phase_deg, curves[k].magnitude_db);
    for (double db : curves[k].magnitude_db)
      if (std::isfinite(db)) lo = std::min(lo, db), hi = std::max(hi, db);
  }
  ax.line("critical point (-180 deg, 0 dB)", {-180.0}, {0.0},
          marker(plot::MarkerShape::kCross, plot::LineStyle::kNone, true));
  ax.y_range(std::max(lo, -60.0) - 5, std::min(hi, 60.0) + 5);  // the crossings, not the far tails
  return figure;
}

void write_points(const std::vector<AnalysedLoop>& loops, const std::vector<LoopCurve>& curves,
                  const std::string& file) {
  std::ofstream out(file);
  if (!out) throw UserError("analyze: cannot write '" + file + "'");
  out.precision(17);
  out << "loop,w,real,imag,magnitude_db,phase_deg\n";
  for (size_t k = 0; k < loops.size(); ++k)
    for (size_t i = 0; i < curves[k].w.size(); ++i)
      out << loops[k].signal << "," << curves[k].w[i] << "," << curves[k].L[i].real() << "," << curves[k].L[i].imag()
          << "," << curves[k].magnitude_db[i] << "," << curves[k].phase_deg[i] << "\n";
  if (!out) throw UserError("analyze: cannot write '" + file + "'");
}

}  // namespace loop_pictures_detail

std::vector<double> unwrapped_phase_degrees(const std::vector<std::complex<double>>& values) {
  std::vector<double> phase;
  for (const auto& v : values) {
    double p = std::arg(v) * loop_pictures_detail::kDegrees;
    if (phase.empty()) {
      if (p > 90) p -= 360;
    } else {
      while (p - phase.back() > 180) p -= 360;
      while (p - phase.back() < -180) p += 360;
    }
    phase.push_back(p);
  }
  return phase;
}

void write_loop_picture(LoopPicture kind, const std::vector<AnalysedLoop>& loops, const std::string& file) {
  const std::string ext = loop_pictures_detail::extension_of(file);
  const char* option = kind == LoopPicture::kBode      ? "--bode"
                       : kind == LoopPicture::kNyquist ? "--nyquist"
                                                       : "--nichols";
  if (ext != ".png" && ext != ".svg" && ext != ".csv")
    throw UserError(std::string("analyze ") + option + " " + file +
                    ": the picture must be .png or .svg (or .csv for the points)");
  if (loops.empty())
    throw UserError(std::string("analyze ") + option + ": no loop was analysed to draw (give --open-at SIGNAL)");
  std::vector<loop_pictures_detail::LoopCurve> curves;
  for (const auto& loop : loops) curves.push_back(loop_pictures_detail::curve_of(loop));
  if (ext == ".csv") return loop_pictures_detail::write_points(loops, curves, file);
  const plot::Figure figure = kind == LoopPicture::kBode      ? loop_pictures_detail::bode(loops, curves)
                              : kind == LoopPicture::kNyquist ? loop_pictures_detail::nyquist(loops, curves)
                                                              : loop_pictures_detail::nichols(loops, curves);
  figure.save(file, kind == LoopPicture::kBode ? 1000 : 800, kind == LoopPicture::kBode ? 700 : 700);
}

}  // namespace rigflow::cli
