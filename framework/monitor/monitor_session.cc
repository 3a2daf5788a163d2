#include "framework/monitor/monitor_session.h"

#include <QHostAddress>
#include <QHttpServerRequest>
#include <QHttpServerResponse>
#include <QJsonArray>
#include <QJsonDocument>
#include <QUrlQuery>
#include <cmath>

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

void send(QWebSocket* socket, const QJsonObject& message) {
  socket->sendTextMessage(QString::fromUtf8(QJsonDocument(message).toJson(QJsonDocument::Compact)));
}

}  // namespace

MonitorSession::MonitorSession(MonitorChannel& channel, const ServerOptions& options)
    : channel_(channel), options_(options), host_(text(options.address.host)),
      sockets_("rigflow monitor", QWebSocketServer::NonSecureMode) {
  for (const auto& slot : channel_.tunables()) current_.push_back(slot.initial);
}

bool MonitorSession::listen(const QByteArray& page) {
  page_ = page;
  accept_clients();
  add_routes();
  const QHostAddress address(host_);
  port_ = address.isNull() ? 0 : http_.listen(address, static_cast<quint16>(options_.address.port));
  const bool socket_listening = port_ != 0 && sockets_.listen(address, 0);
  page_.replace("@WEBSOCKET_PORT@", QByteArray::number(sockets_.serverPort()));
  return port_ != 0 && socket_listening;
}

void MonitorSession::add_routes() {
  http_.route("/", [this] { return QHttpServerResponse("text/html; charset=utf-8", page_); });
  http_.route("/selftest", QHttpServerRequest::Method::Post, [this](const QHttpServerRequest& request) {
    const std::string given = QUrlQuery(request.url()).queryItemValue("token").toStdString();
    if (!same_token(given, options_.token)) return QHttpServerResponse(QHttpServerResponse::StatusCode::Forbidden);
    if (request.body().size() > kMaxSelftestBytes)
      return QHttpServerResponse(QHttpServerResponse::StatusCode::PayloadTooLarge);
    if (options_.on_selftest) options_.on_selftest(request.body().toStdString());
    return QHttpServerResponse(QHttpServerResponse::StatusCode::Ok);
  });
}

void MonitorSession::accept_clients() {
  QObject::connect(&sockets_, &QWebSocketServer::newConnection, [this] {
    while (sockets_.hasPendingConnections()) {
      QWebSocket* socket = sockets_.nextPendingConnection();
      if (!allowed_origin(socket->origin())) {
        socket->close(QWebSocketProtocol::CloseCodePolicyViolated, "origin not allowed");
        socket->deleteLater();
        continue;
      }
      socket->setMaxAllowedIncomingMessageSize(kMaxMessageBytes);
      clients_.push_back(socket);
      QObject::connect(socket, &QWebSocket::textMessageReceived, socket,
                       [this, socket](const QString& message) { handle(socket, message); });
      QObject::connect(socket, &QWebSocket::disconnected, socket, [this, socket] {
        std::erase(clients_, socket);
        socket->deleteLater();
      });
      send(socket, hello());
    }
  });
}

bool MonitorSession::allowed_origin(const QString& origin) const {
  // Browsers send the page's origin; a page from elsewhere may not watch or steer the rig.
  if (origin.isEmpty()) return true;  // not a browser (a test client, a script)
  const QString port = QString::number(port_);
  const bool v6 = host_.contains(':');
  return origin == "http://" + (v6 ? "[" + host_ + "]" : host_) + ":" + port ||
         origin == "http://localhost:" + port || origin == "http://127.0.0.1:" + port;
}

QJsonObject MonitorSession::hello() const {
  const std::vector<TunableSlot>& tunable_slots = channel_.tunables();
  QJsonObject message{{"type", "hello"}, {"title", text(options_.title)}, {"period", options_.period},
                      {"sample_every", channel_.sample_every()}};
  QJsonArray columns, tunables, supervisors;
  for (const auto& label : channel_.columns()) columns.append(text(label));
  for (std::size_t i = 0; i < tunable_slots.size(); ++i)
    tunables.append(QJsonObject{{"id", static_cast<int>(i)}, {"name", text(tunable_slots[i].label)},
                                {"min", tunable_slots[i].min}, {"max", tunable_slots[i].max}, {"value", current_[i]}});
  for (const auto& s : channel_.supervisors()) {
    QJsonArray modes;
    for (const auto& m : s.modes) modes.append(text(m));
    supervisors.append(QJsonObject{{"block", text(s.block)}, {"modes", modes}, {"column", s.column}});
  }
  message["columns"] = columns;
  message["tunables"] = tunables;
  message["supervisors"] = supervisors;
  return message;
}

// A change: {"type": "set", "token": T, "id": N or "name": "block.param[i]", "value": V}, or
// several at once: {"type": "set", "token": T, "changes": [{"id" or "name", "value"}, ...]}.
void MonitorSession::handle(QWebSocket* socket, const QString& raw) {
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
  if (!same_token(request["token"].toString().toStdString(), options_.token))
    return refuse("refused: a change needs the session token that rigflow rt printed at start");
  Changes changes;
  if (const QString why = check_changes(request, changes); !why.isEmpty()) return refuse(why);
  if (!channel_.request_changes(changes.slots.data(), changes.values.data(), static_cast<int>(changes.slots.size()),
                                ++serial_))
    return refuse("the loop has not yet taken the previous changes; try again");
  for (std::size_t i = 0; i < changes.slots.size(); ++i) {
    const int slot = changes.slots[i];
    QJsonObject accepted{{"type", "accepted"}, {"id", slot}, {"name", text(channel_.tunables()[slot].label)},
                         {"value", changes.values[i]}, {"serial", static_cast<double>(serial_)}};
    if (request.contains("request")) accepted["request"] = request["request"];
    send(socket, accepted);
  }
}

QString MonitorSession::check_changes(const QJsonObject& request, Changes& changes) const {
  // One change ("id"/"name" and "value" in the message), or several applied together between
  // the same two ticks ("changes": [{"id" or "name", "value"}, ...]).
  QJsonArray items;
  if (!request.contains("changes")) items.append(request);
  else if (request["changes"].isArray()) items = request["changes"].toArray();
  if (items.isEmpty()) return "'changes' must be a non-empty array of {\"id\" or \"name\", \"value\"}";
  if (items.size() > kMaxGroup) return QString("at most %1 changes in one message").arg(kMaxGroup);
  for (const QJsonValue& entry : items) {
    const QJsonObject item = entry.toObject();
    const int slot = find_slot(item);
    if (slot < 0) return "no tunable parameter with that id or name (the hello message lists them)";
    if (!item["value"].isDouble()) return "'value' must be a number";
    const double value = item["value"].toDouble();
    const TunableSlot& s = channel_.tunables()[slot];
    if (!std::isfinite(value) || value < s.min || value > s.max)
      return QString("%1 = %2 is outside its range [%3, %4]").arg(text(s.label)).arg(value).arg(s.min).arg(s.max);
    changes.slots.push_back(slot);
    changes.values.push_back(value);
  }
  return {};
}

int MonitorSession::find_slot(const QJsonObject& item) const {
  const std::vector<TunableSlot>& tunable_slots = channel_.tunables();
  int slot = -1;
  if (item["id"].isDouble()) {
    const double id = item["id"].toDouble();
    if (id == std::floor(id) && id >= 0 && id < static_cast<double>(tunable_slots.size())) slot = static_cast<int>(id);
  } else if (item["name"].isString()) {
    for (std::size_t i = 0; i < tunable_slots.size(); ++i)
      if (text(tunable_slots[i].label) == item["name"].toString()) slot = static_cast<int>(i);
  }
  return slot;
}

void MonitorSession::start_pump() {
  QObject::connect(&pump_timer_, &QTimer::timeout, [this] { pump(); });
  pump_timer_.start(kPumpMilliseconds);
}

void MonitorSession::pump() {
  drain_ticks();
  broadcast_samples();
  broadcast_applied();
  broadcast_stats_when_due();
}

void MonitorSession::drain_ticks() {
  realtime::RecordRing& tick_ring = channel_.ticks();
  while (const double* r = tick_ring.front()) {
    lateness_.add(static_cast<std::int64_t>(r[0]));
    compute_.add(static_cast<std::int64_t>(r[1]));
    overruns_ += r[2] != 0.0 ? 1 : 0;
    ++ticks_;
    tick_ring.pop();
  }
}

void MonitorSession::broadcast_samples() {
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
}

void MonitorSession::broadcast_applied() {
  realtime::RecordRing& applied = channel_.applied();
  while (const double* r = applied.front()) {
    const auto slot = static_cast<std::size_t>(r[0]);
    current_[slot] = r[1];
    broadcast(QJsonObject{{"type", "applied"}, {"id", static_cast<int>(slot)},
                          {"name", text(channel_.tunables()[slot].label)}, {"value", r[1]}, {"tick", r[2]},
                          {"t", r[2] * options_.period}, {"serial", r[3]}});
    applied.pop();
  }
}

void MonitorSession::broadcast_stats_when_due() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_stats_) return;
  next_stats_ = now + std::chrono::milliseconds(kStatsMilliseconds);
  broadcast(QJsonObject{{"type", "stats"},
                        {"ticks", static_cast<double>(ticks_)},
                        {"overruns", static_cast<double>(overruns_)},
                        {"lateness_us", percentiles_us(lateness_)},
                        {"compute_us", percentiles_us(compute_)},
                        {"samples_dropped", static_cast<double>(channel_.samples_dropped())},
                        {"ticks_dropped", static_cast<double>(channel_.ticks_dropped())}});
}

void MonitorSession::broadcast(const QJsonObject& message) {
  const QString encoded = QString::fromUtf8(QJsonDocument(message).toJson(QJsonDocument::Compact));
  for (QWebSocket* socket : clients_) socket->sendTextMessage(encoded);
}

void MonitorSession::close_clients() {
  pump_timer_.stop();
  for (QWebSocket* socket : clients_) {
    QObject::disconnect(socket, nullptr, nullptr, nullptr);
    socket->close(QWebSocketProtocol::CloseCodeGoingAway, "run ended");
    delete socket;
  }
  clients_.clear();
}
}  // namespace rigflow::monitor
