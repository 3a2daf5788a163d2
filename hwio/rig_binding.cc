#include "hwio/rig_binding.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hwio/hardware_block.h"

namespace rigflow::hwio {
namespace {

bool bound(const std::vector<RigChannelSpec>& channels, const std::string& block, const std::string& port,
           int element) {
  for (const auto& c : channels)
    if (c.block == block && c.port == port && c.element == element) return true;
  return false;
}

}  // namespace

std::vector<int> bind_rig(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path) {
  std::vector<int> replaced = replaced_block_indices(rig, diagram, diagram_path);
  check_rig_bindings(rig, diagram, replaced);
  check_rig_units(rig, diagram);
  return replaced;
}

void check_rig_units(const RigSpec& rig, const Diagram& diagram) {
  const auto check = [&](const RigChannelSpec& channel, bool actuator) {
    const int block = diagram.block_index(channel.block);
    if (!channel.unit || block < 0) return;
    const Block& b = diagram.block(block);
    const int port = actuator ? b.input_index(channel.port) : b.output_index(channel.port);
    if (port < 0) return;
    const ElementUnits units = actuator ? diagram.input_units(block, port) : diagram.output_units(block, port);
    if (channel.element >= static_cast<int>(units.size()) || !units[channel.element]) return;
    const Dimension& expected = *units[channel.element];
    if (!dimension_accepts(expected, *channel.unit))
      throw UserError(channel.unit_where, "'" + channel.unit_key + "' is " + dimension_name(*channel.unit) + " ('" +
                                              channel.unit_text + "'), but " + channel.block + "." + channel.port +
                                              "[" + std::to_string(channel.element) + "] " +
                                              (actuator ? "expects " : "carries ") + unit_symbol(expected));
  };
  for (const auto& channel : rig.sensors) check(channel, false);
  for (const auto& channel : rig.actuators) check(channel, true);
}

std::vector<int> replaced_block_indices(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path) {
  std::vector<int> blocks;
  for (const std::string& name : rig.replaces) {
    const int block = diagram.block_index(name);
    if (block < 0)
      throw UserError(SourceLocation{rig.file, 0, 0},
                      "'replaces' names '" + name + "', which " + diagram_path + " does not have");
    blocks.push_back(block);
  }
  return blocks;
}

std::vector<int> twin_replaced_blocks(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path) {
  const std::vector<int> simulated = replaced_block_indices(rig, diagram, diagram_path);
  std::vector<int> others;
  for (int b = 0; b < diagram.num_blocks(); ++b)
    if (std::find(simulated.begin(), simulated.end(), b) == simulated.end()) others.push_back(b);
  return others;
}

void check_rig_bindings(const RigSpec& rig, const Diagram& diagram, const std::vector<int>& replaced) {
  std::vector<char> is_replaced(diagram.num_blocks(), 0);
  for (int b : replaced) is_replaced[b] = 1;
  const SourceLocation where{rig.file, 0, 0};
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    for (int p = 0; p < static_cast<int>(block.inputs().size()); ++p) {
      const SignalSource& source = diagram.source(b, p);
      if (source.block < 0 || is_replaced[b] == is_replaced[source.block]) continue;
      const Block& from = diagram.block(source.block);
      const std::string& output = from.outputs()[source.port].name;
      if (is_replaced[source.block]) {
        for (int i = source.offset; i < source.offset + source.width; ++i)
          if (!bound(rig.sensors, from.name(), output, i))
            throw UserError(where, block.name() + "." + block.inputs()[p].name + " reads " + from.name() + "." + output +
                                       "[" + std::to_string(i) + "], which the hardware replaces, but no sensor "
                                       "channel measures it");
      } else {
        for (int i = 0; i < source.width; ++i)
          if (!bound(rig.actuators, block.name(), block.inputs()[p].name, i))
            throw UserError(where, from.name() + "." + output + " drives " + block.name() + "." +
                                       block.inputs()[p].name + "[" + std::to_string(i) +
                                       "], which the hardware replaces, but no actuator channel sends it");
      }
    }
  }
}

std::vector<int> command_source_blocks(const RigSpec& rig, const Diagram& plant) {
  std::vector<int> blocks;
  for (const auto& channel : rig.actuators) {
    const int block = plant.block_index(channel.block);
    if (block < 0) throw UserError(channel.where, "the diagram has no block '" + channel.block + "'");
    const int port = plant.block(block).input_index(channel.port);
    if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no input '" + channel.port + "'");
    blocks.push_back(plant.source(block, port).block);
  }
  return blocks;
}

int sensor_model_block(const RigChannelSpec& channel, const Diagram& plant) {
  const int block = plant.block_index(channel.block);
  if (block < 0) return -1;
  const int port = plant.block(block).output_index(channel.port);
  int found = -1;
  for (int b = 0; b < plant.num_blocks() && port >= 0; ++b) {
    const auto* sensor = dynamic_cast<const HardwareBlock*>(&plant.block(b));
    if (!sensor || !sensor->is_sensor()) continue;
    const SignalSource& source = plant.source(b, 0);
    if (source.block != block || source.port != port || source.offset != channel.element) continue;
    if (found >= 0)
      throw UserError(channel.where, "two sensor blocks, '" + plant.block(found).name() + "' and '" + sensor->name() +
                                         "', read " + channel.block + "." + channel.port + "[" +
                                         std::to_string(channel.element) + "]: the emulator streams one");
    found = b;
    const double count = sensor->physical_per_count();
    if (std::abs(std::abs(channel.scale) - count) > 1e-9 * count) {
      std::ostringstream message;
      message.precision(10);
      message << "'scale' " << channel.scale << " differs from the count " << count << " of sensor block '"
              << sensor->name() << "', which reads " << channel.block << "." << channel.port << "["
              << channel.element << "]: the channel would not carry its counts";
      throw UserError(channel.where, message.str());
    }
  }
  return found;
}

}  // namespace rigflow::hwio
