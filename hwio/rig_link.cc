// What both ends of a rig link share: where the channels' signals live, their names, the
// transport and the clock. The ends themselves: rig_link_host.cc and rig_link_firmware.cc.
#include "hwio/rig_link.h"

#include <time.h>

namespace rigflow::hwio {
namespace {

int block_of(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = compiled.diagram().block_index(channel.block);
  if (block < 0) throw UserError(channel.where, "the diagram has no block '" + channel.block + "'");
  return block;
}

}  // namespace

std::int64_t monotonic_nanoseconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int output_signal_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = block_of(compiled, channel);
  const Block& b = compiled.diagram().block(block);
  const int port = b.output_index(channel.port);
  if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no output '" + channel.port + "'");
  if (channel.element >= b.outputs()[port].width)
    throw UserError(channel.where, "element " + std::to_string(channel.element) + " is beyond the width " +
                                       std::to_string(b.outputs()[port].width) + " of " + channel.block + "." +
                                       channel.port);
  return compiled.output_offset(block, port) + channel.element;
}

int input_source_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = block_of(compiled, channel);
  const Block& b = compiled.diagram().block(block);
  const int port = b.input_index(channel.port);
  if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no input '" + channel.port + "'");
  const SignalSource& source = compiled.diagram().source(block, port);
  if (channel.element >= source.width)
    throw UserError(channel.where, "element " + std::to_string(channel.element) + " is beyond the width of " +
                                       channel.block + "." + channel.port);
  return compiled.output_offset(source.block, source.port) + source.offset + channel.element;
}

std::string channel_name(const RigChannelSpec& channel) {
  return channel.block + "." + channel.port + "[" + std::to_string(channel.element) + "]";
}

std::unique_ptr<Transport> open_transport(const RigTransportSpec& spec, bool firmware_side) {
  if (spec.type == "serial") return std::make_unique<SerialTransport>(spec.device, spec.baud);
  if (firmware_side) {
    if (spec.host_port == 0) throw UserError("the emulator needs the transport's 'host_port' to answer to");
    return std::make_unique<UdpTransport>(spec.port, spec.host_port, spec.host_address, spec.address);
  }
  return std::make_unique<UdpTransport>(spec.host_port, spec.port, spec.address, spec.host_address);
}

}  // namespace rigflow::hwio
