#include "framework/plot/painter.h"

#include <QFontMetricsF>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>

namespace rigflow::plot {

namespace {

QColor qcolor(const Rgb& c) { return QColor(c.r, c.g, c.b); }
QString qtext(const std::string& s) { return QString::fromStdString(s); }

QFont font(double pixels, bool bold = false) {
  QFont f("DejaVu Sans");
  f.setPixelSize(std::max(6, static_cast<int>(std::lround(pixels))));
  f.setBold(bold);
  return f;
}

int tick_target(double pixels, double spacing) {
  return std::clamp(static_cast<int>(pixels / spacing), 2, 10);
}

// Nice ticks, asking for more intervals until at least three ticks fall inside the range
// (a 1-2-5 step rounded up can leave a short axis with a single labelled tick).
Ticks readable_ticks(double lo, double hi, int target) {
  Ticks ticks = nice_ticks(lo, hi, target);
  for (int more = target + 1; ticks.values.size() < 3 && more <= target + 8; ++more) ticks = nice_ticks(lo, hi, more);
  return ticks;
}

bool has_legend(const Axes& axes, const std::vector<Series>& series) {
  int named = 0;
  for (const auto& s : series) named += (!s.name.empty() && s.style.in_legend) ? 1 : 0;
  (void)axes;
  return named >= 2;
}

const QColor kInk(0x22, 0x22, 0x22);
const QColor kGrid(0xE4, 0xE4, 0xE4);
const QColor kEvent(0x99, 0x99, 0x99);

}  // namespace

Painter::Painter(const Figure& figure, int width, int height)
    : figure_(figure), width_(width), height_(height) {
  scale_ = std::clamp(std::min(width / 800.0, height / 500.0), 0.5, 4.0);
  tick_font_ = font(12.5 * scale_);
  label_font_ = font(13.5 * scale_);
  title_font_ = font(15.5 * scale_, true);
  small_font_ = font(10.5 * scale_);
}

std::pair<double, double> Painter::x_data_range(int index) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](const Axes& a) {
    for (const auto& s : a.series_)
      for (double x : s.x)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  };
  if (figure_.share_x_) {
    for (const auto& a : figure_.axes_)
      if (a.x_range_) return *a.x_range_;
    for (const auto& a : figure_.axes_) take(a);
  } else {
    const Axes& a = figure_.axes_[index];
    if (a.x_range_) return *a.x_range_;
    take(a);
  }
  const bool pad = figure_.axes_[index].equal_aspect_;
  return padded_range(lo, hi, pad ? 0.05 : 0.0);
}

std::pair<double, double> Painter::y_data_range(int index) const {
  const Axes& a = figure_.axes_[index];
  if (a.y_range_) return *a.y_range_;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  // only the points inside the x range count (a clipped half-line must not stretch y)
  const auto [x_lo, x_hi] = x_data_range(index);
  for (const auto& s : a.series_)
    for (size_t i = 0; i < s.y.size(); ++i)
      if (std::isfinite(s.y[i]) && s.x[i] >= x_lo && s.x[i] <= x_hi) lo = std::min(lo, s.y[i]), hi = std::max(hi, s.y[i]);
  return padded_range(lo, hi, 0.05);
}

std::vector<Painter::Placed> Painter::place() const {
  const int n = static_cast<int>(figure_.axes_.size());
  const QFontMetricsF tick(tick_font_), label(label_font_), title(title_font_);
  const double margin = 14 * scale_, tick_length = 5 * scale_, gap = 6 * scale_;
  std::vector<Placed> placed(n);
  for (int i = 0; i < n; ++i) {
    const auto [x0, x1] = x_data_range(i);
    const auto [y0, y1] = y_data_range(i);
    placed[i].geometry.x_min = x0, placed[i].geometry.x_max = x1;
    placed[i].geometry.y_min = y0, placed[i].geometry.y_max = y1;
    placed[i].x_tick_labels = !figure_.share_x_ || i == n - 1;
  }
  // vertical budget: figure title, per-subplot titles, x tick labels and x labels
  double top = margin + (figure_.title_.empty() ? 0 : title.height() + gap);
  const double x_labels_height = tick_length + gap + tick.height();
  double fixed = top + margin;
  for (int i = 0; i < n; ++i) {
    const Axes& a = figure_.axes_[i];
    if (!a.title_.empty()) fixed += label.height() + gap;
    if (placed[i].x_tick_labels) fixed += x_labels_height;
    if (placed[i].x_tick_labels && !a.x_label_.empty()) fixed += label.height() + gap;
    if (i > 0) fixed += 2.5 * gap;
  }
  const double plot_height = std::max(20.0, (height_ - fixed) / n);
  // horizontal budget: y label, widest y tick label (ticks depend on the height, known now)
  double widest = 0;
  bool any_y_label = false;
  for (int i = 0; i < n; ++i) {
    Placed& p = placed[i];
    p.y_ticks = readable_ticks(p.geometry.y_min, p.geometry.y_max, tick_target(plot_height, 55 * scale_));
    for (double v : p.y_ticks.values) widest = std::max(widest, tick.horizontalAdvance(qtext(tick_label(v, p.y_ticks.decimals))));
    any_y_label = any_y_label || !figure_.axes_[i].y_label_.empty();
  }
  const double left = margin + (any_y_label ? label.height() + gap : 0) + widest + gap + tick_length;
  const double right = margin + 0.5 * tick.horizontalAdvance("00000");
  const double plot_width = std::max(20.0, width_ - left - right);
  double y = top;
  for (int i = 0; i < n; ++i) {
    const Axes& a = figure_.axes_[i];
    Placed& p = placed[i];
    if (i > 0) y += 2.5 * gap;
    if (!a.title_.empty()) y += label.height() + gap;
    AxesGeometry& g = p.geometry;
    // frame lines on pixel centres and whole-pixel sizes: a crisp 1-pixel frame in the PNG
    g.left = std::floor(left) + 0.5, g.top = std::floor(y) + 0.5;
    g.width = std::floor(plot_width), g.height = std::floor(plot_height);
    if (a.equal_aspect_) {  // widen whichever range is denser so one unit is as long on both axes
      const double ux = (g.x_max - g.x_min) / g.width, uy = (g.y_max - g.y_min) / g.height;
      if (ux > uy) {
        const double mid = 0.5 * (g.y_min + g.y_max), half = 0.5 * ux * g.height;
        g.y_min = mid - half, g.y_max = mid + half;
        p.y_ticks = readable_ticks(g.y_min, g.y_max, tick_target(plot_height, 55 * scale_));
      } else {
        const double mid = 0.5 * (g.x_min + g.x_max), half = 0.5 * uy * g.width;
        g.x_min = mid - half, g.x_max = mid + half;
      }
    }
    p.x_ticks = readable_ticks(g.x_min, g.x_max, tick_target(plot_width, 95 * scale_));
    y += plot_height;
    if (p.x_tick_labels) y += x_labels_height;
    if (p.x_tick_labels && !a.x_label_.empty()) y += label.height() + gap;
  }
  return placed;
}

void Painter::paint(QPainter& painter) const {
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setRenderHint(QPainter::TextAntialiasing, true);
  const auto placed = place();
  if (!figure_.title_.empty()) {
    painter.setFont(title_font_);
    painter.setPen(kInk);
    const double h = QFontMetricsF(title_font_).height();
    painter.drawText(QRectF(0, 14 * scale_, width_, h), Qt::AlignHCenter | Qt::AlignVCenter, qtext(figure_.title_));
  }
  for (size_t i = 0; i < placed.size(); ++i) paint_axes(painter, figure_.axes_[i], placed[i]);
}

void Painter::paint_axes(QPainter& painter, const Axes& axes, const Placed& p) const {
  const AxesGeometry& g = p.geometry;
  const QRectF rect(g.left, g.top, g.width, g.height);
  const double tick_length = 5 * scale_, gap = 6 * scale_;
  const QFontMetricsF tick(tick_font_), label(label_font_);
  if (axes.grid_) {
    painter.setPen(QPen(kGrid, 1.0 * scale_));
    for (double v : p.x_ticks.values) painter.drawLine(QPointF(g.pixel_x(v), g.top), QPointF(g.pixel_x(v), g.top + g.height));
    for (double v : p.y_ticks.values) painter.drawLine(QPointF(g.left, g.pixel_y(v)), QPointF(g.left + g.width, g.pixel_y(v)));
  }
  paint_events(painter, axes, g);
  painter.save();
  painter.setClipRect(rect.adjusted(-1, -1, 1, 1));
  size_t next_color = 0;
  for (const auto& s : axes.series_) {
    const Rgb color = s.style.color ? *s.style.color : palette()[next_color++ % palette().size()];
    paint_series(painter, s, g, color);
  }
  painter.restore();
  // frame, ticks and tick labels
  painter.setPen(QPen(kInk, 1.0 * scale_));
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(rect);
  painter.setFont(tick_font_);
  for (double v : p.x_ticks.values) {
    const double x = g.pixel_x(v);
    painter.drawLine(QPointF(x, g.top + g.height), QPointF(x, g.top + g.height + tick_length));
    if (!p.x_tick_labels) continue;
    painter.drawText(QRectF(x - 60 * scale_, g.top + g.height + tick_length + 0.5 * gap, 120 * scale_, tick.height()),
                     Qt::AlignHCenter | Qt::AlignTop, qtext(tick_label(v, p.x_ticks.decimals)));
  }
  for (double v : p.y_ticks.values) {
    const double y = g.pixel_y(v);
    painter.drawLine(QPointF(g.left - tick_length, y), QPointF(g.left, y));
    painter.drawText(QRectF(0, y - tick.height() / 2, g.left - tick_length - gap, tick.height()),
                     Qt::AlignRight | Qt::AlignVCenter, qtext(tick_label(v, p.y_ticks.decimals)));
  }
  painter.setFont(label_font_);
  if (!axes.title_.empty())
    painter.drawText(QRectF(g.left, g.top - label.height() - gap, g.width, label.height()),
                     Qt::AlignHCenter | Qt::AlignBottom, qtext(axes.title_));
  if (p.x_tick_labels && !axes.x_label_.empty()) {
    const double y = g.top + g.height + tick_length + gap + tick.height() + gap;
    painter.drawText(QRectF(g.left, y, g.width, label.height()), Qt::AlignHCenter | Qt::AlignTop, qtext(axes.x_label_));
  }
  if (!axes.y_label_.empty()) {
    painter.save();
    painter.translate(14 * scale_, g.top + g.height / 2);
    painter.rotate(-90);
    painter.drawText(QRectF(-g.height / 2 - 40 * scale_, 0, g.height + 80 * scale_, label.height()),
                     Qt::AlignHCenter | Qt::AlignTop, qtext(axes.y_label_));
    painter.restore();
  }
  const bool legend = axes.legend_ ? *axes.legend_ : has_legend(axes, axes.series_);
  if (legend) paint_legend(painter, axes, g);
}

void Painter::paint_series(QPainter& painter, const Series& s, const AxesGeometry& g, const Rgb& color) const {
  QPen pen(qcolor(color), s.style.width * scale_);
  pen.setCapStyle(Qt::RoundCap);
  pen.setJoinStyle(Qt::RoundJoin);
  if (s.style.style == LineStyle::kDashed) pen.setDashPattern({4.0, 2.5});
  if (s.style.style == LineStyle::kDotted) pen.setDashPattern({1.0, 2.0});
  if (s.style.style != LineStyle::kNone) {
    QPainterPath path;
    bool pen_down = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      // far-away points (a half-line's end) are pulled in so the painter's numbers stay sane
      const QPointF point(std::clamp(g.pixel_x(s.x[i]), -1e6, 1e6), std::clamp(g.pixel_y(s.y[i]), -1e6, 1e6));
      if (pen_down) path.lineTo(point); else path.moveTo(point);
      pen_down = true;
    }
    painter.strokePath(path, pen);
  }
  if (s.style.marker == MarkerShape::kNone) return;
  const double r = 2.6 * scale_ * s.style.width / 1.8;
  painter.setPen(QPen(qcolor(color), 1.2 * scale_));
  painter.setBrush(s.style.marker == MarkerShape::kCross ? QBrush(Qt::NoBrush) : QBrush(qcolor(color)));
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const QPointF c(g.pixel_x(s.x[i]), g.pixel_y(s.y[i]));
    if (s.style.marker == MarkerShape::kCircle) painter.drawEllipse(c, r, r);
    if (s.style.marker == MarkerShape::kSquare) painter.drawRect(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r));
    if (s.style.marker == MarkerShape::kCross) {
      painter.drawLine(c + QPointF(-r, -r), c + QPointF(r, r));
      painter.drawLine(c + QPointF(-r, r), c + QPointF(r, -r));
    }
  }
  painter.setBrush(Qt::NoBrush);
}

void Painter::paint_events(QPainter& painter, const Axes& axes, const AxesGeometry& g) const {
  if (axes.events_.empty()) return;
  QPen pen(kEvent, 1.0 * scale_);
  pen.setDashPattern({3.0, 3.0});
  painter.setFont(small_font_);
  const QFontMetricsF metrics(small_font_);
  double free_from = -1e9;  // labels must not overlap the previous one
  for (const auto& e : axes.events_) {
    const double x = g.pixel_x(e.x);
    if (x < g.left - 0.5 || x > g.left + g.width + 0.5) continue;
    painter.setPen(pen);
    painter.drawLine(QPointF(x, g.top), QPointF(x, g.top + g.height));
    if (e.label.empty() || x < free_from) continue;
    const double w = metrics.horizontalAdvance(qtext(e.label));
    if (x + 3 * scale_ + w > g.left + g.width) continue;
    painter.setPen(QColor(0x66, 0x66, 0x66));
    painter.drawText(QPointF(x + 3 * scale_, g.top + metrics.ascent() + 2 * scale_), qtext(e.label));
    free_from = x + w + 8 * scale_;
  }
}

void Painter::paint_legend(QPainter& painter, const Axes& axes, const AxesGeometry& g) const {
  painter.setFont(tick_font_);
  const QFontMetricsF metrics(tick_font_);
  const double sample = 26 * scale_, pad = 7 * scale_, row = metrics.height() * 1.15;
  std::vector<std::pair<const Series*, Rgb>> rows;
  size_t next_color = 0;
  for (const auto& s : axes.series_) {
    const Rgb color = s.style.color ? *s.style.color : palette()[next_color++ % palette().size()];
    if (!s.name.empty() && s.style.in_legend) rows.emplace_back(&s, color);
  }
  double text_width = 0;
  for (const auto& [s, c] : rows) text_width = std::max(text_width, metrics.horizontalAdvance(qtext(s->name)));
  const double w = pad + sample + pad + text_width + pad, h = pad + row * rows.size() + pad * 0.4;
  const QRectF box(g.left + g.width - w - 8 * scale_, g.top + 8 * scale_, w, h);
  painter.setPen(QPen(QColor(0xBB, 0xBB, 0xBB), 0.8 * scale_));
  painter.setBrush(QColor(255, 255, 255, 225));
  painter.drawRoundedRect(box, 3 * scale_, 3 * scale_);
  painter.setBrush(Qt::NoBrush);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& [s, c] = rows[i];
    const double y = box.top() + pad + row * (i + 0.5);
    QPen pen(qcolor(c), s->style.width * scale_);
    if (s->style.style == LineStyle::kDashed) pen.setDashPattern({4.0, 2.5});
    if (s->style.style == LineStyle::kDotted) pen.setDashPattern({1.0, 2.0});
    painter.setPen(pen);
    if (s->style.style != LineStyle::kNone)
      painter.drawLine(QPointF(box.left() + pad, y), QPointF(box.left() + pad + sample, y));
    else
      painter.drawEllipse(QPointF(box.left() + pad + sample / 2, y), 2.6 * scale_, 2.6 * scale_);
    painter.setPen(kInk);
    painter.drawText(QRectF(box.left() + 2 * pad + sample, y - row / 2, text_width + pad, row),
                     Qt::AlignLeft | Qt::AlignVCenter, qtext(s->name));
  }
}

}  // namespace rigflow::plot
