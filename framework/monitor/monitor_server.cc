#include "framework/monitor/monitor_server.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QHostAddress>
#include <QHttpServer>
#include <QHttpServerRequest>
#include <QHttpServerResponse>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>
#include <QUrlQuery>
#include <QWebSocket>
#include <QWebSocketServer>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "framework/error.h"
#include "framework/realtime/statistics.h"

namespace rigflow::monitor {
namespace {

constexpr int kPumpMilliseconds = 20;    // samples leave at 50 messages a second
constexpr int kStatsMilliseconds = 250;  // statistics four times a second
constexpr qint64 kMaxMessageBytes = 4096;
constexpr int kMaxGroup = 64;  // changes in one message (the loop's queue holds 256)
constexpr qsizetype kMaxSelftestBytes = 65536;

bool same_token(const std::string& given, const std::string& expected) {
  // Every character compared whatever the first mismatch, so timing reveals nothing.
  if (given.size() != expected.size() || expected.empty()) return false;
  unsigned char difference = 0;
  for (std::size_t i = 0; i < given.size(); ++i)
    difference |= static_cast<unsigned char>(given[i] ^ expected[i]);
  return difference == 0;
}

QString text(const std::string& s) { return QString::fromStdString(s); }

QJsonObject percentiles_us(const realtime::DurationHistogram& h) {
  QJsonObject o;
  o["p50"] = static_cast<double>(h.percentile(0.50)) * 1e-3;
  o["p99"] = static_cast<double>(h.percentile(0.99)) * 1e-3;
  o["max"] = static_cast<double>(h.max()) * 1e-3;
  return o;
}

}  // namespace

MonitorAddress parse_monitor_address(const std::string& text_in, const std::string& option) {
  MonitorAddress address;
  std::string port_text = text_in;
  const auto colon = text_in.rfind(':');
  if (colon != std::string::npos) {
    address.host = text_in.substr(0, colon);
    if (address.host.size() >= 2 && address.host.front() == '[' && address.host.back() == ']')
      address.host = address.host.substr(1, address.host.size() - 2);  // [::1]:8080
    port_text = text_in.substr(colon + 1);
    if (address.host.empty()) throw UserError(option + ": '" + text_in + "': the address before ':' is empty");
    if (QHostAddress(text(address.host)).isNull())
      throw UserError(option + ": '" + address.host + "' is not an IP address (e.g. 127.0.0.1)");
  }
  std::size_t used = 0;
  int port = -1;
  try {
    port = std::stoi(port_text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port_text.size() || port_text.empty() || port < 0 || port > 65535)
    throw UserError(option + ": '" + text_in + "' must be [ADDR:]PORT with a port from 0 to 65535");
  address.port = port;
  return address;
}

std::string make_session_token() {
  std::random_device device;  // /dev/urandom (or the CPU's generator) on Linux
  static const char* digits = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 8; ++i) {
    const unsigned value = device();
    for (int nibble = 0; nibble < 4; ++nibble) token += digits[(value >> (4 * nibble)) & 0xF];
  }
  return token;
}

// Everything the server thread owns, plus the start-up handshake with the caller.
struct MonitorServer::State {
  std::thread thread;
  std::mutex mutex;  // start-up and stop only; the real-time loop never touches it
  std::condition_variable changed;
  bool listening = false, failed = false;
  std::string error;
  QEventLoop* loop = nullptr;
};

MonitorServer::MonitorServer(MonitorChannel& channel, ServerOptions options)
    : channel_(channel), options_(std::move(options)), state_(std::make_unique<State>()) {
  if (options_.token.empty()) options_.token = make_session_token();
}

MonitorServer::~MonitorServer() { stop(); }

std::string MonitorServer::url() const {
  const bool v6 = options_.address.host.find(':') != std::string::npos;
  const std::string host = v6 ? "[" + options_.address.host + "]" : options_.address.host;
  return "http://" + host + ":" + std::to_string(port_) + "/?token=" + options_.token;
}

void MonitorServer::start() {
  if (state_->thread.joinable()) throw std::logic_error("the monitor was already started");
  state_->thread = std::thread([this] { run(); });
  std::unique_lock lock(state_->mutex);
  state_->changed.wait(lock, [this] { return state_->listening || state_->failed; });
  if (state_->failed) {
    lock.unlock();
    state_->thread.join();
    throw std::runtime_error(state_->error);
  }
}

void MonitorServer::stop() {
  if (!state_->thread.joinable()) return;
  {
    std::lock_guard lock(state_->mutex);
    if (state_->loop) QMetaObject::invokeMethod(state_->loop, "quit", Qt::QueuedConnection);
  }
  state_->thread.join();
}

void MonitorServer::run() {
  // Qt needs an application object; rigflow rt has none, a test may have its own.
  std::unique_ptr<QCoreApplication> application;
  static int argc = 1;
  static char name[] = "rigflow";
  static char* argv[] = {name, nullptr};
  if (!QCoreApplication::instance()) application = std::make_unique<QCoreApplication>(argc, argv);

  QEventLoop loop;
  QHttpServer http;
  std::vector<QWebSocket*> clients;
  realtime::DurationHistogram lateness, compute;
  std::int64_t ticks = 0, overruns = 0, serial = 0;
  const std::vector<TunableSlot>& tunable_slots = channel_.tunables();
  std::vector<double> current;
  for (const auto& slot : tunable_slots) current.push_back(slot.initial);
  const std::string& token = options_.token;

  const auto send = [](QWebSocket* socket, const QJsonObject& message) {
    socket->sendTextMessage(QString::fromUtf8(QJsonDocument(message).toJson(QJsonDocument::Compact)));
  };
  const auto broadcast = [&](const QJsonObject& message) {
    const QString encoded = QString::fromUtf8(QJsonDocument(message).toJson(QJsonDocument::Compact));
    for (QWebSocket* socket : clients) socket->sendTextMessage(encoded);
  };
  const auto hello = [&] {
    QJsonObject message{{"type", "hello"}, {"title", text(options_.title)}, {"period", options_.period},
                        {"sample_every", channel_.sample_every()}};
    QJsonArray columns, tunables, supervisors;
    for (const auto& label : channel_.columns()) columns.append(text(label));
    for (std::size_t i = 0; i < tunable_slots.size(); ++i)
      tunables.append(QJsonObject{{"id", static_cast<int>(i)}, {"name", text(tunable_slots[i].label)},
                                  {"min", tunable_slots[i].min}, {"max", tunable_slots[i].max}, {"value", current[i]}});
    for (const auto& s : channel_.supervisors()) {
      QJsonArray modes;
      for (const auto& m : s.modes) modes.append(text(m));
      supervisors.append(QJsonObject{{"block", text(s.block)}, {"modes", modes}, {"column", s.column}});
    }
    message["columns"] = columns;
    message["tunables"] = tunables;
    message["supervisors"] = supervisors;
    return message;
  };

  // A change: {"type": "set", "token": T, "id": N or "name": "block.param[i]", "value": V}, or
  // several at once: {"type": "set", "token": T, "changes": [{"id" or "name", "value"}, ...]}.
  const auto handle = [&](QWebSocket* socket, const QString& raw) {
    QJsonParseError parse_error;
    const QJsonDocument document = QJsonDocument::fromJson(raw.toUtf8(), &parse_error);
    QJsonObject reply{{"type", "error"}};
    const QJsonObject request = document.object();
    if (request.contains("request")) reply["request"] = request["request"];
    const auto refuse = [&](const QString& why) {
      reply["message"] = why;
      send(socket, reply);
    };
    if (!document.isObject()) return refuse("not a JSON object: " + parse_error.errorString());
    if (request["type"].toString() != "set") return refuse("unknown message type '" + request["type"].toString() + "'");
    if (!same_token(request["token"].toString().toStdString(), token))
      return refuse("refused: a change needs the session token that rigflow rt printed at start");
    // One change ("id"/"name" and "value" in the message), or several applied together
    // between the same two ticks ("changes": [{"id" or "name", "value"}, ...]); every one is
    // checked before any is queued.
    const bool group = request.contains("changes");
    QJsonArray items;
    if (!group) items.append(request);
    else if (request["changes"].isArray()) items = request["changes"].toArray();
    if (items.isEmpty()) return refuse("'changes' must be a non-empty array of {\"id\" or \"name\", \"value\"}");
    if (items.size() > kMaxGroup) return refuse(QString("at most %1 changes in one message").arg(kMaxGroup));
    std::vector<int> slots;
    std::vector<double> values;
    for (const QJsonValue& entry : items) {
      const QJsonObject item = entry.toObject();
      int slot = -1;
      if (item["id"].isDouble()) {
        const double id = item["id"].toDouble();
        if (id == std::floor(id) && id >= 0 && id < static_cast<double>(tunable_slots.size())) slot = static_cast<int>(id);
      } else if (item["name"].isString()) {
        for (std::size_t i = 0; i < tunable_slots.size(); ++i)
          if (text(tunable_slots[i].label) == item["name"].toString()) slot = static_cast<int>(i);
      }
      if (slot < 0) return refuse("no tunable parameter with that id or name (the hello message lists them)");
      if (!item["value"].isDouble()) return refuse("'value' must be a number");
      const double value = item["value"].toDouble();
      const TunableSlot& s = tunable_slots[slot];
      if (!std::isfinite(value) || value < s.min || value > s.max)
        return refuse(QString("%1 = %2 is outside its range [%3, %4]").arg(text(s.label)).arg(value).arg(s.min).arg(s.max));
      slots.push_back(slot);
      values.push_back(value);
    }
    if (!channel_.request_changes(slots.data(), values.data(), static_cast<int>(slots.size()), ++serial))
      return refuse("the loop has not yet taken the previous changes; try again");
    for (std::size_t i = 0; i < slots.size(); ++i) {
      QJsonObject accepted{{"type", "accepted"}, {"id", slots[i]}, {"name", text(tunable_slots[slots[i]].label)},
                           {"value", values[i]}, {"serial", static_cast<double>(serial)}};
      if (request.contains("request")) accepted["request"] = request["request"];
      send(socket, accepted);
    }
  };

  const QString host = text(options_.address.host);
  const auto allowed_origin = [&](const QString& origin) {
    // Browsers send the page's origin; a page from elsewhere may not watch or steer the rig.
    if (origin.isEmpty()) return true;  // not a browser (a test client, a script)
    const QString port = QString::number(port_);
    const bool v6 = host.contains(':');
    return origin == "http://" + (v6 ? "[" + host + "]" : host) + ":" + port ||
           origin == "http://localhost:" + port || origin == "http://127.0.0.1:" + port;
  };
  // Qt 6.4's QHttpServer does not upgrade unrouted requests reliably, so the WebSocket has a
  // QWebSocketServer of its own on the same address (a free port, written into the page).
  QWebSocketServer sockets("rigflow monitor", QWebSocketServer::NonSecureMode);
  QObject::connect(&sockets, &QWebSocketServer::newConnection, [&] {
    while (sockets.hasPendingConnections()) {
      QWebSocket* socket = sockets.nextPendingConnection();
      if (!allowed_origin(socket->origin())) {
        socket->close(QWebSocketProtocol::CloseCodePolicyViolated, "origin not allowed");
        socket->deleteLater();
        continue;
      }
      socket->setMaxAllowedIncomingMessageSize(kMaxMessageBytes);
      clients.push_back(socket);
      QObject::connect(socket, &QWebSocket::textMessageReceived, socket,
                       [&, socket](const QString& message) { handle(socket, message); });
      QObject::connect(socket, &QWebSocket::disconnected, socket, [&, socket] {
        std::erase(clients, socket);
        socket->deleteLater();
      });
      send(socket, hello());
    }
  });
  QByteArray page(monitor_page_html());
  http.route("/", [&page] { return QHttpServerResponse("text/html; charset=utf-8", page); });
  http.route("/selftest", QHttpServerRequest::Method::Post, [this, &token](const QHttpServerRequest& request) {
    const std::string given = QUrlQuery(request.url()).queryItemValue("token").toStdString();
    if (!same_token(given, token)) return QHttpServerResponse(QHttpServerResponse::StatusCode::Forbidden);
    if (request.body().size() > kMaxSelftestBytes)
      return QHttpServerResponse(QHttpServerResponse::StatusCode::PayloadTooLarge);
    if (options_.on_selftest) options_.on_selftest(request.body().toStdString());
    return QHttpServerResponse(QHttpServerResponse::StatusCode::Ok);
  });

  const QHostAddress address(host);
  const quint16 port = address.isNull() ? 0 : http.listen(address, static_cast<quint16>(options_.address.port));
  const bool socket_listening = port != 0 && sockets.listen(address, 0);
  page.replace("@WEBSOCKET_PORT@", QByteArray::number(sockets.serverPort()));
  {
    std::lock_guard lock(state_->mutex);
    if (port == 0 || !socket_listening) {
      state_->failed = true;
      state_->error = "monitor: cannot listen on " + options_.address.host + ":" +
                      std::to_string(options_.address.port) + " (in use, or not an address of this machine)";
      state_->changed.notify_all();
      return;
    }
    port_ = port;
    socket_port_ = sockets.serverPort();
    state_->loop = &loop;
    state_->listening = true;
  }
  state_->changed.notify_all();

  QTimer pump;
  auto next_stats = std::chrono::steady_clock::now();
  QObject::connect(&pump, &QTimer::timeout, [&] {
    realtime::RecordRing& tick_ring = channel_.ticks();
    while (const double* r = tick_ring.front()) {
      lateness.add(static_cast<std::int64_t>(r[0]));
      compute.add(static_cast<std::int64_t>(r[1]));
      overruns += r[2] != 0.0 ? 1 : 0;
      ++ticks;
      tick_ring.pop();
    }
    realtime::RecordRing& sample_ring = channel_.samples();
    QJsonArray times, rows;
    const std::size_t width = sample_ring.record_width();
    while (const double* r = sample_ring.front()) {
      times.append(r[1]);
      QJsonArray row;
      for (std::size_t i = 2; i < width; ++i) row.append(r[i]);
      rows.append(row);
      sample_ring.pop();
    }
    if (!rows.isEmpty()) broadcast(QJsonObject{{"type", "samples"}, {"t", times}, {"values", rows}});
    realtime::RecordRing& applied = channel_.applied();
    while (const double* r = applied.front()) {
      const auto slot = static_cast<std::size_t>(r[0]);
      current[slot] = r[1];
      broadcast(QJsonObject{{"type", "applied"}, {"id", static_cast<int>(slot)}, {"name", text(tunable_slots[slot].label)},
                            {"value", r[1]}, {"tick", r[2]}, {"t", r[2] * options_.period}, {"serial", r[3]}});
      applied.pop();
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_stats) {
      next_stats = now + std::chrono::milliseconds(kStatsMilliseconds);
      broadcast(QJsonObject{{"type", "stats"},
                            {"ticks", static_cast<double>(ticks)},
                            {"overruns", static_cast<double>(overruns)},
                            {"lateness_us", percentiles_us(lateness)},
                            {"compute_us", percentiles_us(compute)},
                            {"samples_dropped", static_cast<double>(channel_.samples_dropped())},
                            {"ticks_dropped", static_cast<double>(channel_.ticks_dropped())}});
    }
  });
  pump.start(kPumpMilliseconds);
  loop.exec();
  pump.stop();
  {
    std::lock_guard lock(state_->mutex);
    state_->loop = nullptr;
  }
  for (QWebSocket* socket : clients) {
    QObject::disconnect(socket, nullptr, nullptr, nullptr);
    socket->close(QWebSocketProtocol::CloseCodeGoingAway, "run ended");
    delete socket;
  }
  clients.clear();
}

}  // namespace rigflow::monitor
