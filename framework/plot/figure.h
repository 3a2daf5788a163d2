// Publication-quality 2-D line plots drawn headless with Qt (QPainter on a QImage for PNG,
// QSvgGenerator for SVG). The header carries no Qt: callers only need rigflow_plot.
//
// Usage:
//
//   rigflow::plot::Figure figure;                 // one subplot; Figure(3) stacks three
//   figure.title("Momentum balancing");
//   auto& ax = figure.axes(0);
//   ax.x_label("time [s]").y_label("angle [rad]");
//   ax.line("θ1", t, theta1);                      // colours come from a colour-blind-safe palette
//   ax.line("θ2", t, theta2, {.style = rigflow::plot::LineStyle::kDashed});
//   ax.event(1.25, "gyro saturates");              // a vertical marker with a short label
//   figure.save("fig.png", 1000, 600);             // .png or .svg by extension; UserError otherwise
//
// Subplots are stacked top to bottom and share the x axis unless share_x(false): the x range
// is the union over all subplots and only the bottom one prints x tick labels and the x label.
// Ranges default to the data (x exactly, y padded by 5 %); x_range()/y_range() fix them.
// equal_aspect() makes one unit the same length on both axes (trajectories, Nyquist loci).
// Series are clipped to the plot rectangle, so a half-line can be given by far-away end points.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rigflow::plot {

enum class LineStyle { kSolid, kDashed, kDotted, kNone };
enum class MarkerShape { kNone, kCircle, kSquare, kCross };

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

// The palette series take in turn (Okabe & Ito's colour-blind-safe set, yellow left out).
const std::vector<Rgb>& palette();

struct SeriesStyle {
  std::optional<Rgb> color = std::nullopt;  // default: the next palette colour of the subplot
  LineStyle style = LineStyle::kSolid;
  double width = 1.8;  // line width in pixels at the reference size 800 x 500
  MarkerShape marker = MarkerShape::kNone;
  bool in_legend = true;
};

struct Series {
  std::string name;
  std::vector<double> x, y;
  SeriesStyle style;
};

struct EventMarker {
  double x = 0;
  std::string label;  // may be empty; labels too close to the previous one are not printed
};

class Axes {
 public:
  // Adds a line; x and y must have the same length (std::invalid_argument otherwise).
  // Non-finite points break the line.
  Axes& line(std::string name, std::vector<double> x, std::vector<double> y, SeriesStyle style = {});
  Axes& event(double x, std::string label = "");
  Axes& x_label(std::string text);  // units in brackets by convention: "time [s]"
  Axes& y_label(std::string text);
  Axes& title(std::string text);
  Axes& x_range(double lo, double hi);
  Axes& y_range(double lo, double hi);
  Axes& equal_aspect(bool on = true);
  Axes& legend(bool on = true);  // on by default when there are two or more named series
  Axes& grid(bool on = true);    // light grid lines at the ticks; on by default

  const std::vector<Series>& series() const { return series_; }
  const std::vector<EventMarker>& events() const { return events_; }
  const std::string& x_label_text() const { return x_label_; }
  const std::string& y_label_text() const { return y_label_; }
  const std::string& title_text() const { return title_; }

 private:
  friend class Figure;
  friend struct Painter;
  std::vector<Series> series_;
  std::vector<EventMarker> events_;
  std::string x_label_, y_label_, title_;
  std::optional<std::pair<double, double>> x_range_, y_range_;
  bool equal_aspect_ = false;
  std::optional<bool> legend_;
  bool grid_ = true;
};

// Where one subplot ended up on a picture of a given size: its plot rectangle in pixels
// (y grows downwards) and the data ranges at its edges.
struct AxesGeometry {
  double left = 0, top = 0, width = 0, height = 0;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double pixel_x(double x) const { return left + (x - x_min) / (x_max - x_min) * width; }
  double pixel_y(double y) const { return top + (y_max - y) / (y_max - y_min) * height; }
};

class Figure {
 public:
  explicit Figure(int subplots = 1);

  Axes& axes(int index);  // 0 is the top subplot; std::out_of_range past the end
  const Axes& axes(int index) const;
  Axes& add_axes();       // a new subplot at the bottom
  int subplot_count() const { return static_cast<int>(axes_.size()); }
  Figure& title(std::string text);
  Figure& share_x(bool on);

  // Writes FILE.png or FILE.svg (decided by the extension, case-insensitive) of width x height
  // pixels. Throws UserError for another extension, a size outside 50..20000, or a file that
  // cannot be written.
  void save(const std::string& path, int width, int height) const;
  // The PNG bytes, without touching the file system.
  std::vector<unsigned char> png(int width, int height) const;

  // The layout save() uses for a picture of this size, one entry per subplot.
  std::vector<AxesGeometry> layout(int width, int height) const;

 private:
  friend struct Painter;
  std::vector<Axes> axes_;
  std::string title_;
  bool share_x_ = true;
};

// Starts the one QGuiApplication of the process on the offscreen platform, if none runs yet
// (QT_QPA_PLATFORM is set to "offscreen" first: no display is needed). Called by save().
void ensure_gui_application();

}  // namespace rigflow::plot
