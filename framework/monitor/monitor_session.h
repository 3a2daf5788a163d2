// One run of the live monitor's server thread (monitor_server.h starts and stops it): the page
// over HTTP, the WebSocket clients and their change requests, and the pump that drains the
// channel's rings into messages for the clients. Everything here lives on the server thread.
#pragma once

#include <QByteArray>
#include <QHttpServer>
#include <QJsonObject>
#include <QString>
#include <QTimer>
#include <QWebSocket>
#include <QWebSocketServer>
#include <chrono>
#include <cstdint>
#include <vector>

#include "framework/monitor/monitor_channel.h"
#include "framework/monitor/monitor_server.h"
#include "framework/realtime/statistics.h"

namespace rigflow::monitor {

// A change request after its checks: tunable slots and their new values.
struct Changes {
  std::vector<int> slots;
  std::vector<double> values;
};

// The server thread builds one when it starts and destroys it, closing every client, when the
// caller stops the monitor.
class MonitorSession {
 public:
  // `channel` and `options` must outlive the session.
  MonitorSession(MonitorChannel& channel, const ServerOptions& options);
  ~MonitorSession() { close_clients(); }
  MonitorSession(const MonitorSession&) = delete;
  MonitorSession& operator=(const MonitorSession&) = delete;

  // Binds the page and the WebSocket to the address; false if either cannot listen.
  bool listen(const QByteArray& page);
  quint16 port() const { return port_; }
  quint16 socket_port() const { return sockets_.serverPort(); }
  void start_pump();

 private:
  void add_routes();
  void accept_clients();
  bool allowed_origin(const QString& origin) const;
  QJsonObject hello() const;
  void handle(QWebSocket* socket, const QString& raw);
  // Checks every change of a request (one, or a group under "changes") before any is queued;
  // returns why it is refused, or an empty string.
  QString check_changes(const QJsonObject& request, Changes& changes) const;
  int find_slot(const QJsonObject& item) const;  // -1 if no tunable has that id or name
  void pump();
  void drain_ticks();
  void broadcast_samples();
  void broadcast_applied();
  void broadcast_stats_when_due();
  void broadcast(const QJsonObject& message);
  void close_clients();

  MonitorChannel& channel_;
  const ServerOptions& options_;
  const QString host_;
  QByteArray page_;
  QHttpServer http_;
  // Qt 6.4's QHttpServer does not upgrade unrouted requests reliably, so the WebSocket has a
  // QWebSocketServer of its own on the same address (a free port, written into the page).
  QWebSocketServer sockets_;
  quint16 port_ = 0;
  std::vector<QWebSocket*> clients_;
  std::vector<double> current_;  // each tunable slot's value, as last applied by the loop
  realtime::DurationHistogram lateness_, compute_;
  std::int64_t ticks_ = 0, overruns_ = 0, serial_ = 0;
  QTimer pump_timer_;
  std::chrono::steady_clock::time_point next_stats_ = std::chrono::steady_clock::now();
};

}  // namespace rigflow::monitor
