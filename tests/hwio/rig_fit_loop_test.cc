// Issue 17, part 3, in the loop: the fit's validation against a known truth through HIL.
// The rig emulator runs a pendulum whose parameters differ from the diagram's (Jm +20 %, Kt
// -10 %, a joint damping B that the nominal tlip lacks; tests/hwio/rigs/tlip_fit_plant.yaml),
// read by noisy 24-bit sensors. For each of three noise seeds (2, 3, 4, those of the offline
// test tests/fit/fit_tlip_test.cc):
//   1. `rigflow rt diagrams/tlip_momentum.yaml --twin` (the nominal diagram) runs 5 s against it
//      over loopback UDP (tests/hwio/rigs/tlip_fit_rig.yaml) and logs;
//   2. `rigflow fit` of Jm, Kt and B on that log must find the truth within 5 of its reported
//      standard errors (and Jm, Kt within 0.5 %, B within 10 %). Whether each truth lies inside
//      its 95 % interval, and the seeds' d^2 = z' C^-1 z (z the errors in standard errors, C the
//      fit's correlation matrix; chi-squared with 3 degrees of freedom for honest intervals), are
//      printed, not asserted: a run through HIL is not repeatable (the host's and the emulator's
//      timing differ from run to run, and with them the noise each row meets), so the seeds
//      cannot be picked for a realisation as the offline test picks its, and any bound on one
//      run's misses fails now and then: nine honest intervals all hold the truth in only
//      0.95^9 = 63 % of runs, and with the calibration measured in the loop "at most two of
//      nine outside" fails 2.6 to 6 % of runs, "the summed d^2 within chi-squared 9's 99.9 %
//      quantile" 0.9 to 2.5 % (scripts/fit_loop/assertion_rates.py). The 95 % claim is shown by
//      the coverage study instead (scripts/fit_loop/coverage.sh; docs/fit.md, "Coverage,
//      measured": 12 of 216 estimates outside over 72 runs of 40 seeds). The 5 standard errors
//      fail an honest run in 5e-6 of runs, and one of the calibration measured in 3e-4 to 4e-4;
//   3. rt runs again with `--overlay` of the fit, and the twin's residual RMS of every sensor
//      channel must fall at least tenfold.
// The emulator is an ordinary process on a shared machine: when the machine makes it skip
// periods its plant still follows the ODE (the gap is integrated period by period) and its frames
// say so: they carry its tick (docs/rig-protocol.md, "The rig's tick"), which rt logs (rig.tick),
// and the fit puts the rows on those ticks. A run whose emulator skipped more than kSkipsAllowed
// periods (or whose host read more than kRereadsAllowed frames twice) is run again (at most
// kAttempts times), and the test says so: the coverage study was made on runs within the skip
// limit. The last attempt is judged whatever its skips, since the rig's tick keeps the fit's time
// base right through them (docs/fit.md, "Busy runs"); failing there instead would fail the test
// for the machine, not the fit (on 2026-12-25, on the idle machine, two of three runs of this
// test needed a third attempt, the emulator skipping 6, 7, 24 and 111 periods in 5 s). When the
// emulator's tick runs late, a command also takes effect a tick late; the sensors frames name the
// command applied at their tick (docs/rig-protocol.md), rt logs it (rig.applied) and the fit
// takes the command the rig applied.
// Both are checked against the emulator's own log: at every frame the host read, the named
// command's voltage is the one the emulator applied, and at every rig tick the command the fit
// takes (fit/rig_clock.h) is the voltage the emulator had on (but those the fit knows it assumed).
#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <string>

#include <Eigen/Dense>

#include "framework/fit/fit_data.h"
#include "framework/fit/rig_clock.h"
#include "tests/hwio/loopback_support.h"
#include "tests/support/sanitizers.h"

namespace rigflow::testing {
namespace rig_fit_loop_test {

constexpr double kJm = 0.018, kKt = 2.6874, kB = 0.02;  // tlip_fit_plant.yaml
constexpr int kSkipsAllowed = 5, kAttempts = 5;
// Host ticks that read a frame again (as many frames were then never read, so the rig's word on
// the command applied at those ticks is not heard: the fit starts a new segment where each such
// command acts, fit/rig_clock.h). 0 to 40 in 5 s usually; a run whose two clocks tick nearly in
// phase alternates (752 in one CI run, which cut it into hundreds of segments) and is run again,
// like one whose emulator skipped periods.
constexpr int kRereadsAllowed = 50;

int reread_frames(const Csv& rt) {
  const int sequence = rt.column("rig.sequence");
  int rereads = 0;
  for (std::size_t k = 1; sequence >= 0 && k < rt.rows.size(); ++k)
    rereads += rt.rows[k][sequence] == rt.rows[k - 1][sequence];
  return rereads;
}

struct Interval {
  double estimate = NAN, lower = NAN, upper = NAN;
};

// The fit's correlation matrix of Jm, Kt, B from its report ("correlation:", a header line,
// then one row per parameter); empty if absent.
Eigen::Matrix3d correlation(const std::string& report) {
  std::smatch m;
  const std::string number = " +(-?[0-9.]+)";
  const std::string row = number + number + number + " *\\n";  // the columns are padded
  const std::regex block("correlation: *\\n[^\\n]*\\nplant\\.Jm" + row + "plant\\.Kt" + row + "plant\\.B" + row);
  Eigen::Matrix3d c = Eigen::Matrix3d::Constant(NAN);
  if (!std::regex_search(report, m, block)) return c;
  for (int i = 0; i < 9; ++i) c(i / 3, i % 3) = std::stod(m[i + 1]);
  return c;
}

// "plant.Jm  0.015  0.0180110  1.18e-05  [0.01798796, 0.01803416]" from the fit's report.
Interval fitted(const std::string& report, const std::string& key) {
  const std::regex line("(^|\\n)" + std::regex_replace(key, std::regex("\\."), "\\.") +
                        " +\\S+ +(\\S+) +\\S+ +\\[(\\S+), (\\S+)\\]");
  std::smatch m;
  if (!std::regex_search(report, m, line)) return {};
  return {std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

// The twin's residual RMS of plant.x[i] from rt's report, NaN if absent.
double twin_rms(const std::string& report, int i) {
  std::smatch m;
  const std::regex line("twin: plant\\.x\\[" + std::to_string(i) + "\\]: residual RMS (\\S+),");
  return std::regex_search(report, m, line) ? std::stod(m[1]) : NAN;
}

// The rig's word against the emulator's own log (`plant`): for every frame the host read, the
// command it names (rig.applied) is the one the emulator logged as applied at that frame's tick,
// and the host row that sent it (rig.command_sequence) logged the voltage the emulator applied.
struct AppliedCheck {
  int frames = 0, named = 0, wrong = 0;
};

AppliedCheck check_applied(const Csv& rt, const Csv& plant) {
  const int sequence = rt.column("rig.sequence"), applied = rt.column("rig.applied"),
            sent = rt.column("rig.command_sequence"), command = rt.column("rig.command.plant.V[0]");
  const int frame = plant.column("firmware.sequence"), firmware_applied = plant.column("firmware.applied_command"),
            voltage = plant.column("firmware.applied.plant.V[0]");
  AppliedCheck check;
  if (sequence < 0 || applied < 0 || sent < 0 || command < 0 || frame < 0 || firmware_applied < 0 || voltage < 0) {
    ADD_FAILURE() << "a column is missing";
    return check;
  }
  std::map<long, std::size_t> tick_of_frame, row_of_command;
  for (std::size_t e = 0; e < plant.rows.size(); ++e) tick_of_frame.emplace(std::lround(plant.rows[e][frame]), e);
  for (std::size_t k = 0; k < rt.rows.size(); ++k) row_of_command[std::lround(rt.rows[k][sent])] = k;
  for (std::size_t k = 0; k < rt.rows.size(); ++k) {
    if (k > 0 && rt.rows[k][sequence] == rt.rows[k - 1][sequence]) continue;  // a frame read again
    const auto tick = tick_of_frame.find(std::lround(rt.rows[k][sequence]));
    if (tick == tick_of_frame.end()) continue;
    ++check.frames;
    const long named = std::lround(rt.rows[k][applied]);
    const auto& emulator = plant.rows[tick->second];
    if (named != std::lround(emulator[firmware_applied])) {
      ++check.wrong;
      continue;
    }
    const auto from = row_of_command.find(named);
    if (named < 0 || from == row_of_command.end() || from->second >= k) continue;  // sent before the log
    ++check.named;
    if (std::abs(rt.rows[from->second][command] - emulator[voltage]) > 0.6e-4) ++check.wrong;  // 1e-4 V counts
  }
  return check;
}

// The fit's re-timed commands against the emulator's own log: row m of the rt log on the rig's
// ticks (fit/rig_clock.h, rig.tick) takes the command in force from rig tick m + 1, which is the
// voltage the emulator applied at its last computed tick up to m + 1 (a skipped tick holds it).
// Counts the rows where they differ, apart from those whose command the fit knows it assumed.
struct RetimedCheck {
  int rows = 0, assumed = 0, wrong = 0, skipped = 0, uncompared = 0;
};

RetimedCheck check_retimed(const std::string& rt_path, const Csv& plant) {
  RetimedCheck check;
  const fit::FitData log = fit::read_fit_data(rt_path);
  std::vector<int> sensors;
  for (int i = 0; i < 4; ++i) sensors.push_back(log.column("rig.sensor.plant.x[" + std::to_string(i) + "]"));
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, sensors, 1e-3);
  const int tick = plant.column("tick"), voltage = plant.column("firmware.applied.plant.V[0]"),
            first_tick = log.column("rig.tick"), command = log.column("rig.command.plant.V[0]");
  if (!on_rig.on_ticks || tick < 0 || voltage < 0 || first_tick < 0 || command < 0) {
    ADD_FAILURE() << "not on the rig's ticks, or a column is missing";
    return check;
  }
  const long long first = std::llround(log.columns[first_tick][0]);
  std::size_t e = 0;
  for (int m = 0; m + 1 < on_rig.data.rows(); ++m) {
    const long long j = first + m + 1;
    while (e + 1 < plant.rows.size() && std::llround(plant.rows[e + 1][tick]) <= j) ++e;
    if (std::llround(plant.rows[e][tick]) > j) continue;  // before the emulator's log
    ++check.rows;
    if (std::binary_search(on_rig.assumed.begin(), on_rig.assumed.end(), m)) {
      ++check.assumed;
      continue;
    }
    if (std::abs(on_rig.data.columns[command][m] - plant.rows[e][voltage]) > 0.6e-4) ++check.wrong;
  }
  check.skipped = on_rig.skipped;
  for (const char r : on_rig.received) check.uncompared += r ? 0 : 1;
  return check;
}

int skipped_periods(const std::string& emulator_output) {
  std::smatch m;
  return std::regex_search(emulator_output, m, std::regex("skipped periods (\\d+)")) ? std::stoi(m[1]) : -1;
}

class RigFitLoop : public RigLoopback {
 protected:
  std::string plant_for_seed(int seed) {
    std::string text = file_text(source_path("tests/hwio/rigs/tlip_fit_plant.yaml"));
    text = std::regex_replace(text, std::regex("\\n  seed: 1\\n"), "\n  seed: " + std::to_string(seed) + "\n");
    const std::string file = path("plant_" + std::to_string(seed) + ".yaml");
    std::ofstream(file) << text;
    return file;
  }
  // rt for 5 s against the emulator, again until the emulator kept its periods; rt's report.
  CommandResult run_rt(const std::string& rig, const std::string& plant, const std::vector<std::string>& extra,
                       const std::string& log) {
    std::vector<std::string> arguments = {"--twin"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    CommandResult run;
    for (int attempt = 1; attempt <= kAttempts; ++attempt) {
      run = run_against_emulator(source_path("diagrams/tlip_momentum.yaml"), rig, plant, 5, 6.5, arguments);
      const int skipped = skipped_periods(file_text(path("emulator.out")));
      const int rereads = run.exit_code == 0 ? reread_frames(read_csv(path("rt.csv"))) : -1;
      if (run.exit_code == 0 && skipped >= 0 && skipped <= kSkipsAllowed && rereads <= kRereadsAllowed) break;
      std::cout << "attempt " << attempt << ": rt exit " << run.exit_code << ", the emulator skipped " << skipped
                << " periods, the host read " << rereads << " frames again"
                << (attempt < kAttempts ? "; again" : "; the last attempt, so the fit is judged on this run")
                << std::endl;
    }
    const AppliedCheck check = check_applied(read_csv(path("rt.csv")), read_csv(path("plant.csv")));
    std::cout << log << ": " << check.frames << " frames read, " << check.named
              << " named a logged command, " << check.wrong << " disagree with the emulator's log" << std::endl;
    EXPECT_GT(check.named, 0.95 * check.frames) << log;  // all but those naming a command sent before the log
    EXPECT_EQ(check.wrong, 0) << log;
    const RetimedCheck retimed = check_retimed(path("rt.csv"), read_csv(path("plant.csv")));
    std::cout << log << " on the rig's ticks: " << retimed.rows << " rows, the emulator skipped " << retimed.skipped
              << " ticks, " << retimed.uncompared << " rows not compared, " << retimed.assumed
              << " commands assumed, " << retimed.wrong << " commands differ from the emulator's" << std::endl;
    EXPECT_EQ(retimed.wrong, 0) << log;
    EXPECT_GT(retimed.rows, 4900) << log;
    std::filesystem::rename(path("rt.csv"), path(log));
    return run;
  }
};

TEST_F(RigFitLoop, TheFitFindsThePerturbedPlantAndTheTwinResidualFallsTenfold) {
  if (RIGFLOW_UNDER_ASAN) GTEST_SKIP() << "a 1 kHz loop needs the periods AddressSanitizer skips";
  const std::string rig = private_rig("tests/hwio/rigs/tlip_fit_rig.yaml");  // its time-outs widened already
  int outside_95 = 0;         // estimates outside their 95 % intervals, of nine
  double chi_squared = 0;     // the seeds' d^2 summed
  for (const int seed : {2, 3, 4}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string plant = plant_for_seed(seed);
    const CommandResult before = run_rt(rig, plant, {}, "before.csv");
    ASSERT_EQ(before.exit_code, 0) << before.err << before.out;
    // Two ticks from a logged command to its effect: the firmware applies it at its next tick,
    // and the sensor frames carry the sample of the tick before (tlip_fit_rig.yaml).
    const CommandResult fit = run_rigflow("fit " + source_path("diagrams/tlip_momentum.yaml") + " --data " +
                                          path("before.csv") + " --rig " + rig +
                                          " --param plant.Jm --param plant.Kt --param plant.B --segment 0.5 --delay 0.002 --decimate 4"
                                          " --out " + path("fitted.yaml"));
    ASSERT_EQ(fit.exit_code, 0) << fit.err << fit.out;
    std::cout << fit.out;
    const struct {
      const char* key;
      double truth;
    } truths[] = {{"plant.Jm", kJm}, {"plant.Kt", kKt}, {"plant.B", kB}};
    int outside = 0;
    Eigen::Vector3d z;
    for (const auto& t : truths) {
      const Interval i = fitted(fit.out, t.key);
      ASSERT_FALSE(std::isnan(i.estimate)) << t.key << " not in\n" << fit.out;
      const double standard_error = (i.upper - i.lower) / (2 * 1.96);
      const double off = std::abs(i.estimate - t.truth) / standard_error;
      std::cout << "seed " << seed << ": " << t.key << " " << i.estimate << " +- " << standard_error << ", " << off
                << " standard errors from " << t.truth
                << (i.lower <= t.truth && t.truth <= i.upper ? " (inside" : " (outside") << " the 95 % interval)"
                << std::endl;
      EXPECT_LT(off, 5.0) << t.key << " = " << i.estimate;
      z[static_cast<int>(&t - truths)] = (i.estimate - t.truth) / standard_error;  // t is truths[that]
      outside += i.lower <= t.truth && t.truth <= i.upper ? 0 : 1;
      EXPECT_LT(std::abs(i.estimate - t.truth), (std::string(t.key) == "plant.B" ? 0.10 : 0.005) * t.truth) << t.key;
    }
    outside_95 += outside;
    const Eigen::Matrix3d c = correlation(fit.out);
    ASSERT_TRUE(c.allFinite()) << "no correlation matrix in\n" << fit.out;
    const double d2 = z.dot(c.ldlt().solve(z));
    std::cout << "seed " << seed << ": d^2 = z' C^-1 z = " << d2 << " (chi-squared, 3 degrees of freedom)" << std::endl;
    chi_squared += d2;
    const CommandResult after = run_rt(rig, plant, {"--overlay", path("fitted.yaml")}, "after.csv");
    ASSERT_EQ(after.exit_code, 0) << after.err << after.out;
    for (int i = 0; i < 4; ++i) {
      const double was = twin_rms(before.out, i), is = twin_rms(after.out, i);
      std::cout << "seed " << seed << ": twin residual RMS of plant.x[" << i << "] " << was << " -> " << is << " ("
                << was / is << " times smaller)" << std::endl;
      EXPECT_GT(was, 10 * is) << "plant.x[" << i << "]";
    }
  }
  std::cout << outside_95 << " of 9 estimates outside their 95 % intervals; the seeds' d^2 sum to " << chi_squared
            << " (chi-squared with 9 degrees of freedom, mean 9, for honest intervals)" << std::endl;
}

}  // namespace rig_fit_loop_test
}  // namespace rigflow::testing
