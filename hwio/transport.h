// Byte transports to the rig: a serial line (termios, raw 8N1) and UDP datagrams. Both are
// non-blocking, so the real-time loop polls them: send() writes what it can now, receive()
// returns what has arrived (0 if nothing). Opening may allocate and throw; sending and
// receiving never allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace rigflow::hwio {

class Transport {
 public:
  virtual ~Transport() = default;
  // Sends `size` bytes (one frame). False if the transport could not take them now.
  virtual bool send(const std::uint8_t* data, std::size_t size) = 0;
  // Copies up to `capacity` received bytes (one datagram for UDP); 0 if none; -1 on error.
  virtual long receive(std::uint8_t* buffer, std::size_t capacity) = 0;
  virtual std::string describe() const = 0;
};

// A serial device in raw mode (no echo, no line editing, 8 data bits, no parity, 1 stop bit).
class SerialTransport : public Transport {
 public:
  // Throws std::runtime_error naming the device if it cannot be opened or configured.
  SerialTransport(const std::string& device, int baud);
  // The emulator's end of a new pseudo-terminal pair; `link_path` becomes a symbolic link to
  // the other end, which the host opens as its serial device. The link is removed on close.
  static std::unique_ptr<SerialTransport> open_pseudo_terminal(const std::string& link_path);
  ~SerialTransport() override;
  bool send(const std::uint8_t* data, std::size_t size) override;
  long receive(std::uint8_t* buffer, std::size_t capacity) override;
  std::string describe() const override { return "serial " + device_; }
  int descriptor() const { return fd_; }

 private:
  SerialTransport() = default;
  std::string device_;
  std::string link_path_;
  int fd_ = -1;
};

// UDP: binds `local_port` on `local_address` and sends to `remote_address:remote_port`.
// Addresses are numeric IPv4; the defaults keep everything on the loopback interface.
class UdpTransport : public Transport {
 public:
  UdpTransport(int local_port, int remote_port, const std::string& remote_address = "127.0.0.1",
               const std::string& local_address = "127.0.0.1");
  ~UdpTransport() override;
  bool send(const std::uint8_t* data, std::size_t size) override;
  long receive(std::uint8_t* buffer, std::size_t capacity) override;
  std::string describe() const override { return description_; }
  int local_port() const { return local_port_; }  // the bound port (useful with local_port 0)

 private:
  int fd_ = -1;
  int local_port_ = 0;
  std::string remote_text_, description_;
  unsigned char remote_[16] = {};  // sockaddr_in
};

// Baud rate -> termios speed constant; throws std::invalid_argument for an unsupported rate.
unsigned int termios_speed(int baud);

}  // namespace rigflow::hwio
