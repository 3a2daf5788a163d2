#include "hwio/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rigflow::hwio {
namespace {
std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

sockaddr_in make_address(const std::string& address, int port) {
  sockaddr_in result{};
  result.sin_family = AF_INET;
  result.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &result.sin_addr) != 1)
    throw std::invalid_argument("'" + address + "' is not a numeric IPv4 address");
  if (port < 0 || port > 65535) throw std::invalid_argument("UDP port " + std::to_string(port) + " is out of range");
  return result;
}
}  // namespace

unsigned int termios_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    default: throw std::invalid_argument("unsupported baud rate " + std::to_string(baud));
  }
}

SerialTransport::SerialTransport(const std::string& device, int baud) : device_(device) {
  const speed_t speed = termios_speed(baud);
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(system_error("cannot open serial device " + device));
  termios settings{};
  if (tcgetattr(fd_, &settings) != 0) {
    const std::string message = system_error(device + " is not a terminal");
    ::close(fd_);
    throw std::runtime_error(message);
  }
  cfmakeraw(&settings);  // 8N1, no echo, no translation of bytes
  settings.c_cflag |= CLOCAL | CREAD;
  settings.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  settings.c_cc[VMIN] = 0;
  settings.c_cc[VTIME] = 0;
  cfsetispeed(&settings, speed);
  cfsetospeed(&settings, speed);
  if (tcsetattr(fd_, TCSANOW, &settings) != 0) {
    const std::string message = system_error("cannot configure " + device);
    ::close(fd_);
    throw std::runtime_error(message);
  }
  tcflush(fd_, TCIOFLUSH);
}

std::unique_ptr<SerialTransport> SerialTransport::open_pseudo_terminal(const std::string& link_path) {
  std::unique_ptr<SerialTransport> transport(new SerialTransport());
  transport->fd_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (transport->fd_ < 0 || grantpt(transport->fd_) != 0 || unlockpt(transport->fd_) != 0)
    throw std::runtime_error(system_error("cannot create a pseudo-terminal"));
  const char* other_end = ptsname(transport->fd_);
  if (!other_end) throw std::runtime_error(system_error("cannot name the pseudo-terminal"));
  termios settings{};
  tcgetattr(transport->fd_, &settings);
  cfmakeraw(&settings);
  tcsetattr(transport->fd_, TCSANOW, &settings);
  ::unlink(link_path.c_str());  // a link left by an earlier run
  if (::symlink(other_end, link_path.c_str()) != 0)
    throw std::runtime_error(system_error("cannot create the link " + link_path));
  transport->device_ = std::string(other_end) + " (linked as " + link_path + ")";
  transport->link_path_ = link_path;
  return transport;
}

SerialTransport::~SerialTransport() {
  if (fd_ >= 0) ::close(fd_);
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
}

bool SerialTransport::send(const std::uint8_t* data, std::size_t size) {
  const ssize_t written = ::write(fd_, data, size);
  return written == static_cast<ssize_t>(size);
}

long SerialTransport::receive(std::uint8_t* buffer, std::size_t capacity) {
  const ssize_t got = ::read(fd_, buffer, capacity);
  if (got >= 0) return static_cast<long>(got);
  return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
}

UdpTransport::UdpTransport(int local_port, int remote_port, const std::string& remote_address,
                           const std::string& local_address) {
  const sockaddr_in local = make_address(local_address, local_port);
  const sockaddr_in remote = make_address(remote_address, remote_port);
  static_assert(sizeof(remote) <= sizeof(remote_));
  std::memcpy(remote_, &remote, sizeof(remote));
  remote_text_ = remote_address + ":" + std::to_string(remote_port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(system_error("cannot create a UDP socket"));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const std::string message = system_error("cannot bind UDP " + local_address + ":" + std::to_string(local_port));
    ::close(fd_);
    throw std::runtime_error(message);
  }
  sockaddr_in bound{};
  socklen_t length = sizeof(bound);
  getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  local_port_ = ntohs(bound.sin_port);
  description_ = "udp " + local_address + ":" + std::to_string(local_port_) + " -> " + remote_text_;
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpTransport::send(const std::uint8_t* data, std::size_t size) {
  const ssize_t sent = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(remote_), sizeof(sockaddr_in));
  return sent == static_cast<ssize_t>(size);
}

long UdpTransport::receive(std::uint8_t* buffer, std::size_t capacity) {
  const ssize_t got = ::recv(fd_, buffer, capacity, 0);
  if (got >= 0) return static_cast<long>(got);
  // ECONNREFUSED: an earlier datagram found no listener (the peer is not up yet).
  return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) ? 0 : -1;
}

}  // namespace rigflow::hwio
