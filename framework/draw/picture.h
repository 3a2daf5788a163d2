// What a picture of a diagram shows, independent of how it is laid out: the blocks with their
// ports, the subsystems' own ports, the wires as written (with their resolved widths) and the
// subsystems as nested groups. Built from the spec (for the wires and subsystem ports, which
// building resolves away) and the built diagram (for the widths, which building resolves).
#pragma once

#include <string>
#include <vector>

#include "framework/diagram.h"
#include "framework/diagram_spec.h"

namespace rigflow::draw {

struct PictureNode {
  std::string id;     // unique: the block's full name ("arm/link"), or "arm.u" for a subsystem port
  std::string title;  // what is shown: "link", or the port name "u"
  std::string type;   // the block type; "" for a subsystem port
  std::string group;  // the subsystem instance it sits in ("" at the top level, "arm", "arm/hand")
  std::vector<std::string> inputs;   // port names (blocks only)
  std::vector<std::string> outputs;
  bool is_subsystem_port = false;
  bool is_subsystem_input = false;  // for a subsystem port: an input of its instance
};

struct PictureWire {
  int from_node = -1;
  int from_port = -1;  // index into the node's outputs; -1 for a subsystem port node
  int to_node = -1;
  int to_port = -1;    // index into the node's inputs; -1 for a subsystem port node
  int width = 0;       // number of values the wire carries
  std::string label;   // "" (a whole port of width 1), "4" (a whole port of width 4), "[1]", "[0:2]"
  bool feedback = false;  // runs against the left-to-right flow (closes a loop)
  std::string text;       // "plant.x[1] -> gyro.in"; full names inside subsystems ("arm/k.out -> arm.y")
};

struct PictureGroup {
  std::string id;      // the instance's full name, "arm/hand"
  std::string title;   // its own name, "hand"
  std::string parent;  // "" or the enclosing instance
};

struct DiagramPicture {
  std::string name;
  std::vector<PictureNode> nodes;
  std::vector<PictureWire> wires;    // one per wire of the spec, in its order
  std::vector<PictureGroup> groups;  // parents before children
};

// `diagram` must be the result of building `spec` (so the widths are resolved).
DiagramPicture describe_picture(const DiagramSpec& spec, const Diagram& diagram);

}  // namespace rigflow::draw
