// End to end in a real browser: the rig emulator and `rigflow rt diagrams/tlip_momentum.yaml
// --monitor 127.0.0.1:0` on loopback, and the monitor page opened in headless Chromium with its
// self-test (docs/monitor.md): the page's own script watches the streamed signals move, tries a
// change with a wrong token, moves the LQR's operating point from the trim at theta2 = -20 deg
// to the trim at theta2 = -19 deg (x0 and u0 in one message, applied between the same two
// ticks), lets the pendulum settle, scales the gain K by 1.2, draws the axes of a plot spanning
// thousands, and posts what it saw. The new trim is computed here by `rigflow trim`, not by the
// page or the loop. The test checks the page's observations, and checks them against rigflow
// rt's own CSV log of every tick.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr double kDegree = 3.14159265358979323846 / 180;
constexpr double kGainFactor = 1.2;

// Waits until `predicate` holds, polling every 100 ms; false after `seconds`.
template <class Predicate>
bool eventually(Predicate predicate, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

// A number from the page's flat JSON report; NaN if absent.
double field(const std::string& json, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(json, match, std::regex("\"" + name + "\":(-?[0-9.eE+-]+)"))) return NAN;
  return std::strtod(match[1].str().c_str(), nullptr);
}
std::string text_field(const std::string& json, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(json, match, std::regex("\"" + name + "\":\"([^\"]*)\""))) return "";
  return match[1].str();
}

// The plant's equilibrium with theta2 fixed at `degrees`, from `rigflow trim --json`:
// {theta1, theta2, V, centre-of-mass angle}.
struct Trim {
  double theta1 = NAN, theta2 = NAN, voltage = NAN, mass_angle = NAN;
};
std::vector<double> json_array(const std::string& json, const std::string& name) {
  std::smatch match;
  std::vector<double> out;
  if (!std::regex_search(json, match, std::regex("\"" + name + "\": *\\[([^\\]]*)\\]"))) return out;
  std::stringstream items(match[1].str());
  for (std::string item; std::getline(items, item, ',');) out.push_back(std::strtod(item.c_str(), nullptr));
  return out;
}

// The page's "value=label value=label ..." list of the labels it drew on an axis.
std::vector<std::pair<double, std::string>> axis_labels(const std::string& list) {
  std::vector<std::pair<double, std::string>> labels;
  std::stringstream items(list);
  for (std::string item; items >> item;) {
    const auto equals = item.find('=');
    if (equals == std::string::npos) return {};
    labels.push_back({std::strtod(item.substr(0, equals).c_str(), nullptr), item.substr(equals + 1)});
  }
  return labels;
}

// Every label reads back as the value at its tick, to the four significant digits shown.
void expect_labels_read_as_their_values(const std::string& list, double smallest_largest) {
  const auto labels = axis_labels(list);
  ASSERT_GE(labels.size(), 2u) << "'" << list << "'";
  EXPECT_GE(labels.back().first, smallest_largest) << list;
  for (const auto& [value, label] : labels) {
    char* end = nullptr;
    const double shown = std::strtod(label.c_str(), &end);
    EXPECT_TRUE(end != label.c_str() && *end == '\0') << "label '" << label << "' is not a number";
    EXPECT_NEAR(shown, value, 5e-4 * std::abs(value)) << "the tick at " << value << " is labelled '" << label << "'";
  }
}

// Mean of `column` over log rows with t in [from, to].
double log_mean(const Csv& log, const std::string& column, double from, double to) {
  const int c = log.column(column), t = log.column("t");
  double sum = 0;
  int n = 0;
  for (const auto& row : log.rows)
    if (row[t] >= from && row[t] <= to) sum += row[c], ++n;
  return n ? sum / n : NAN;
}

TEST_F(RigLoopback, BrowserMovesTheOperatingPointAndThePendulumSettlesThere) {
  if (access(kChromium, X_OK) != 0) GTEST_SKIP() << kChromium << " is not installed (scripts/install-deps.sh)";
  const auto trim = [&](int degrees) {
    const std::string out = path("trim" + std::to_string(degrees) + ".json");
    const int status = wait_exit(spawn_rigflow({"trim", source_path("diagrams/tlip_momentum.yaml"), "--block", "plant",
                                                "--fix", "theta2=" + std::to_string(degrees) + " deg", "--json"},
                                               out));
    EXPECT_EQ(status, 0) << file_text(out + ".err");
    const std::string json = file_text(out);
    const auto x = json_array(json, "x"), u = json_array(json, "u"), y = json_array(json, "y");
    Trim t;
    if (x.size() == 4 && u.size() == 1 && y.size() >= 5) t = {x[0], x[2], u[0], y[4]};
    return t;
  };
  const Trim from = trim(-20), to = trim(-19);
  ASSERT_TRUE(std::isfinite(from.theta1) && std::isfinite(to.theta1)) << file_text(path("trim-19.json"));
  // An independent check of the trims: balanced, the centre of mass is above the edge.
  EXPECT_NEAR(from.mass_angle, 0, 1e-9);
  EXPECT_NEAR(to.mass_angle, 0, 1e-9);
  EXPECT_NEAR(to.theta2, -19 * kDegree, 1e-12);
  std::cout << "trim at theta2 = -19 deg: theta1 = " << to.theta1 << " rad, V0 = " << to.voltage
            << " V (at -20 deg: " << from.theta1 << " rad, " << from.voltage << " V)" << std::endl;  // flushed: forks follow
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  // rt first, then the emulator (so rt's start-up does not eat into the run), both long enough
  // for Chromium's start and the page's script on a loaded machine; rt is stopped with SIGTERM
  // once the page has reported, and the emulator after it.
  const pid_t rt = start_pendulum_rt_first(rig, 120, {"--monitor", "127.0.0.1:0"});
  const pid_t emulator = start_pendulum_emulator(rig, 130);
  std::string url;
  const bool armed = eventually(
      [&] {
        std::smatch match;
        const std::string err = file_text(path("rt.out.err"));
        if (std::regex_search(err, match, std::regex("rt: monitor on (http://127\\.0\\.0\\.1:[0-9]+/\\?token=[0-9a-f]{32})")))
          url = match[1].str();
        return !url.empty() && err.find("rt: armed") != std::string::npos;
      },
      30);
  if (!armed) {
    kill(rt, SIGTERM);
    kill(emulator, SIGTERM);
    wait_exit(rt);
    wait_exit(emulator);
    FAIL() << "rigflow rt did not start its monitor and arm:\n" << file_text(path("rt.out.err"));
  }
  // The page's self-test: the new operating point (one message), the signals to watch
  // (theta2 first), the gain to scale afterwards; brackets URL-encoded.
  const auto number = [](double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  const std::string page = url + "&selftest=1&set=controller.x0%5B0%5D:" + number(to.theta1) +
                           ",controller.x0%5B2%5D:" + number(to.theta2) + ",controller.u0:" + number(to.voltage) +
                           "&watch=plant.x%5B2%5D,plant.x%5B0%5D&scale=controller.K&by=" + number(kGainFactor) +
                           "&settle=3";
  const pid_t browser = fork();
  if (browser == 0) {
    setpgid(0, 0);  // its own group: the test ends the browser and its helpers together
    if (!freopen(path("chromium.out").c_str(), "w", stdout) || !freopen(path("chromium.err").c_str(), "w", stderr))
      _exit(126);
    const std::string profile = "--user-data-dir=" + path("profile");
    execl(kChromium, kChromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
          "--disable-extensions", "--disable-background-networking", profile.c_str(), page.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string report;
  int browser_status = 0;
  bool browser_ended = false;
  eventually(
      [&] {
        const std::string err = file_text(path("rt.out.err"));
        const auto at = err.find("monitor: selftest: ");
        if (at != std::string::npos) {
          const auto end = err.find('\n', at);
          if (end != std::string::npos) report = err.substr(at + 19, end - at - 19);
        }
        if (!browser_ended && waitpid(browser, &browser_status, WNOHANG) == browser) browser_ended = true;
        return !report.empty() || browser_ended;
      },
      90);
  if (!browser_ended) {
    kill(-browser, SIGTERM);
    waitpid(browser, &browser_status, 0);
  }
  kill(rt, SIGTERM);  // rt disarms, flushes its log and exits 0
  const int rt_exit = wait_exit(rt);
  kill(emulator, SIGTERM);
  wait_exit(emulator);
  if (report.empty() && browser_ended)
    GTEST_SKIP() << "Chromium could not start (it exited before the page reported):\n" << file_text(path("chromium.err"));
  ASSERT_FALSE(report.empty()) << "the page posted no self-test report\nrt:\n"
                               << file_text(path("rt.out.err")) << "\nchromium:\n" << file_text(path("chromium.err"));
  ASSERT_EQ(rt_exit, 0) << file_text(path("rt.out.err"));
  std::cout << "page report: " << report << "\n";
  EXPECT_EQ(text_field(report, "error"), "") << report;
  // Seen in the browser: the signals move, at >= 50 samples a second, and are drawn.
  EXPECT_GE(field(report, "samples_per_second"), 50.0) << report;
  EXPECT_GT(field(report, "distinct_values"), 20) << report;
  EXPECT_GT(field(report, "time_span"), 1.0) << report;
  EXPECT_GT(field(report, "ink_pixels"), 100) << report;
  EXPECT_NE(text_field(report, "lateness_p99_shown"), "") << report;
  // The axes of a plot spanning thousands: values 1000 to 4000, times 3590 to 3600 s.
  expect_labels_read_as_their_values(text_field(report, "thousands_y_labels"), 1000);
  expect_labels_read_as_their_values(text_field(report, "thousands_x_labels"), 3590);
  // A change with a wrong token is refused with a message.
  EXPECT_EQ(text_field(report, "wrong_token_reply"), "error") << report;
  EXPECT_NE(text_field(report, "wrong_token_message").find("token"), std::string::npos) << report;
  // The three values of the new operating point are applied together, at one tick ...
  ASSERT_GT(field(report, "applied_tick"), 0) << report;
  EXPECT_EQ(field(report, "applied_count"), 3) << report;
  EXPECT_EQ(field(report, "applied_distinct_ticks"), 1) << report;
  // ... before it the pendulum balances at the old trim, 3 s after it at the new one: theta2's
  // mean over the last 0.5 s within 0.2 deg of -19 deg, still (spread under 0.5 deg), and
  // theta1 at its new trim (within a third of the 0.39 deg it moves).
  const double settle_tolerance = 0.2 * kDegree, spread_limit = 0.5 * kDegree;
  const double theta1_tolerance = std::abs(to.theta1 - from.theta1) / 3;
  EXPECT_NEAR(field(report, "before_mean_0"), from.theta2, settle_tolerance) << report;
  EXPECT_NEAR(field(report, "before_mean_1"), from.theta1, theta1_tolerance) << report;
  EXPECT_NEAR(field(report, "after_mean_0"), to.theta2, settle_tolerance) << report;
  EXPECT_LT(field(report, "after_spread_0"), spread_limit) << report;
  EXPECT_NEAR(field(report, "after_mean_1"), to.theta1, theta1_tolerance) << report;
  // K scaled by 1.2 (all four elements at one tick): the loop stays balanced at the new trim.
  EXPECT_EQ(field(report, "scale_applied_count"), 4) << report;
  EXPECT_EQ(field(report, "scale_applied_distinct_ticks"), 1) << report;
  EXPECT_GT(field(report, "scale_applied_tick"), field(report, "applied_tick")) << report;
  EXPECT_NEAR(field(report, "scaled_mean_0"), to.theta2, settle_tolerance) << report;
  EXPECT_LT(field(report, "scaled_spread_0"), spread_limit) << report;
  EXPECT_NEAR(field(report, "scaled_mean_1"), to.theta1, theta1_tolerance) << report;
  // What the page saw is what the loop logged (every tick, not every 10th).
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_FALSE(log.rows.empty());
  const auto logged = [&](const char* column, const char* at) {
    const double t = field(report, at);
    return log_mean(log, column, t - 0.5, t);
  };
  const double logged_before = logged("plant.x[2]", "before_t");
  const double logged_after = logged("plant.x[2]", "after_t"), logged_scaled = logged("plant.x[2]", "scaled_t");
  std::cout << "theta2 logged by rt, mean of the last 0.5 s: before " << logged_before / kDegree << " deg, settled "
            << logged_after / kDegree << " deg, with K x1.2 " << logged_scaled / kDegree << " deg; theta1 settled "
            << logged("plant.x[0]", "after_t") << " rad (trim " << to.theta1 << ")\n";
  EXPECT_NEAR(logged_before, field(report, "before_mean_0"), 0.1 * kDegree) << report;
  EXPECT_NEAR(logged_after, field(report, "after_mean_0"), 0.1 * kDegree) << report;
  EXPECT_NEAR(logged_scaled, field(report, "scaled_mean_0"), 0.1 * kDegree) << report;
  EXPECT_NEAR(logged_after, to.theta2, settle_tolerance);
  EXPECT_NEAR(logged("plant.x[0]", "after_t"), to.theta1, theta1_tolerance);
}

}  // namespace
}  // namespace rigflow::testing
