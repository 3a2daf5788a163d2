// A transport that is its own rig: every command frame sent is answered by one sensor frame,
// armed, whose channels read a state near the pendulum's trim with a small wobble (so that the
// stuck-sensor check never fires), and naming the answered command as the one it applied (the
// applied-command field; constructed with `says_applied` false, it is a rig that omits it).
// For benchmarks and tests of the host side (HostLink and the
// executor) without a socket, an emulator, or a second process competing for the cores.
// Allocates nothing after construction.
#pragma once

#include <cstdint>

#include "hwio/protocol.h"
#include "hwio/rig_file.h"
#include "hwio/transport.h"

namespace rigflow::hwio {

class InMemoryRig : public Transport {
 public:
  explicit InMemoryRig(const RigSpec& rig, bool says_applied = true) : rig_(rig), says_applied_(says_applied) {}
  bool send(const std::uint8_t* data, std::size_t size) override;
  long receive(std::uint8_t* buffer, std::size_t capacity) override;
  std::string describe() const override { return "in-memory loopback rig"; }

  long frames_answered() const { return answered_; }

 private:
  const RigSpec& rig_;
  bool says_applied_;
  std::uint16_t sequence_ = 0;
  std::uint8_t bytes_[kMaxFrameBytes] = {};
  std::size_t size_ = 0;
  long answered_ = 0;
};

}  // namespace rigflow::hwio
