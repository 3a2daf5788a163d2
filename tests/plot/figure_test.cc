// The plot library: pictures decode at the requested size, curves land where the data says
// (found in the pixels, not taken from the library's layout), SVG is well-formed and carries
// its text, bad requests are refused.
#include "framework/plot/figure.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QXmlStreamReader>
#include <cmath>
#include <filesystem>

#include "framework/error.h"
#include "tests/plot/image_probe.h"

namespace rigflow::plot {
namespace {

using testing::count_color;
using testing::curve_row;
using testing::frame_around;
using testing::first_palette_color;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rigflow_plot_" + name)).string();
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

Figure sine_figure() {
  Figure figure;
  const auto t = linspace(0, 10, 801);
  std::vector<double> y(t.size());
  for (size_t i = 0; i < t.size(); ++i) y[i] = std::sin(t[i]);
  figure.axes(0).line("sin t", t, y).x_range(0, 10).y_range(-1.5, 1.5).x_label("time [s]").y_label("y [m]");
  return figure;
}

TEST(Figure, PngDecodesAtTheRequestedSize) {
  const std::string path = temp_path("size.png");
  sine_figure().save(path, 640, 410);
  QImage image(QString::fromStdString(path));
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.width(), 640);
  EXPECT_EQ(image.height(), 410);
  std::filesystem::remove(path);
}

TEST(Figure, SineLandsWhereTheDataSays) {
  const std::string path = temp_path("sine.png");
  sine_figure().save(path, 900, 560);
  const QImage image(QString::fromStdString(path));
  ASSERT_FALSE(image.isNull());
  const auto f = frame_around(image, image.width() / 2, image.height() / 2);
  ASSERT_GT(f.left, 40);  // room for the y tick labels and label
  ASSERT_LT(f.right, image.width() - 5);
  ASSERT_GT(f.right - f.left, image.width() / 2);
  ASSERT_GT(f.bottom - f.top, image.height() / 2);
  const double width = f.right - f.left, height = f.bottom - f.top;
  for (double x : {0.7, 2.5, 4.0, 5.5, 7.1, 9.3}) {
    const double px = f.left + 0.5 + x / 10.0 * width;
    const double expected_row = f.top + 0.5 + (1.5 - std::sin(x)) / 3.0 * height;
    const auto row = curve_row(image, static_cast<int>(px), f.top + 1, f.bottom - 1, first_palette_color());
    ASSERT_TRUE(row.has_value()) << "no curve pixel at x = " << x;
    EXPECT_NEAR(*row + 0.5, expected_row, 2.0) << "x = " << x;
  }
  // nothing of the curve's colour outside the frame (no legend for one series)
  const int outside = count_color(image, first_palette_color(), 0, 0, image.width() - 1, f.top - 2) +
                      count_color(image, first_palette_color(), 0, f.bottom + 2, image.width() - 1, image.height() - 1);
  EXPECT_EQ(outside, 0);
  std::filesystem::remove(path);
}

TEST(Figure, LineClippedToTheFrameAndEventMarkerDrawn) {
  Figure figure;
  // a half-line from (1, 0) going far to the left: only its visible part is drawn
  figure.axes(0).line("half-line", {1.0, -1e9}, {0.0, 0.0}).x_range(-2, 2).y_range(-1, 1).event(0.5, "switch");
  const std::string path = temp_path("clip.png");
  figure.save(path, 600, 400);
  const QImage image(QString::fromStdString(path));
  const auto f = frame_around(image, image.width() / 2 + 17, image.height() / 2 - 23);
  const int mid_row = f.top + (f.bottom - f.top) / 2;
  const auto row_left = curve_row(image, f.left + 10, f.top + 1, f.bottom - 1, first_palette_color());
  ASSERT_TRUE(row_left.has_value());
  EXPECT_NEAR(*row_left, mid_row, 2.0);
  // x = 1.5 is right of the half-line's end: no curve there
  const int right_col = f.left + static_cast<int>(0.5 + 3.5 / 4.0 * (f.right - f.left));
  EXPECT_FALSE(curve_row(image, right_col, f.top + 1, f.bottom - 1, first_palette_color()).has_value());
  EXPECT_EQ(count_color(image, first_palette_color(), 0, 0, f.left - 2, image.height() - 1), 0);
  // the event marker: grey dashes in the column of x = 0.5
  const int event_col = f.left + static_cast<int>(0.5 + 2.5 / 4.0 * (f.right - f.left));
  int grey = 0;
  for (int j = f.top + 1; j < f.bottom; ++j) {
    const QRgb p = image.pixel(event_col, j);
    grey += (std::abs(qRed(p) - qGreen(p)) < 8 && qRed(p) < 200 && qRed(p) > 100) ? 1 : 0;
  }
  EXPECT_GT(grey, (f.bottom - f.top) / 4);
  std::filesystem::remove(path);
}

TEST(Figure, SubplotsShareTheTimeAxis) {
  Figure figure(3);
  for (int i = 0; i < 3; ++i) figure.axes(i).line("s", {0, 1, 2}, {0, i + 1.0, 0}).y_label("y [1]");
  figure.axes(2).x_label("time [s]");
  figure.axes(1).line("longer", {0, 4}, {0, 1});
  const auto g = figure.layout(800, 900);
  ASSERT_EQ(g.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(g[i].left, g[0].left);
    EXPECT_DOUBLE_EQ(g[i].width, g[0].width);
    EXPECT_DOUBLE_EQ(g[i].x_min, 0.0);
    EXPECT_DOUBLE_EQ(g[i].x_max, 4.0);  // the union over subplots
    if (i > 0) {
      EXPECT_GT(g[i].top, g[i - 1].top + g[i - 1].height);  // stacked, no overlap
    }
  }
  EXPECT_LT(g[2].top + g[2].height, 900.0);
  // y is padded by 5 % of the span on each side: subplot 1 spans [0, 2] -> [-0.1, 2.1]
  EXPECT_NEAR(g[1].y_min, -0.1, 1e-12);
  EXPECT_NEAR(g[1].y_max, 2.1, 1e-12);
}

TEST(Figure, EqualAspectMakesUnitsEquallyLong) {
  Figure figure;
  figure.axes(0).line("circle", {-1, 0, 1, 0, -1}, {0, 1, 0, -1, 0}).equal_aspect();
  const auto g = figure.layout(1000, 500)[0];
  EXPECT_NEAR((g.x_max - g.x_min) / g.width, (g.y_max - g.y_min) / g.height, 1e-12);
  EXPECT_LE(g.y_min, -1.0);
  EXPECT_GE(g.y_max, 1.0);
}

TEST(Figure, SvgIsWellFormedAndCarriesPathsAndLabels) {
  Figure figure = sine_figure();
  figure.title("A sine");
  figure.axes(0).line("cos t", {0, 5, 10}, {1, 0, -1});
  const std::string path = temp_path("sine.svg");
  figure.save(path, 700, 450);
  QFile file(QString::fromStdString(path));
  ASSERT_TRUE(file.open(QIODevice::ReadOnly));
  const QByteArray bytes = file.readAll();
  QXmlStreamReader xml(bytes);
  int paths = 0, texts = 0;
  QString all_text, width;
  while (!xml.atEnd()) {
    xml.readNext();
    if (!xml.isStartElement()) continue;
    if (xml.name() == u"svg") width = xml.attributes().value("viewBox").toString();
    if (xml.name() == u"path" || xml.name() == u"polyline") ++paths;
    if (xml.name() == u"text") {
      ++texts;
      all_text += xml.readElementText(QXmlStreamReader::IncludeChildElements) + "|";
    }
  }
  ASSERT_FALSE(xml.hasError()) << xml.errorString().toStdString();
  EXPECT_EQ(width.toStdString(), "0 0 700 450");  // the drawing's coordinates are the pixel size
  EXPECT_GE(paths, 2);
  for (const char* label : {"time [s]", "y [m]", "A sine", "sin t", "cos t"})
    EXPECT_TRUE(all_text.contains(QString::fromUtf8(label))) << label << " missing in " << all_text.toStdString();
  std::filesystem::remove(path);
}

TEST(Figure, RefusesOtherExtensionsAndSizes) {
  const Figure figure = sine_figure();
  try {
    figure.save(temp_path("x.jpg"), 400, 300);
    FAIL() << "a .jpg was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(".png or .svg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(figure.save(temp_path("x.png"), 10, 300), UserError);
  EXPECT_THROW(figure.save("/nonexistent-dir/x.png", 400, 300), UserError);
  EXPECT_THROW(Figure().axes(0).line("bad", {1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(Figure().axes(1), std::out_of_range);
}

TEST(Figure, PngBytesDecode) {
  const auto bytes = sine_figure().png(320, 200);
  QImage image;
  ASSERT_TRUE(image.loadFromData(bytes.data(), static_cast<int>(bytes.size()), "PNG"));
  EXPECT_EQ(image.size(), QSize(320, 200));
}

}  // namespace
}  // namespace rigflow::plot
