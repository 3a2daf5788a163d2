// End to end in a real browser: the rig emulator and `rigflow rt diagrams/tlip_momentum.yaml
// --monitor 127.0.0.1:0` on loopback, and the monitor page opened in headless Chromium with its
// self-test (docs/monitor.md): the page's own script watches the streamed signals move, tries a
// change with a wrong token, moves the slider of the set-point controller.x0[2] (theta2) from
// -20 deg to -19 deg, and posts what it saw. The test checks the page's observations, and
// checks them against rigflow rt's own CSV log of every tick.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <string>
#include <thread>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr double kBefore = -0.3490658503988659;  // -20 deg, the trim of the diagram
constexpr double kTarget = -0.3316125578789226;  // -19 deg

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

// Mean of `column` over log rows with t in [from, to].
double log_mean(const Csv& log, const std::string& column, double from, double to) {
  const int c = log.column(column), t = log.column("t");
  double sum = 0;
  int n = 0;
  for (const auto& row : log.rows)
    if (row[t] >= from && row[t] <= to) sum += row[c], ++n;
  return n ? sum / n : NAN;
}

TEST_F(RigLoopback, BrowserSeesSignalsMoveChangesASetPointAndThePlantResponds) {
  if (access(kChromium, X_OK) != 0) GTEST_SKIP() << kChromium << " is not installed (scripts/install-deps.sh)";
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t emulator = spawn_rigflow({"rig-emulator", "--rig", rig, "--plant", source_path("diagrams/rigs/tlip_plant.yaml"),
                                        "--duration", "17"},
                                       path("emulator.out"));
  const pid_t rt = spawn_rigflow({"rt", source_path("diagrams/tlip_momentum.yaml"), "--rig", rig, "--duration", "15",
                                  "--log", path("rt.csv"), "--monitor", "127.0.0.1:0"},
                                 path("rt.out"));
  std::string url;
  const bool armed = eventually(
      [&] {
        std::smatch match;
        const std::string err = slurp(path("rt.out.err"));
        if (std::regex_search(err, match, std::regex("rt: monitor on (http://127\\.0\\.0\\.1:[0-9]+/\\?token=[0-9a-f]{32})")))
          url = match[1].str();
        return !url.empty() && err.find("rt: armed") != std::string::npos;
      },
      10);
  if (!armed) {
    kill(rt, SIGTERM);
    kill(emulator, SIGTERM);
    wait_exit(rt);
    wait_exit(emulator);
    FAIL() << "rigflow rt did not start its monitor and arm:\n" << slurp(path("rt.out.err"));
  }
  // The page's self-test: parameter, target and the signal to watch (brackets URL-encoded).
  const std::string page = url + "&selftest=controller.x0%5B2%5D&to=" + std::to_string(kTarget) +
                           "&watch=plant.x%5B2%5D";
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
        const std::string err = slurp(path("rt.out.err"));
        const auto at = err.find("monitor: selftest: ");
        if (at != std::string::npos) {
          const auto end = err.find('\n', at);
          if (end != std::string::npos) report = err.substr(at + 19, end - at - 19);
        }
        if (!browser_ended && waitpid(browser, &browser_status, WNOHANG) == browser) browser_ended = true;
        return !report.empty() || browser_ended;
      },
      25);
  if (!browser_ended) {
    kill(-browser, SIGTERM);
    waitpid(browser, &browser_status, 0);
  }
  const int rt_exit = wait_exit(rt);
  wait_exit(emulator);
  if (report.empty() && browser_ended)
    GTEST_SKIP() << "Chromium could not start (it exited before the page reported):\n" << slurp(path("chromium.err"));
  ASSERT_FALSE(report.empty()) << "the page posted no self-test report\nrt:\n"
                               << slurp(path("rt.out.err")) << "\nchromium:\n" << slurp(path("chromium.err"));
  ASSERT_EQ(rt_exit, 0) << slurp(path("rt.out.err"));
  std::cout << "page report: " << report << "\n";
  EXPECT_EQ(text_field(report, "error"), "") << report;
  // Seen in the browser: the signals move, at >= 50 samples a second, and are drawn.
  EXPECT_GE(field(report, "samples_per_second"), 50.0) << report;
  EXPECT_GT(field(report, "distinct_values"), 20) << report;
  EXPECT_GT(field(report, "time_span"), 1.0) << report;
  EXPECT_GT(field(report, "ink_pixels"), 100) << report;
  EXPECT_NE(text_field(report, "lateness_p99_shown"), "") << report;
  // A change with a wrong token is refused with a message.
  EXPECT_EQ(text_field(report, "wrong_token_reply"), "error") << report;
  EXPECT_NE(text_field(report, "wrong_token_message").find("token"), std::string::npos) << report;
  // The slider's change is applied (to within the slider's step) ...
  const double applied_t = field(report, "applied_t"), after_t = field(report, "after_t");
  ASSERT_GT(field(report, "applied_tick"), 0) << report;
  EXPECT_NEAR(field(report, "applied_value"), kTarget, 0.002) << report;
  // ... and the pendulum follows: theta2 leaves -20 deg towards -19 deg.
  const double before = field(report, "before"), after = field(report, "after");
  EXPECT_NEAR(before, kBefore, 0.03) << report;
  EXPECT_GT(after - before, 0.5 * (kTarget - kBefore)) << report;
  // What the page saw is what the loop logged.
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_FALSE(log.rows.empty());
  EXPECT_NEAR(log_mean(log, "plant.x[2]", applied_t - 0.5, applied_t), before, 0.005) << report;
  EXPECT_NEAR(log_mean(log, "plant.x[2]", after_t - 0.5, after_t), after, 0.005) << report;
}

}  // namespace
}  // namespace rigflow::testing
