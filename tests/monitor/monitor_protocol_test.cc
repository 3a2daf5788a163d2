// The live monitor's WebSocket protocol against a real run of tests/monitor/servo.yaml in real
// time (no hardware): changes need the session token and stay within range, an accepted
// change is applied between two ticks (every logged tick shows either the old or the new
// value, never a mixture), samples arrive at >= 50 Hz and equal the logged signals, and the
// loop thread allocates nothing and takes no mutex with the monitor attached.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>
#include <vector>

// rigflow's headers first: Qt's `signals` keyword macro would break Frame::signals.
#include "framework/monitor/monitor_channel.h"
#include "framework/monitor/monitor_server.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"
// Qt after.
#include <QJsonArray>

#include "tests/monitor/monitor_support.h"

// --- counting heap allocations and mutex locks on the loop thread only ---
#define MONITOR_COUNTING (!RIGFLOW_UNDER_ASAN)

namespace {
thread_local bool watched = false;
std::atomic<long> mallocs_on_loop{0};
std::atomic<long> mutex_locks_on_loop{0};
}  // namespace

#if MONITOR_COUNTING
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* memory, std::size_t size);
// operator new and Eigen both end here.
void* malloc(std::size_t size) {
  if (watched) mallocs_on_loop.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (watched) mallocs_on_loop.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* memory, std::size_t size) {
  if (watched) mallocs_on_loop.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(memory, size);
}
int pthread_mutex_lock(pthread_mutex_t* mutex) {
  using Function = int (*)(pthread_mutex_t*);
  static Function real = reinterpret_cast<Function>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  if (watched) mutex_locks_on_loop.fetch_add(1, std::memory_order_relaxed);
  return real(mutex);
}
}
#endif

namespace rigflow::testing {
namespace {

// Every logged tick, kept for the checks after the run (the writer thread calls record()).
class TickLog : public realtime::LogConsumer {
 public:
  void begin(const std::vector<std::string>& columns) override { columns_ = columns; }
  void record(const double* values) override { rows.emplace_back(values, values + columns_.size()); }
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i] == name) return static_cast<int>(i);
    return -1;
  }
  std::vector<std::vector<double>> rows;

 private:
  std::vector<std::string> columns_;
};

constexpr double kPeriod = 1e-3;

class MonitorRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ensure_qt_application();
    compiled_ = compile_file(source_path("tests/monitor/servo.yaml"));
    monitor::ChannelOptions channel_options;
    channel_options.sample_every = 10;  // 100 samples per second at 1 kHz
    channel_ = std::make_unique<monitor::MonitorChannel>(*compiled_, channel_options);
    monitor::ServerOptions server_options;
    server_options.title = "servo";
    server_options.period = kPeriod;
    server_ = std::make_unique<monitor::MonitorServer>(*channel_, server_options);
    realtime::RealtimeOptions options;
    options.period = kPeriod;
    options.duration = 3.0;
    options.realtime_priority = false;
    options.preflight_ticks = 20;
    options.max_consecutive_overruns = 1000000;  // a loaded test machine must not end the run
    options.observer = channel_.get();
    executor_ = std::make_unique<realtime::RealtimeExecutor>(*compiled_, options, nullptr, &log_);
    channel_->attach(executor_->observed_workspace());
    server_->start();
  }
  void TearDown() override {
    if (executor_) {
      executor_->request_stop();
      executor_->wait();
    }
    server_->stop();
  }
  void start_loop() {
    realtime::LoopHooks hooks;
    hooks.loop_begin = [] { watched = true; };
    hooks.loop_end = [] { watched = false; };
    executor_->start(hooks);
  }
  QJsonObject set(JsonClient& client, const QString& request, const QString& name, double value,
                  const QString& token) {
    QJsonObject message{{"type", "set"}, {"name", name}, {"value", value}, {"request", request}};
    if (!token.isNull()) message["token"] = token;
    client.send(message);
    return client.reply(request);
  }
  QString token() const { return QString::fromStdString(server_->token()); }

  std::unique_ptr<CompiledDiagram> compiled_;
  std::unique_ptr<monitor::MonitorChannel> channel_;
  std::unique_ptr<monitor::MonitorServer> server_;
  TickLog log_;
  std::unique_ptr<realtime::RealtimeExecutor> executor_;
};

TEST_F(MonitorRun, HelloDescribesSignalsAndTunables) {
  JsonClient client(server_->socket_port());
  ASSERT_TRUE(wait_until([&] { return client.has("hello"); }, 3000));
  const QJsonObject hello = client.find("hello");
  const QJsonArray columns = hello["columns"].toArray();
  ASSERT_EQ(columns.size(), 4);
  EXPECT_EQ(columns[0].toString(), "y.out");
  EXPECT_EQ(columns[3].toString(), "k.out");
  const QJsonArray tunables = hello["tunables"].toArray();
  ASSERT_EQ(tunables.size(), 2);
  EXPECT_EQ(tunables[0].toObject()["name"].toString(), "setpoint.value");
  // No range written: [min(0, 2v), max(0, 2v)] for v = 1.
  EXPECT_EQ(tunables[0].toObject()["min"].toDouble(), 0.0);
  EXPECT_EQ(tunables[0].toObject()["max"].toDouble(), 2.0);
  EXPECT_EQ(tunables[1].toObject()["name"].toString(), "k.k");
  EXPECT_EQ(tunables[1].toObject()["max"].toDouble(), 50.0);
  EXPECT_EQ(tunables[1].toObject()["value"].toDouble(), 5.0);
  EXPECT_EQ(hello["sample_every"].toInt(), 10);
}

TEST_F(MonitorRun, ChangesWithoutTheTokenAreRefusedAndAcceptedOnesApplyBetweenTicks) {
  JsonClient client(server_->socket_port());
  ASSERT_TRUE(wait_until([&] { return client.has("hello"); }, 3000));
  start_loop();
  ASSERT_TRUE(wait_until([&] { return client.has("samples"); }, 3000));
  // Refused, each with a message saying why; none reaches the loop.
  const QJsonObject missing = set(client, "no-token", "k.k", 20, QString());
  EXPECT_EQ(missing["type"].toString(), "error");
  EXPECT_TRUE(missing["message"].toString().contains("token")) << missing["message"].toString().toStdString();
  const QJsonObject wrong = set(client, "wrong-token", "k.k", 20, "0123456789abcdef0123456789abcdef");
  EXPECT_EQ(wrong["type"].toString(), "error");
  EXPECT_TRUE(wrong["message"].toString().contains("token"));
  const QJsonObject outside = set(client, "outside", "k.k", 60, token());
  EXPECT_EQ(outside["type"].toString(), "error");
  EXPECT_TRUE(outside["message"].toString().contains("outside")) << outside["message"].toString().toStdString();
  const QJsonObject unknown = set(client, "unknown", "k.gain", 1, token());
  EXPECT_EQ(unknown["type"].toString(), "error");
  client.send(QJsonObject{{"type", "set"}, {"name", "k.k"}, {"value", "20"}, {"token", token()}, {"request", "text"}});
  EXPECT_EQ(client.reply("text")["type"].toString(), "error");
  EXPECT_FALSE(client.has("applied"));
  wait_until([] { return false; }, 300);  // some ticks with the old values first
  // Accepted: the gain and the set-point, each applied from a tick the loop reports.
  EXPECT_EQ(set(client, "gain", "k.k", 20, token())["type"].toString(), "accepted");
  EXPECT_EQ(set(client, "setpoint", "setpoint.value", 1.5, token())["type"].toString(), "accepted");
  ASSERT_TRUE(wait_until(
      [&] {
        int applied = 0;
        for (const auto& m : client.messages) applied += m["type"].toString() == "applied";
        return applied == 2;
      },
      3000));
  double gain_tick = -1, setpoint_tick = -1;
  for (const auto& m : client.messages) {
    if (m["type"].toString() != "applied") continue;
    (m["name"].toString() == "k.k" ? gain_tick : setpoint_tick) = m["tick"].toDouble();
  }
  ASSERT_EQ(executor_->wait(), realtime::StopReason::kDuration);
  const int tick = log_.column("tick"), error = log_.column("error.out[0]"), out = log_.column("k.out[0]"),
            setpoint = log_.column("setpoint.out[0]");
  ASSERT_TRUE(tick >= 0 && error >= 0 && out >= 0 && setpoint >= 0);
  ASSERT_GT(gain_tick, 0);
  ASSERT_GT(setpoint_tick, 0);
  int before = 0, after = 0;
  for (const auto& row : log_.rows) {
    ASSERT_NE(row[error], 0.0);
    // Within one tick k.out = k * error exactly, with one k: the old one or the new one.
    if (row[tick] < gain_tick) {
      ++before;
      ASSERT_EQ(row[out], 5.0 * row[error]) << "tick " << row[tick];
    } else {
      ++after;
      ASSERT_EQ(row[out], 20.0 * row[error]) << "tick " << row[tick];
    }
    ASSERT_EQ(row[setpoint], row[tick] < setpoint_tick ? 1.0 : 1.5) << "tick " << row[tick];
  }
  EXPECT_GT(before, 100);
  EXPECT_GT(after, 1000);
}

TEST_F(MonitorRun, ChangesSentTogetherApplyAtOneTickOrNotAtAll) {
  JsonClient client(server_->socket_port());
  ASSERT_TRUE(wait_until([&] { return client.has("hello"); }, 3000));
  start_loop();
  ASSERT_TRUE(wait_until([&] { return client.has("samples"); }, 3000));
  const auto send_group = [&](const QString& request, double gain, double setpoint) {
    client.send(QJsonObject{{"type", "set"}, {"token", token()}, {"request", request},
                            {"changes", QJsonArray{QJsonObject{{"name", "k.k"}, {"value", gain}},
                                                   QJsonObject{{"name", "setpoint.value"}, {"value", setpoint}}}}});
    return client.reply(request);
  };
  // One element out of its range: the whole message is refused, nothing reaches the loop.
  const QJsonObject refused = send_group("partly-outside", 20, 3.0);
  EXPECT_EQ(refused["type"].toString(), "error");
  EXPECT_TRUE(refused["message"].toString().contains("outside")) << refused["message"].toString().toStdString();
  client.send(QJsonObject{{"type", "set"}, {"token", token()}, {"request", "empty"}, {"changes", QJsonArray{}}});
  EXPECT_EQ(client.reply("empty")["type"].toString(), "error");
  wait_until([] { return false; }, 300);  // some ticks with the old values first
  EXPECT_FALSE(client.has("applied"));
  EXPECT_EQ(send_group("together", 20, 1.5)["type"].toString(), "accepted");
  ASSERT_TRUE(wait_until(
      [&] {
        int applied = 0;
        for (const auto& m : client.messages) applied += m["type"].toString() == "applied";
        return applied == 2;
      },
      3000));
  std::vector<double> ticks;
  for (const auto& m : client.messages)
    if (m["type"].toString() == "applied") ticks.push_back(m["tick"].toDouble());
  ASSERT_EQ(ticks.size(), 2u);
  EXPECT_EQ(ticks[0], ticks[1]);
  ASSERT_EQ(executor_->wait(), realtime::StopReason::kDuration);
  const int tick = log_.column("tick"), error = log_.column("error.out[0]"), out = log_.column("k.out[0]"),
            setpoint = log_.column("setpoint.out[0]");
  ASSERT_TRUE(tick >= 0 && error >= 0 && out >= 0 && setpoint >= 0);
  int before = 0, after = 0;
  for (const auto& row : log_.rows) {
    // Each logged tick computed with the old pair (5, 1) or the new pair (20, 1.5), never a mixture.
    const bool old_values = row[tick] < ticks[0];
    (old_values ? before : after) += 1;
    ASSERT_EQ(row[out], (old_values ? 5.0 : 20.0) * row[error]) << "tick " << row[tick];
    ASSERT_EQ(row[setpoint], old_values ? 1.0 : 1.5) << "tick " << row[tick];
  }
  EXPECT_GT(before, 100);
  EXPECT_GT(after, 1000);
}

TEST_F(MonitorRun, StreamsAtLeastFiftySamplesASecondEqualToTheLog) {
  JsonClient client(server_->socket_port());
  ASSERT_TRUE(wait_until([&] { return client.has("hello"); }, 3000));
  start_loop();
  ASSERT_TRUE(wait_until([&] { return client.has("samples"); }, 3000));
  const std::size_t first_message = client.messages.size();
  const auto begin = std::chrono::steady_clock::now();
  wait_until([] { return false; }, 2000);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::vector<std::pair<double, double>> streamed;  // (t, y.out)
  for (std::size_t i = first_message; i < client.messages.size(); ++i) {
    const QJsonObject& m = client.messages[i];
    if (m["type"].toString() != "samples") continue;
    const QJsonArray t = m["t"].toArray(), rows = m["values"].toArray();
    for (qsizetype k = 0; k < t.size(); ++k) streamed.push_back({t[k].toDouble(), rows[k].toArray()[0].toDouble()});
  }
  const double rate = static_cast<double>(streamed.size()) / seconds;
  std::cout << "monitor: " << streamed.size() << " samples in " << seconds << " s = " << rate << " per second\n";
  EXPECT_GE(rate, 50.0);
  EXPECT_TRUE(client.has("stats"));
  EXPECT_GT(client.find("stats")["lateness_us"].toObject()["max"].toDouble(), 0.0);
  ASSERT_EQ(executor_->wait(), realtime::StopReason::kDuration);
  // Each streamed sample is the logged value at its tick: one per 10-tick window (the first
  // computed tick in it, if an overrun skipped the 10th), none lost.
  const int t_column = log_.column("t"), y = log_.column("y.out[0]"), tick = log_.column("tick");
  ASSERT_TRUE(y >= 0 && tick >= 0);
  std::map<long, double> logged;
  for (const auto& row : log_.rows) logged[std::lround(row[tick])] = row[y];
  ASSERT_GT(streamed.size(), 10u);
  for (std::size_t k = 0; k < streamed.size(); ++k) {
    const long at = std::lround(streamed[k].first / kPeriod);
    if (k > 0) {
      EXPECT_GT(at / 10, std::lround(streamed[k - 1].first / kPeriod) / 10) << at;
    }
    ASSERT_TRUE(logged.count(at)) << at;
    EXPECT_EQ(streamed[k].second, logged[at]);
  }
  (void)t_column;
}

TEST_F(MonitorRun, APageFromAnotherOriginIsTurnedAway) {
  JsonClient elsewhere(server_->socket_port(), "http://example.com");
  EXPECT_TRUE(wait_until([&] { return elsewhere.closed; }, 3000));
  EXPECT_FALSE(elsewhere.has("hello"));
  JsonClient own(server_->socket_port(), QString("http://127.0.0.1:%1").arg(server_->port()));
  EXPECT_TRUE(wait_until([&] { return own.has("hello"); }, 3000));
}

TEST_F(MonitorRun, TheLoopAllocatesNothingAndTakesNoMutexWithTheMonitorAttached) {
  if (!MONITOR_COUNTING) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  // The counters work: an allocation and a lock on a watched thread are seen.
  std::thread([] {
    watched = true;
    void* p = std::malloc(16);
    std::free(p);
    pthread_mutex_t m = PTHREAD_MUTEX_INITIALIZER;
    pthread_mutex_lock(&m);
    pthread_mutex_unlock(&m);
    watched = false;
  }).join();
  ASSERT_EQ(mallocs_on_loop.exchange(0), MONITOR_COUNTING ? 1 : 0);
  ASSERT_EQ(mutex_locks_on_loop.exchange(0), 1);
  JsonClient client(server_->socket_port());
  ASSERT_TRUE(wait_until([&] { return client.has("hello"); }, 3000));
  start_loop();
  // Streaming, statistics and a stream of parameter changes, all while the loop runs.
  for (int i = 0; i < 20; ++i) {
    set(client, "gain" + QString::number(i), "k.k", 1.0 + i, token());
    wait_until([] { return false; }, 50);
  }
  ASSERT_EQ(executor_->wait(), realtime::StopReason::kDuration);
  int applied = 0;
  for (const auto& m : client.messages) applied += m["type"].toString() == "applied";
  EXPECT_EQ(applied, 20);
  EXPECT_TRUE(client.has("samples"));
  EXPECT_EQ(mallocs_on_loop.load(), 0);
  EXPECT_EQ(mutex_locks_on_loop.load(), 0);
}

TEST(MonitorAddress, LoopbackUnlessAnAddressIsGiven) {
  EXPECT_EQ(monitor::parse_monitor_address("8080").host, "127.0.0.1");
  EXPECT_EQ(monitor::parse_monitor_address("8080").port, 8080);
  EXPECT_EQ(monitor::parse_monitor_address("0.0.0.0:9000").host, "0.0.0.0");
  EXPECT_EQ(monitor::parse_monitor_address("[::1]:9000").host, "::1");
  for (const char* bad : {"", "abc", "70000", "-1", "host.example:80", ":80", "80x"})
    EXPECT_THROW(monitor::parse_monitor_address(bad), UserError) << bad;
}

TEST(SessionToken, IsRandomHex) {
  const std::string a = monitor::make_session_token(), b = monitor::make_session_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace rigflow::testing
