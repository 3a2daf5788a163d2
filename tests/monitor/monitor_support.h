// What the monitor tests share: a Qt application for the test's own WebSocket client, waiting
// on Qt events with a time limit, and a client that collects every JSON message it receives.
#pragma once

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QJsonDocument>
#include <QJsonObject>
#include <QWebSocket>
#include <functional>
#include <string>
#include <vector>

namespace rigflow::testing {

// One application for the whole test binary (the monitor's thread then uses it too).
inline void ensure_qt_application() {
  static int argc = 1;
  static char name[] = "monitor_test";
  static char* argv[] = {name, nullptr};
  if (!QCoreApplication::instance()) new QCoreApplication(argc, argv);  // lives until exit
}

// Processes this thread's Qt events until `done` or `milliseconds` pass. True if done.
inline bool wait_until(const std::function<bool()>& done, int milliseconds) {
  QElapsedTimer timer;
  timer.start();
  while (!done()) {
    if (timer.elapsed() > milliseconds) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

class JsonClient {
 public:
  explicit JsonClient(int port, const QString& origin = {}) {
    QObject::connect(&socket_, &QWebSocket::textMessageReceived, [this](const QString& text) {
      messages.push_back(QJsonDocument::fromJson(text.toUtf8()).object());
    });
    QObject::connect(&socket_, &QWebSocket::disconnected, [this] { closed = true; });
    QNetworkRequest request(QUrl(QString("ws://127.0.0.1:%1/").arg(port)));
    if (!origin.isEmpty()) request.setRawHeader("Origin", origin.toUtf8());
    socket_.open(request);
  }
  void send(const QJsonObject& message) {
    socket_.sendTextMessage(QString::fromUtf8(QJsonDocument(message).toJson(QJsonDocument::Compact)));
  }
  // The first message of `type` (with `request` if given) received so far, or an empty object.
  QJsonObject find(const QString& type, const QString& request = {}) const {
    for (const auto& m : messages)
      if (m["type"].toString() == type && (request.isEmpty() || m["request"].toString() == request)) return m;
    return {};
  }
  bool has(const QString& type, const QString& request = {}) const { return !find(type, request).isEmpty(); }
  // Waits for a reply to `request` (accepted or error).
  QJsonObject reply(const QString& request, int milliseconds = 3000) {
    QJsonObject found;
    wait_until(
        [&] {
          for (const auto& m : messages)
            if (m["request"].toString() == request) found = m;
          return !found.isEmpty();
        },
        milliseconds);
    return found;
  }

  std::vector<QJsonObject> messages;
  bool closed = false;

 private:
  QWebSocket socket_;
};

}  // namespace rigflow::testing
