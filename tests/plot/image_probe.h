// Test helpers that look at a drawn picture the way a reader does: find the plot frame (the
// dark rectangle) and where a curve of a given colour crosses a pixel column. They use
// nothing of the plot library's own layout, so they check it independently.
#pragma once

#include <QColor>
#include <QImage>
#include <optional>

#include "framework/plot/figure.h"

namespace rigflow::plot::testing {

// The colour of a figure's first series, from the plot library's palette.
inline QColor first_palette_color() { return QColor(palette()[0].r, palette()[0].g, palette()[0].b); }

struct Frame {
  int left = -1, right = -1, top = -1, bottom = -1;
};

inline bool dark(QRgb p) { return qRed(p) < 90 && qGreen(p) < 90 && qBlue(p) < 90; }

inline bool near_color(QRgb p, QColor c, int tolerance = 60) {
  return std::abs(qRed(p) - c.red()) + std::abs(qGreen(p) - c.green()) + std::abs(qBlue(p) - c.blue()) <= tolerance;
}

// The frame around the plot area that contains the pixel (x, y): the first dark pixels met
// going left, right, up and down from it (grid lines are light, curves coloured).
inline Frame frame_around(const QImage& image, int x, int y) {
  Frame f;
  for (int i = x; i >= 0; --i) if (dark(image.pixel(i, y))) { f.left = i; break; }
  for (int i = x; i < image.width(); ++i) if (dark(image.pixel(i, y))) { f.right = i; break; }
  for (int j = y; j >= 0; --j) if (dark(image.pixel(x, j))) { f.top = j; break; }
  for (int j = y; j < image.height(); ++j) if (dark(image.pixel(x, j))) { f.bottom = j; break; }
  return f;
}

// The mean row of the pixels of colour `c` in column x between rows top and bottom.
inline std::optional<double> curve_row(const QImage& image, int x, int top, int bottom, QColor c) {
  double sum = 0;
  int count = 0;
  for (int j = top; j <= bottom; ++j)
    if (near_color(image.pixel(x, j), c)) sum += j, ++count;
  if (count == 0) return std::nullopt;
  return sum / count;
}

inline int count_color(const QImage& image, QColor c, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int j = y0; j <= y1; ++j)
    for (int i = x0; i <= x1; ++i) n += near_color(image.pixel(i, j), c) ? 1 : 0;
  return n;
}

}  // namespace rigflow::plot::testing
