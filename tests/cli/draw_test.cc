// rigflow draw, run as a user runs it: the SVG is read back with Qt's XML reader and checked
// against the diagram as loaded (every block, type and port name shown, one drawn path per
// wire written, subsystems framed around their blocks, the loop running left to right with
// the feedback arrow into the plant); the PNG is decoded with QImage; errors are placed.
#include <QImage>
#include <QXmlStreamReader>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rigflow_draw_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Box {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool contains(const Box& b) const { return b.x0 >= x0 && b.x1 <= x1 && b.y0 >= y0 && b.y1 <= y1; }
  double center_x() const { return (x0 + x1) / 2; }
};

// One <g class="node|edge|cluster"> of Graphviz's SVG.
struct SvgGroup {
  std::string kind, id, title;
  std::vector<std::string> texts;
  int paths_drawn = 0;  // <path> elements with a non-empty d
  Box outline;          // from the points of its paths and polygons
  Box arrow;            // edges: the arrowhead polygon
};

struct Svg {
  bool well_formed = false;
  std::string error;
  double width_pt = 0, height_pt = 0;
  std::vector<SvgGroup> groups;
  std::vector<const SvgGroup*> of_kind(const std::string& kind) const {
    std::vector<const SvgGroup*> found;
    for (const auto& g : groups)
      if (g.kind == kind) found.push_back(&g);
    return found;
  }
  const SvgGroup* titled(const std::string& kind, const std::string& title) const {
    for (const auto& g : groups)
      if (g.kind == kind && g.title == title) return &g;
    return nullptr;
  }
};

void add_points(const QString& text, Box& box) {
  static const std::regex number(R"(-?\d+(\.\d+)?)");
  const std::string s = text.toStdString();
  std::vector<double> values;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator(); ++it)
    values.push_back(std::stod(it->str()));
  for (size_t i = 0; i + 1 < values.size(); i += 2) box.add(values[i], values[i + 1]);
}

Svg parse_svg(const std::string& bytes) {
  Svg svg;
  QXmlStreamReader xml(QByteArray::fromStdString(bytes));
  SvgGroup* current = nullptr;
  int depth_in_group = 0;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isStartElement()) {
      const QString name = xml.name().toString();
      const auto attrs = xml.attributes();
      if (name == "svg") {
        svg.width_pt = attrs.value("width").toString().remove("pt").toDouble();
        svg.height_pt = attrs.value("height").toString().remove("pt").toDouble();
      }
      if (current) ++depth_in_group;
      const QString kind = attrs.value("class").toString();
      if (name == "g" && (kind == "node" || kind == "edge" || kind == "cluster") && !current) {
        svg.groups.push_back({kind.toStdString(), attrs.value("id").toString().toStdString(), "", {}, 0, {}, {}});
        current = &svg.groups.back();
        depth_in_group = 0;
      } else if (current && name == "title") {
        current->title = xml.readElementText().toStdString();
        --depth_in_group;
      } else if (current && name == "text") {
        current->texts.push_back(xml.readElementText().toStdString());
        --depth_in_group;
      } else if (current && name == "path") {
        if (!attrs.value("d").isEmpty()) ++current->paths_drawn;
        add_points(attrs.value("d").toString(), current->outline);
      } else if (current && name == "polygon") {
        add_points(attrs.value("points").toString(), current->kind == "edge" ? current->arrow : current->outline);
      }
    } else if (xml.isEndElement() && current) {
      if (depth_in_group-- == 0) current = nullptr;
    }
  }
  svg.well_formed = !xml.hasError();
  svg.error = xml.errorString().toStdString();
  return svg;
}

bool contains(const std::vector<std::string>& texts, const std::string& wanted) {
  return std::find(texts.begin(), texts.end(), wanted) != texts.end();
}

struct Drawn {
  DiagramSpec spec;
  Diagram diagram;
  Svg svg;
};

// Draws `diagram_file` as SVG and loads the diagram independently, to check one against the other.
Drawn draw_svg(const std::string& diagram_file, const std::string& tag) {
  const std::string out = temporary(tag + ".svg");
  const CommandResult r = run_rigflow("draw " + diagram_file + " -o " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // Graphviz had nothing to warn about (ports all found, for instance)
  DiagramSpec spec = load_diagram_file(diagram_file);
  Diagram diagram = build_diagram(spec, hwio::standard_and_hwio_registry());
  Drawn d{std::move(spec), std::move(diagram), parse_svg(read_file(out))};
  std::filesystem::remove(out);
  return d;
}

// Every block is a node titled with its full name that shows its own name, type and ports.
void expect_every_block_shown(const Drawn& d) {
  EXPECT_EQ(d.svg.of_kind("node").size(), static_cast<size_t>(d.diagram.num_blocks()) + d.spec.pass_throughs.size());
  for (int b = 0; b < d.diagram.num_blocks(); ++b) {
    const Block& block = d.diagram.block(b);
    const SvgGroup* node = d.svg.titled("node", block.name());
    ASSERT_NE(node, nullptr) << block.name();
    const std::string local = block.name().substr(block.name().rfind('/') + 1);
    EXPECT_TRUE(contains(node->texts, local)) << block.name();
    EXPECT_TRUE(contains(node->texts, d.diagram.block_types()[b])) << block.name();
    for (const auto& port : block.inputs()) EXPECT_TRUE(contains(node->texts, port.name)) << block.name();
    for (const auto& port : block.outputs()) EXPECT_TRUE(contains(node->texts, port.name)) << block.name();
  }
  for (const auto& p : d.spec.pass_throughs) {
    const SvgGroup* node = d.svg.titled("node", p.block + "." + p.port);
    ASSERT_NE(node, nullptr) << p.block << "." << p.port;
    EXPECT_TRUE(contains(node->texts, p.port));
  }
}

// One edge per wire written, each drawn as a path with an arrowhead.
void expect_every_wire_drawn(const Drawn& d) {
  const auto edges = d.svg.of_kind("edge");
  ASSERT_EQ(edges.size(), d.spec.wires.size());
  std::set<std::string> ids;
  for (const auto* e : edges) {
    EXPECT_GE(e->paths_drawn, 1) << e->id;
    EXPECT_LT(e->arrow.x0, e->arrow.x1) << e->id;
    ids.insert(e->id);
  }
  for (size_t w = 0; w < d.spec.wires.size(); ++w) EXPECT_EQ(ids.count("wire" + std::to_string(w)), 1u);
}

const SvgGroup& edge(const Svg& svg, int index) {
  for (const auto& g : svg.groups)
    if (g.kind == "edge" && g.id == "wire" + std::to_string(index)) return g;
  throw std::runtime_error("no edge wire" + std::to_string(index));
}

TEST(DrawCommand, MomentumBalancingReadsLikeThePapersFigure4) {
  const Drawn d = draw_svg(source_path("diagrams/tlip_momentum.yaml"), "tlip");
  ASSERT_TRUE(d.svg.well_formed) << d.svg.error;
  ASSERT_EQ(d.spec.wires.size(), 7u);  // counted in the file
  expect_every_block_shown(d);
  expect_every_wire_drawn(d);
  EXPECT_TRUE(d.svg.of_kind("cluster").empty());
  // Left to right as in Fig. 4: plant G, the gyro's saturation P, the mux, the gain K.
  const double plant = d.svg.titled("node", "plant")->outline.center_x();
  const double gyro = d.svg.titled("node", "gyro")->outline.center_x();
  const double measured = d.svg.titled("node", "measured")->outline.center_x();
  const double controller = d.svg.titled("node", "controller")->outline.center_x();
  EXPECT_LT(plant, gyro);
  EXPECT_LT(gyro, measured);
  EXPECT_LT(measured, controller);
  // The feedback (wire 6, controller.u -> plant.V) ends with its arrow at the plant's left edge.
  const SvgGroup& feedback = edge(d.svg, 6);
  const Box& plant_box = d.svg.titled("node", "plant")->outline;
  EXPECT_NEAR(feedback.arrow.x1, plant_box.x0, 2.0);
  // Widths and selections: measured.out (wire 5) carries the 4 states, plant.x[1] (wire 1) one element.
  EXPECT_TRUE(contains(edge(d.svg, 5).texts, "4"));
  EXPECT_TRUE(contains(edge(d.svg, 1).texts, "[1]"));
  EXPECT_TRUE(edge(d.svg, 6).texts.empty());  // a single value: no label
}

TEST(DrawCommand, SubsystemsAreFramedAroundTheirBlocks) {
  const Drawn d = draw_svg(source_path("tests/diagrams/draw/nested_subsystems.yaml"), "nested");
  ASSERT_TRUE(d.svg.well_formed) << d.svg.error;
  expect_every_block_shown(d);
  expect_every_wire_drawn(d);
  EXPECT_EQ(d.svg.of_kind("cluster").size(), 4u);  // lags, lags/a, lags/b, picked
  for (const std::string instance : {"lags", "lags/a", "lags/b", "picked"}) {
    const SvgGroup* frame = d.svg.titled("cluster", "cluster_" + instance);
    ASSERT_NE(frame, nullptr) << instance;
    EXPECT_TRUE(contains(frame->texts, instance.substr(instance.rfind('/') + 1))) << instance;
    for (const auto* node : d.svg.of_kind("node")) {
      const bool inside = node->title.rfind(instance + "/", 0) == 0 || node->title.rfind(instance + ".", 0) == 0;
      EXPECT_EQ(frame->outline.contains(node->outline), inside) << node->title << " in " << instance;
    }
  }
  EXPECT_TRUE(d.svg.titled("cluster", "cluster_lags")->outline.contains(d.svg.titled("cluster", "cluster_lags/a")->outline));
}

QImage draw_png(const std::string& dpi, const std::string& tag) {
  const std::string out = temporary(tag + ".png");
  const CommandResult r = run_rigflow("draw " + source_path("diagrams/tlip_momentum.yaml") + " -o " + out + " --dpi " + dpi);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  QImage image(QString::fromStdString(out), "PNG");
  std::filesystem::remove(out);
  return image;
}

TEST(DrawCommand, PngDecodesAtTheLayoutsSizeAndResolution) {
  const Drawn d = draw_svg(source_path("diagrams/tlip_momentum.yaml"), "tlip_size");
  const QImage at96 = draw_png("96", "96");
  const QImage at192 = draw_png("192", "192");
  ASSERT_FALSE(at96.isNull());
  ASSERT_FALSE(at192.isNull());
  // Graphviz sizes are points (1/72 inch): the picture is the SVG's size scaled by dpi / 72.
  EXPECT_NEAR(at96.width(), d.svg.width_pt * 96 / 72, 3);
  EXPECT_NEAR(at96.height(), d.svg.height_pt * 96 / 72, 3);
  EXPECT_NEAR(at192.width(), 2 * at96.width(), 3);
  EXPECT_GT(at96.width(), 300);  // five blocks side by side cannot be smaller
  // Something is drawn: dark ink (frames, text, wires) covers part of it, but not most.
  int dark = 0;
  for (int y = 0; y < at96.height(); ++y)
    for (int x = 0; x < at96.width(); ++x) dark += qGray(at96.pixel(x, y)) < 128;
  const double share = static_cast<double>(dark) / (at96.width() * at96.height());
  EXPECT_GT(share, 0.005);
  EXPECT_LT(share, 0.3);
}

TEST(DrawCommand, DotOutputIsTheLaidOutGraph) {
  const std::string out = temporary("tlip.dot");
  const CommandResult r = run_rigflow("draw " + source_path("diagrams/tlip_momentum.yaml") + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string dot = read_file(out);
  std::filesystem::remove(out);
  EXPECT_NE(dot.find("digraph"), std::string::npos);
  EXPECT_NE(dot.find("pos=\""), std::string::npos);  // positions from the layout
}

// Like run, plot and the other commands that write a file, draw says which it wrote.
TEST(DrawCommand, SaysWhichFileItWrote) {
  const std::string out = temporary("said.svg");
  const CommandResult r = run_rigflow("draw " + source_path("diagrams/first_order_lag.yaml") + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + out + "\n");
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove(out);
}

TEST(DrawCommand, Errors) {
  const std::string lag = source_path("diagrams/first_order_lag.yaml");
  const std::string jpg = temporary("lag.jpg");
  CommandResult r = run_rigflow("draw " + lag + " -o " + jpg);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: -o " + jpg + ": unknown picture format '.jpg'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(jpg));

  r = run_rigflow("draw " + source_path("tests/diagrams/malformed/input_fed_twice.yaml") + " -o " + temporary("x.svg"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(input_fed_twice\.yaml:\d+:\d+: error: input \S+ is fed twice)"))) << r.err;
  EXPECT_FALSE(std::filesystem::exists(temporary("x.svg")));

  r = run_rigflow("draw " + lag + " -o /nonexistent-directory/lag.svg");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: -o /nonexistent-directory/lag.svg: cannot write"), std::string::npos) << r.err;

  r = run_rigflow("draw " + lag);  // no -o
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rigflow::testing
