// The live monitor's server (docs/monitor.md): one Qt HTTP server on one port, in a thread of
// its own with its own Qt event loop (never the real-time thread): a Qt HTTP server serves the
// monitor page (monitor_page.html, a Qt resource) at "/", and a QWebSocketServer on the same
// address (a free port the page is told) streams the channel's samples and statistics as JSON
// and accepts parameter changes carrying the session token.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "framework/monitor/monitor_channel.h"

namespace rigflow::monitor {

struct MonitorAddress {
  std::string host = "127.0.0.1";  // loopback unless the user names another address
  int port = 0;                    // 0: any free port
};
// Parses "[ADDR:]PORT". Throws UserError naming `option` on bad input.
MonitorAddress parse_monitor_address(const std::string& text, const std::string& option = "--monitor");

// 32 hex digits from std::random_device (the kernel's random source).
std::string make_session_token();

struct ServerOptions {
  MonitorAddress address;
  std::string title;      // shown on the page (the diagram's name)
  double period = 1e-3;   // the loop's period, seconds
  std::string token;      // empty: a fresh one
  // Receives what the page's self-test posts (docs/monitor.md); called on the server thread.
  std::function<void(const std::string&)> on_selftest;
};

class MonitorServer {
 public:
  MonitorServer(MonitorChannel& channel, ServerOptions options);
  ~MonitorServer();  // stops
  MonitorServer(const MonitorServer&) = delete;
  MonitorServer& operator=(const MonitorServer&) = delete;

  // Starts the thread and listens; throws std::runtime_error if the address cannot be bound.
  void start();
  void stop();
  int port() const { return port_; }                // the page (HTTP)
  int socket_port() const { return socket_port_; }  // the WebSocket
  const std::string& token() const { return options_.token; }
  std::string url() const;  // http://HOST:PORT/?token=...

 private:
  struct State;
  void run();

  MonitorChannel& channel_;
  ServerOptions options_;
  int port_ = 0, socket_port_ = 0;
  std::unique_ptr<State> state_;
};

}  // namespace rigflow::monitor
