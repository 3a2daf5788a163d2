#include "framework/plot/figure.h"

#include <QBuffer>
#include <QFile>
#include <QGuiApplication>
#include <QImage>
#include <QSvgGenerator>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "framework/error.h"
#include "framework/plot/painter.h"

namespace rigflow::plot {

const std::vector<Rgb>& palette() {
  static const std::vector<Rgb> colors = {
      {0x00, 0x72, 0xB2},  // blue
      {0xD5, 0x5E, 0x00},  // vermillion
      {0x00, 0x9E, 0x73},  // bluish green
      {0xCC, 0x79, 0xA7},  // reddish purple
      {0xE6, 0x9F, 0x00},  // orange
      {0x56, 0xB4, 0xE9},  // sky blue
      {0x00, 0x00, 0x00},  // black
      {0x88, 0x88, 0x88},  // grey
  };
  return colors;
}

Axes& Axes::line(std::string name, std::vector<double> x, std::vector<double> y, SeriesStyle style) {
  if (x.size() != y.size())
    throw std::invalid_argument("series '" + name + "': x has " + std::to_string(x.size()) + " points, y has " +
                                std::to_string(y.size()));
  series_.push_back(Series{std::move(name), std::move(x), std::move(y), style});
  return *this;
}
Axes& Axes::event(double x, std::string label) {
  events_.push_back(EventMarker{x, std::move(label)});
  return *this;
}
Axes& Axes::x_label(std::string text) { x_label_ = std::move(text); return *this; }
Axes& Axes::y_label(std::string text) { y_label_ = std::move(text); return *this; }
Axes& Axes::title(std::string text) { title_ = std::move(text); return *this; }
Axes& Axes::x_range(double lo, double hi) {
  if (!(hi > lo)) throw std::invalid_argument("x range: the upper end must exceed the lower");
  x_range_ = {lo, hi};
  return *this;
}
Axes& Axes::y_range(double lo, double hi) {
  if (!(hi > lo)) throw std::invalid_argument("y range: the upper end must exceed the lower");
  y_range_ = {lo, hi};
  return *this;
}
Axes& Axes::equal_aspect(bool on) { equal_aspect_ = on; return *this; }
Axes& Axes::legend(bool on) { legend_ = on; return *this; }
Axes& Axes::grid(bool on) { grid_ = on; return *this; }

Figure::Figure(int subplots) : axes_(static_cast<size_t>(std::max(1, subplots))) {}
Axes& Figure::axes(int index) { return axes_.at(static_cast<size_t>(index)); }
const Axes& Figure::axes(int index) const { return axes_.at(static_cast<size_t>(index)); }
Axes& Figure::add_axes() { return axes_.emplace_back(); }
Figure& Figure::title(std::string text) { title_ = std::move(text); return *this; }
Figure& Figure::share_x(bool on) { share_x_ = on; return *this; }

namespace {

// Qt's debug and warning chatter (e.g. "XDG_RUNTIME_DIR not set") is not the user's business
// on a command line; critical and fatal messages still reach stderr.
void quiet_messages(QtMsgType type, const QMessageLogContext&, const QString& message) {
  if (type == QtCriticalMsg || type == QtFatalMsg) std::fprintf(stderr, "qt: %s\n", message.toLocal8Bit().constData());
}

}  // namespace

void ensure_gui_application() {
  if (QGuiApplication::instance()) return;
  ::setenv("QT_QPA_PLATFORM", "offscreen", 1);  // never look for a display
  qInstallMessageHandler(quiet_messages);
  static int argc = 1;
  static char name[] = "rigflow";
  static char* argv[] = {name, nullptr};
  static QGuiApplication* app = new QGuiApplication(argc, argv);  // lives as long as the process
  (void)app;
}

namespace {

std::string lower_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_size(int width, int height) {
  if (width < 50 || height < 50 || width > 20000 || height > 20000)
    throw UserError("picture size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside 50..20000 pixels");
}

QImage render(const Figure& figure, int width, int height) {
  QImage image(width, height, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::white);
  QPainter painter(&image);
  Painter(figure, width, height).paint(painter);
  painter.end();
  return image;
}

}  // namespace

std::vector<AxesGeometry> Figure::layout(int width, int height) const {
  check_size(width, height);
  ensure_gui_application();
  std::vector<AxesGeometry> result;
  for (const auto& placed : Painter(*this, width, height).place()) result.push_back(placed.geometry);
  return result;
}

std::vector<unsigned char> Figure::png(int width, int height) const {
  check_size(width, height);
  ensure_gui_application();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  render(*this, width, height).save(&buffer, "PNG");
  return std::vector<unsigned char>(bytes.begin(), bytes.end());
}

void Figure::save(const std::string& path, int width, int height) const {
  const std::string ext = lower_extension(path);
  if (ext != "png" && ext != "svg")
    throw UserError("cannot draw '" + path + "': the picture's name must end in .png or .svg");
  check_size(width, height);
  ensure_gui_application();
  QFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) throw UserError("cannot write '" + path + "'");
  if (ext == "png") {
    if (!render(*this, width, height).save(&file, "PNG")) throw UserError("cannot write '" + path + "'");
    return;
  }
  QSvgGenerator svg;
  svg.setOutputDevice(&file);
  svg.setSize(QSize(width, height));
  svg.setViewBox(QRect(0, 0, width, height));
  svg.setResolution(96);
  svg.setTitle(QString::fromStdString(title_.empty() ? "rigflow plot" : title_));
  svg.setDescription("drawn by rigflow");
  QPainter painter(&svg);
  painter.fillRect(QRect(0, 0, width, height), Qt::white);
  Painter(*this, width, height).paint(painter);
  painter.end();
  if (file.error() != QFileDevice::NoError) throw UserError("cannot write '" + path + "'");
}

}  // namespace rigflow::plot
