#include "framework/monitor/monitor_server.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QFile>
#include <QHostAddress>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "framework/error.h"
#include "framework/monitor/monitor_session.h"

namespace rigflow::monitor {
namespace {

QString text(const std::string& s) { return QString::fromStdString(s); }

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

namespace {

// Qt needs an application object; rigflow rt has none, a test may have its own.
std::unique_ptr<QCoreApplication> application_if_none() {
  static int argc = 1;
  static char name[] = "rigflow";
  static char* argv[] = {name, nullptr};
  if (QCoreApplication::instance()) return nullptr;
  return std::make_unique<QCoreApplication>(argc, argv);
}

// The page (framework/monitor/monitor_page.html), compiled in as a Qt resource.
QByteArray monitor_page() {
  QFile file(":/rigflow/monitor_page.html");
  if (!file.open(QIODevice::ReadOnly)) return {};
  return file.readAll();
}

}  // namespace

void MonitorServer::run() {
  const auto application = application_if_none();
  QEventLoop loop;
  const QByteArray page = monitor_page();
  // The session's objects live in this thread and are destroyed here, before the application.
  MonitorSession session(channel_, options_);
  const bool listening = !page.isEmpty() && session.listen(page);
  {
    std::lock_guard lock(state_->mutex);
    if (!listening) {
      state_->failed = true;
      state_->error = page.isEmpty() ? "monitor: the page resource :/rigflow/monitor_page.html is missing"
                                     : "monitor: cannot listen on " + options_.address.host + ":" +
                                           std::to_string(options_.address.port) +
                                           " (in use, or not an address of this machine)";
      state_->changed.notify_all();
      return;
    }
    port_ = session.port();
    socket_port_ = session.socket_port();
    state_->loop = &loop;
    state_->listening = true;
  }
  state_->changed.notify_all();
  session.start_pump();
  loop.exec();
  std::lock_guard lock(state_->mutex);
  state_->loop = nullptr;
}

}  // namespace rigflow::monitor
