#include "framework/draw/render.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <map>
#include <memory>
#include <stdexcept>

#include "framework/error.h"

namespace rigflow::draw {

namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr const char* kInk = "#2b3a4a";        // block frames, wires
constexpr const char* kBlockFill = "#f3f7fb";
constexpr const char* kPortInk = "#50606f";    // port names, block types
constexpr const char* kGroupInk = "#7d8b99";   // subsystem frames
constexpr const char* kGroupFill = "#fbfaf4";
constexpr const char* kSubsystemPortFill = "#fdf1d6";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Graphviz's C API takes char* for strings it only reads (and copies).
char* c(const char* text) { return const_cast<char*>(text); }
char* c(const std::string& text) { return const_cast<char*>(text.c_str()); }

void set(void* object, const char* name, const std::string& value) { agsafeset(object, c(name), c(value), c("")); }

void set_html(Agraph_t* root, void* object, const char* name, const std::string& html) {
  char* label = agstrdup_html(root, c(html));
  agsafeset(object, c(name), label, c(""));
  agstrfree(root, label);
}

std::string escape_html(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

// One column of port names; each name's cell is the port the wires attach to.
std::string port_column(const std::vector<std::string>& names, char prefix, const char* align) {
  std::string html = "<TD><TABLE BORDER=\"0\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"3\">";
  for (size_t p = 0; p < names.size(); ++p)
    html += std::string("<TR><TD PORT=\"") + prefix + std::to_string(p) + "\" ALIGN=\"" + align +
            "\"><FONT POINT-SIZE=\"10\" COLOR=\"" + kPortInk + "\">" + escape_html(names[p]) + "</FONT></TD></TR>";
  return html + "</TABLE></TD>";
}

// A block: inputs down the left edge, name and type in the middle, outputs down the right edge.
std::string block_label(const PictureNode& node) {
  std::string html = std::string("<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"0\" STYLE=\"rounded\"") +
                     " COLOR=\"" + kInk + "\" BGCOLOR=\"" + kBlockFill + "\"><TR>";
  if (!node.inputs.empty()) html += port_column(node.inputs, 'i', "LEFT");
  html += "<TD CELLPADDING=\"7\"><B>" + escape_html(node.title) + "</B><BR/><FONT POINT-SIZE=\"9\" COLOR=\"" +
          kPortInk + "\"><I>" + escape_html(node.type) + "</I></FONT></TD>";
  if (!node.outputs.empty()) html += port_column(node.outputs, 'o', "RIGHT");
  return html + "</TR></TABLE>";
}

// Collects Graphviz's messages (it would print them to stderr) for the caller.
std::string* g_messages = nullptr;
int collect_message(char* message) {
  if (g_messages) *g_messages += message;
  return 0;
}

class GraphvizGraph {
 public:
  explicit GraphvizGraph(const DiagramPicture& picture) : picture_(picture) {
    root_ = agopen(c("diagram"), Agdirected, nullptr);
    if (!root_) throw std::runtime_error("Graphviz could not create a graph");
    set_defaults();
    for (const auto& group : picture_.groups) add_group(group);
    for (const auto& node : picture_.nodes) add_node(node);
    for (size_t w = 0; w < picture_.wires.size(); ++w) add_wire(picture_.wires[w], w);
  }
  ~GraphvizGraph() { agclose(root_); }
  GraphvizGraph(const GraphvizGraph&) = delete;
  GraphvizGraph& operator=(const GraphvizGraph&) = delete;

  Agraph_t* root() const { return root_; }

 private:
  void set_defaults() {
    agattr(root_, AGRAPH, c("rankdir"), c("LR"));
    agattr(root_, AGRAPH, c("fontname"), c(kFont));
    agattr(root_, AGRAPH, c("bgcolor"), c("white"));
    agattr(root_, AGRAPH, c("nodesep"), c("0.3"));
    agattr(root_, AGRAPH, c("ranksep"), c("0.55"));
    agattr(root_, AGRAPH, c("pad"), c("0.25"));
    set(root_, "label", picture_.name);
    set(root_, "labelloc", "t");
    set(root_, "fontsize", "15");
    agattr(root_, AGNODE, c("label"), c("\\N"));
    agattr(root_, AGNODE, c("shape"), c("plain"));
    agattr(root_, AGNODE, c("fontname"), c(kFont));
    agattr(root_, AGNODE, c("fontsize"), c("12"));
    agattr(root_, AGNODE, c("fontcolor"), c(kInk));
    agattr(root_, AGEDGE, c("fontname"), c(kFont));
    agattr(root_, AGEDGE, c("fontsize"), c("9"));
    agattr(root_, AGEDGE, c("fontcolor"), c(kPortInk));
    agattr(root_, AGEDGE, c("color"), c(kInk));
    agattr(root_, AGEDGE, c("arrowsize"), c("0.7"));
    agattr(root_, AGEDGE, c("label"), c(""));
  }

  void add_group(const PictureGroup& group) {
    Agraph_t* parent = group.parent.empty() ? root_ : groups_.at(group.parent);
    Agraph_t* sub = agsubg(parent, c("cluster_" + group.id), 1);
    set(sub, "label", group.title);
    set(sub, "labeljust", "l");
    set(sub, "labelloc", "t");
    set(sub, "fontsize", "11");
    set(sub, "fontcolor", kGroupInk);
    set(sub, "style", "rounded,filled");
    set(sub, "color", kGroupInk);
    set(sub, "fillcolor", kGroupFill);
    groups_[group.id] = sub;
  }

  void add_node(const PictureNode& node) {
    Agraph_t* owner = node.group.empty() ? root_ : groups_.at(node.group);
    Agnode_t* n = agnode(owner, c(node.id), 1);
    if (node.is_subsystem_port) {
      // An arrow-shaped tag: where a signal enters or leaves the subsystem.
      set(n, "shape", "cds");
      set(n, "style", "filled");
      set(n, "fillcolor", kSubsystemPortFill);
      set(n, "color", kGroupInk);
      set(n, "fontsize", "10");
      set(n, "margin", "0.08,0.02");
      set(n, "height", "0.3");
      set(n, "label", node.title);
    } else {
      set_html(root_, n, "label", block_label(node));
    }
    nodes_.push_back(n);
  }

  static std::string port_of(int port, char prefix, const char* side) {
    return port < 0 ? side : std::string(1, prefix) + std::to_string(port) + ":" + side;
  }

  void add_wire(const PictureWire& wire, size_t index) {
    std::string tail_port = port_of(wire.from_port, 'o', "e");
    std::string head_port = port_of(wire.to_port, 'i', "w");
    Agnode_t* tail = nodes_[wire.from_node];
    Agnode_t* head = nodes_[wire.to_node];
    // Feedback is laid out as if it ran forwards from the input it feeds to the output it
    // comes from, and drawn with the arrow at that input: the loop stays compact.
    if (wire.feedback) {
      std::swap(tail, head);
      std::swap(tail_port, head_port);
    }
    const std::string name = "wire" + std::to_string(index);
    Agedge_t* e = agedge(root_, tail, head, c(name), 1);
    set(e, "id", name);
    set(e, "tailport", tail_port);
    set(e, "headport", head_port);
    if (wire.feedback) set(e, "dir", "back");
    if (!wire.label.empty()) set(e, "label", wire.label);
    if (wire.width > 1) set(e, "penwidth", "1.8");  // vectors drawn heavier, as in most block editors
  }

  const DiagramPicture& picture_;
  Agraph_t* root_ = nullptr;
  std::map<std::string, Agraph_t*> groups_;
  std::vector<Agnode_t*> nodes_;
};

struct ContextDeleter {
  void operator()(GVC_t* gvc) const { gvFreeContext(gvc); }
};

}  // namespace

PictureFormat picture_format_for_path(const std::string& path) {
  if (ends_with(path, ".svg")) return PictureFormat::kSvg;
  if (ends_with(path, ".png")) return PictureFormat::kPng;
  if (ends_with(path, ".dot") || ends_with(path, ".gv")) return PictureFormat::kDot;
  const size_t dot = path.rfind('.');
  const std::string extension = dot == std::string::npos || path.find('/', dot) != std::string::npos ? "" : path.substr(dot);
  throw UserError("-o " + path + ": unknown picture format" + (extension.empty() ? "" : " '" + extension + "'") +
                  "; the file name must end in .svg, .png or .dot");
}

RenderedPicture render_picture(const DiagramPicture& picture, const RenderOptions& options) {
  RenderedPicture result;
  g_messages = &result.warnings;
  agseterrf(collect_message);
  agreseterrors();
  std::unique_ptr<GVC_t, ContextDeleter> gvc(gvContext());
  GraphvizGraph graph(picture);
  if (options.format == PictureFormat::kPng) set(graph.root(), "dpi", std::to_string(options.dpi));
  const char* format = options.format == PictureFormat::kPng   ? "png:cairo"
                       : options.format == PictureFormat::kSvg ? "svg"
                                                               : "dot";
  if (gvLayout(gvc.get(), graph.root(), "dot") != 0) {
    g_messages = nullptr;
    throw std::runtime_error("Graphviz could not lay the diagram out: " + result.warnings);
  }
  char* data = nullptr;
  unsigned int length = 0;
  const int status = gvRenderData(gvc.get(), graph.root(), format, &data, &length);
  if (data) result.bytes.assign(data, length);
  gvFreeRenderData(data);
  gvFreeLayout(gvc.get(), graph.root());
  g_messages = nullptr;
  agseterrf(nullptr);
  if (status != 0 || result.bytes.empty())
    throw std::runtime_error(std::string("Graphviz could not render ") + format +
                             " (is its plugin installed? the cairo one comes with libgvc6): " + result.warnings);
  return result;
}

}  // namespace rigflow::draw
