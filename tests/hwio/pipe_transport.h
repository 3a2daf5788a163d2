// Two ends of a lossless datagram pipe in memory: the host's and the firmware's Transport, for
// tests that run both sides of the rig link tick by tick in one process; and the rig file those
// tests share.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "hwio/transport.h"

namespace rigflow::hwio {

struct Pipe {
  std::mutex mutex;
  std::deque<std::vector<std::uint8_t>> to_firmware, to_host;
};

class PipeEnd : public Transport {
 public:
  PipeEnd(Pipe& pipe, bool host) : pipe_(pipe), host_(host) {}
  bool send(const std::uint8_t* data, std::size_t size) override {
    std::lock_guard<std::mutex> lock(pipe_.mutex);
    (host_ ? pipe_.to_firmware : pipe_.to_host).emplace_back(data, data + size);
    return true;
  }
  long receive(std::uint8_t* buffer, std::size_t capacity) override {
    std::lock_guard<std::mutex> lock(pipe_.mutex);
    auto& queue = host_ ? pipe_.to_host : pipe_.to_firmware;
    if (queue.empty()) return 0;
    const std::size_t size = std::min(capacity, queue.front().size());
    std::copy(queue.front().begin(), queue.front().begin() + static_cast<long>(size), buffer);
    queue.pop_front();
    return static_cast<long>(size);
  }
  std::string describe() const override { return "pipe"; }

 private:
  Pipe& pipe_;
  bool host_;
};

// A rig file replacing `plant` (diagrams/rigs/tlip_plant.yaml's pendulum) with one sensor,
// plant.x[0] in 1e-6 rad counts, and one actuator, plant.V in 1e-4 V counts; `settings` are
// YAML lines added at the end (e.g. "heartbeat: 20 ms\n"). The transport is never opened.
inline std::string pipe_rig_text(const std::string& period, const std::string& watchdog,
                                 const std::string& settings = "") {
  return "rigflow_rig: 1\n"
         "transport: {type: udp, port: 1, host_port: 2}\n"
         "period: " + period + "\n"
         "replaces: [plant]\n"
         "sensors:\n"
         "  - {channel: 0, port: \"plant.x[0]\", scale: 1e-6}\n"
         "actuators:\n"
         "  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], safe: 0}\n"
         "watchdog: " + watchdog + "\n"
         "sensor_timeout: 50 ms\n" + settings;
}

}  // namespace rigflow::hwio
