#include "framework/draw/picture.h"

#include <map>
#include <set>
#include <stdexcept>

namespace rigflow::draw {

namespace {

std::string last_path_element(const std::string& name) {
  const size_t slash = name.rfind('/');
  return slash == std::string::npos ? name : name.substr(slash + 1);
}

std::string enclosing_instance(const std::string& name) {
  const size_t slash = name.rfind('/');
  return slash == std::string::npos ? "" : name.substr(0, slash);
}

std::vector<std::string> port_names(const std::vector<PortDeclaration>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return names;
}

// Full names, so a wire inside a subsystem reads "arm/link.out -> arm.y".
std::string endpoint_text(const Endpoint& e) {
  std::string text = e.port_path();
  if (e.count == 1) text += "[" + std::to_string(e.first) + "]";
  if (e.count > 1) text += "[" + std::to_string(e.first) + ":" + std::to_string(e.first + e.count) + "]";
  return text;
}

class PictureBuilder {
 public:
  PictureBuilder(const DiagramSpec& spec, const Diagram& diagram) : spec_(spec), diagram_(diagram) {}

  DiagramPicture build() {
    picture_.name = spec_.name;
    add_nodes();
    add_groups();
    for (size_t w = 0; w < spec_.wires.size(); ++w) feeds_[spec_.wires[w].to.port_path()] = w;
    for (const auto& w : spec_.wires) add_wire(w);
    mark_feedback();
    return std::move(picture_);
  }

 private:
  void add_node(PictureNode node) {
    index_[node.id] = static_cast<int>(picture_.nodes.size());
    picture_.nodes.push_back(std::move(node));
  }

  // Subsystem inputs first and outputs last: the order seeds where the flow starts.
  void add_nodes() {
    for (const auto& p : spec_.pass_throughs)
      if (p.is_input) add_node(subsystem_port(p));
    for (int b = 0; b < diagram_.num_blocks(); ++b) {
      const Block& block = diagram_.block(b);
      PictureNode node;
      node.id = block.name();
      node.title = last_path_element(block.name());
      node.type = diagram_.block_types()[b];
      node.group = enclosing_instance(block.name());
      node.inputs = port_names(block.inputs());
      node.outputs = port_names(block.outputs());
      add_node(std::move(node));
    }
    for (const auto& p : spec_.pass_throughs)
      if (!p.is_input) add_node(subsystem_port(p));
  }

  static PictureNode subsystem_port(const PassThroughSpec& p) {
    PictureNode node;
    node.id = p.block + "." + p.port;
    node.title = p.port;
    node.group = p.block;
    node.is_subsystem_port = true;
    node.is_subsystem_input = p.is_input;
    return node;
  }

  // Every instance that holds a block or a port, and every instance enclosing those.
  void add_groups() {
    std::set<std::string> seen;
    for (const auto& node : picture_.nodes)
      for (std::string g = node.group; !g.empty(); g = enclosing_instance(g)) seen.insert(g);
    // std::set orders "a" before "a/b": parents come first.
    for (const auto& g : seen) picture_.groups.push_back({g, last_path_element(g), enclosing_instance(g)});
  }

  int node_of(const Endpoint& e) const {
    auto it = index_.find(diagram_.block_index(e.block) >= 0 ? e.block : e.port_path());
    if (it == index_.end()) throw std::logic_error("draw: wire end " + e.text + " is neither a block nor a port");
    return it->second;
  }

  // The width of the signal an endpoint reads, following subsystem ports back to a block output.
  int source_width(const Endpoint& e, int depth) const {
    if (e.count >= 0) return e.count;
    const int b = diagram_.block_index(e.block);
    if (b >= 0) return diagram_.block(b).outputs()[diagram_.block(b).output_index(e.port)].width;
    auto feed = feeds_.find(e.port_path());
    if (feed == feeds_.end() || depth > 64) return 0;  // not possible in a built diagram
    return source_width(spec_.wires[feed->second].from, depth + 1);
  }

  void add_wire(const WireSpec& w) {
    PictureWire wire;
    wire.from_node = node_of(w.from);
    wire.to_node = node_of(w.to);
    const PictureNode& from = picture_.nodes[wire.from_node];
    const PictureNode& to = picture_.nodes[wire.to_node];
    if (!from.is_subsystem_port) wire.from_port = diagram_.block(diagram_.block_index(from.id)).output_index(w.from.port);
    if (!to.is_subsystem_port) wire.to_port = diagram_.block(diagram_.block_index(to.id)).input_index(w.to.port);
    wire.width = source_width(w.from, 0);
    if (w.from.count == 1)
      wire.label = "[" + std::to_string(w.from.first) + "]";
    else if (w.from.count > 1)
      wire.label = "[" + std::to_string(w.from.first) + ":" + std::to_string(w.from.first + w.from.count) + "]";
    else if (wire.width > 1)
      wire.label = std::to_string(wire.width);
    wire.text = endpoint_text(w.from) + " -> " + endpoint_text(w.to);
    picture_.wires.push_back(std::move(wire));
  }

  // Depth-first search from the nodes nothing feeds (then from the rest, in order); a wire to a
  // node still on the search path closes a loop and is drawn as feedback, so the other wires
  // decide the left-to-right order. Iterative: a diagram may be long.
  void mark_feedback() {
    const size_t n = picture_.nodes.size();
    std::vector<std::vector<int>> out(n);
    std::vector<bool> fed(n, false);
    for (size_t w = 0; w < picture_.wires.size(); ++w) {
      out[picture_.wires[w].from_node].push_back(static_cast<int>(w));
      fed[picture_.wires[w].to_node] = true;
    }
    std::vector<int> roots;
    for (size_t i = 0; i < n; ++i)
      if (!fed[i]) roots.push_back(static_cast<int>(i));
    for (size_t i = 0; i < n; ++i)
      if (fed[i]) roots.push_back(static_cast<int>(i));
    enum class Mark { kNew, kOnPath, kDone };
    std::vector<Mark> mark(n, Mark::kNew);
    for (int root : roots) {
      if (mark[root] != Mark::kNew) continue;
      std::vector<std::pair<int, size_t>> stack{{root, 0}};  // node, next out-wire to follow
      mark[root] = Mark::kOnPath;
      while (!stack.empty()) {
        auto& [node, next] = stack.back();
        if (next == out[node].size()) {
          mark[node] = Mark::kDone;
          stack.pop_back();
          continue;
        }
        PictureWire& wire = picture_.wires[out[node][next++]];
        if (mark[wire.to_node] == Mark::kOnPath) {
          wire.feedback = true;
        } else if (mark[wire.to_node] == Mark::kNew) {
          mark[wire.to_node] = Mark::kOnPath;
          stack.emplace_back(wire.to_node, 0);  // invalidates `node` and `next`: not used again
        }
      }
    }
  }

  const DiagramSpec& spec_;
  const Diagram& diagram_;
  DiagramPicture picture_;
  std::map<std::string, int> index_;
  std::map<std::string, size_t> feeds_;  // destination port path -> wire
};

}  // namespace

DiagramPicture describe_picture(const DiagramSpec& spec, const Diagram& diagram) {
  return PictureBuilder(spec, diagram).build();
}

}  // namespace rigflow::draw
