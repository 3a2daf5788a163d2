// Inside rigflow_plot: lays a Figure out on a canvas and paints it with a QPainter. The same
// code serves the QImage (PNG) and QSvgGenerator (SVG) paint devices.
#pragma once

#include <QFont>
#include <QPainter>
#include <vector>

#include "framework/plot/figure.h"
#include "framework/plot/ticks.h"

namespace rigflow::plot {

struct Painter {
  struct Placed {
    AxesGeometry geometry;
    Ticks x_ticks, y_ticks;
    bool x_tick_labels = true;  // false on all but the bottom subplot when x is shared
  };

  Painter(const Figure& figure, int width, int height);
  std::vector<Placed> place() const;
  void paint(QPainter& painter) const;

 private:
  void paint_axes(QPainter& painter, const Axes& axes, const Placed& placed) const;
  void paint_series(QPainter& painter, const Series& series, const AxesGeometry& g, const Rgb& color) const;
  void paint_events(QPainter& painter, const Axes& axes, const AxesGeometry& g) const;
  void paint_legend(QPainter& painter, const Axes& axes, const AxesGeometry& g) const;
  std::pair<double, double> x_data_range(int index) const;
  std::pair<double, double> y_data_range(int index) const;

  const Figure& figure_;
  int width_, height_;
  double scale_;  // 1 at the reference size 800 x 500
  QFont tick_font_, label_font_, title_font_, small_font_;
};

}  // namespace rigflow::plot
