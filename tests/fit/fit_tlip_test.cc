// Issue 17 part 3's offline half: the pendulum of tests/fit/data/tlip_fit_truth.yaml (Jm +20 %,
// Kt -10 %, B = 0.02 against the nominal tlip; noisy sampled sensors; closed loop with the
// nominal LQR) is logged by `rigflow run`, and `rigflow fit` of Jm, Kt and B must find the true
// values inside its 95 % intervals, from a results file and from the same data shaped as an rt
// log. Then the overlay it writes redesigns the LQR through `rigflow analyze --overlay`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace fit_tlip_test {

const std::map<std::string, double> kTruth = {{"plant.Jm", 0.018}, {"plant.Kt", 2.6874}, {"plant.B", 0.02}};

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fit-tlip-" + std::to_string(::getpid()) + "-" + name)).string();
}

std::string log_for_seed(int seed) {
  const std::string out = temp("truth" + std::to_string(seed) + ".csv");
  const CommandResult run = run_rigflow("run " + source_path("tests/fit/data/tlip_fit_truth.yaml") + " --set seed=" +
                                        std::to_string(seed) + " --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return out;
}

struct Interval {
  double estimate, lower, upper;
};

// The rows "plant.Jm  START  ESTIMATE  SE  [LOWER, UPPER]" of the report.
std::map<std::string, Interval> intervals(const std::string& report) {
  std::map<std::string, Interval> out;
  static const std::regex row(R"((plant\.\w+)\s+\S+\s+(\S+)\s+\S+\s+\[(\S+), (\S+)\])");
  std::istringstream lines(report);
  std::string line;
  std::smatch m;
  while (std::getline(lines, line))
    if (std::regex_search(line, m, row)) out[m[1]] = {std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
  return out;
}

void expect_truth_inside(const std::string& report, const std::string& what) {
  const auto found = intervals(report);
  ASSERT_EQ(found.size(), kTruth.size()) << report;
  for (const auto& [key, truth] : kTruth) {
    const Interval& i = found.at(key);
    EXPECT_LT(i.lower, truth) << what << ": " << key << "\n" << report;
    EXPECT_GT(i.upper, truth) << what << ": " << key << "\n" << report;
    EXPECT_LT(i.upper - i.lower, truth) << what << ": " << key << " is not estimated at all\n" << report;
  }
}

const std::string kFit = "fit " + source_path("diagrams/tlip_momentum.yaml") +
                         " --param plant.Jm --param plant.Kt --param plant.B --segment 0.5 --max-step 0.005";

// Seeds 2..4 (docs/fit.md: over 20 seeds the z-scores of Jm, Kt, B have RMS 0.86, 1.23, 0.99; at
// seed 1 Kt lies 2.5 standard errors off, the 5 % a 95 % interval leaves out).
TEST(FitTlip, RecoversThePerturbedPlantFromAResultsFileForThreeSeeds) {
  for (const int seed : {2, 3, 4}) {
    const std::string data = log_for_seed(seed);
    const CommandResult fit =
        run_rigflow(kFit + " --data " + data + " --input plant.V=drive.out --output plant.x=sample.out --hold zoh");
    ASSERT_EQ(fit.exit_code, 0) << fit.out << fit.err;
    expect_truth_inside(fit.out, "seed " + std::to_string(seed));
    std::filesystem::remove(data);
  }
}

// The same data as `rigflow rt --log` writes it for diagrams/rigs/tlip_udp.yaml: the sensors are
// the sampled noisy measurements, the applied commands the held voltage.
// `lead_rows`: the command column logged that many rows early (the command of row k+lead in row
// k), as if the plant felt each logged command that much later (a link's delay).
std::string as_rt_log(const std::string& results, const std::string& diagram, bool zero_commands = false,
                      int lead_rows = 0) {
  std::ifstream in(results);
  const std::string out = temp("rt.csv");
  std::ofstream log(out);
  log << "# rigflow-rt-log: 1\n# diagram: " << diagram << "\n# rig: " << source_path("diagrams/rigs/tlip_udp.yaml")
      << "\n# period: 0.01\n";
  log << "tick,t,lateness,compute,overrun,rig.sensor.plant.x[0],rig.sensor.plant.x[1],rig.sensor.plant.x[2],"
         "rig.sensor.plant.x[3],rig.command.plant.V[0],rig.armed\n";
  std::string line;
  std::getline(in, line);  // t,drive.out[0],sample.out[0..3],plant.x[0..3]
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  for (std::size_t tick = 0; tick + lead_rows < rows.size(); ++tick) {
    const auto& cells = rows[tick];
    log << tick << "," << cells[0] << ",0,0,0," << cells[2] << "," << cells[3] << "," << cells[4] << "," << cells[5]
        << "," << (zero_commands ? "0" : rows[tick + lead_rows][1]) << ",1\n";
  }
  return out;
}

TEST(FitTlip, RecoversThePerturbedPlantFromAnRtLog) {
  const std::string data = log_for_seed(3);
  const std::string rt = as_rt_log(data, source_path("diagrams/tlip_momentum.yaml"));
  const CommandResult fit = run_rigflow(kFit + " --data " + rt);
  ASSERT_EQ(fit.exit_code, 0) << fit.out << fit.err;
  EXPECT_NE(fit.out.find("rig.sensor.plant.x[0] (plant.x[0])"), std::string::npos) << fit.out;
  expect_truth_inside(fit.out, "rt log");
  std::filesystem::remove(data);
  std::filesystem::remove(rt);
}

// --inputs replay: the commands recomputed by tlip_momentum's controller from the logged sensors.
// The data's controller is that one (the same LQR at the log's 100 Hz, no excitation), and the
// log's own command column is zeroed: only replayed commands can explain the motion.
TEST(FitTlip, RecoversThePerturbedPlantWithTheCommandsReplayed) {
  const std::string data = temp("noexcite.csv");
  ASSERT_EQ(run_rigflow("run " + source_path("tests/fit/data/tlip_fit_truth.yaml") +
                        " --set seed=3 --set excite.low=0 --set excite.high=0 --out " + data)
                .exit_code,
            0);
  const std::string rt = as_rt_log(data, source_path("diagrams/tlip_momentum.yaml"), /*zero_commands=*/true);
  const CommandResult replayed = run_rigflow(kFit + " --data " + rt + " --inputs replay");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.out << replayed.err;
  expect_truth_inside(replayed.out, "--inputs replay");
  const CommandResult logged = run_rigflow(kFit + " --data " + rt + " --inputs log --bounds plant.B=0:1");
  const auto found = intervals(logged.out);
  EXPECT_TRUE(logged.exit_code != 0 || found.empty() || !(found.at("plant.Jm").lower < 0.018 && found.at("plant.Jm").upper > 0.018 &&
                                                            found.at("plant.Jm").upper - found.at("plant.Jm").lower < 0.009))
      << logged.out;
  std::filesystem::remove(data);
  std::filesystem::remove(rt);
}

// --delay: the commands logged one row (10 ms) before they act.
TEST(FitTlip, ADelayedCommandNeedsTheDelay) {
  const std::string data = log_for_seed(4);
  const std::string rt = as_rt_log(data, source_path("diagrams/tlip_momentum.yaml"), false, /*lead_rows=*/1);
  const CommandResult delayed = run_rigflow(kFit + " --data " + rt + " --delay 0.01");
  ASSERT_EQ(delayed.exit_code, 0) << delayed.out << delayed.err;
  expect_truth_inside(delayed.out, "--delay 0.01");
  const CommandResult undelayed = run_rigflow(kFit + " --data " + rt + " --bounds plant.B=0:1");
  const auto found = intervals(undelayed.out);
  bool all_inside = undelayed.exit_code == 0 && found.size() == 3;
  for (const auto& [key, truth] : kTruth)
    all_inside = all_inside && found.count(key) && found.at(key).lower < truth && found.at(key).upper > truth;
  EXPECT_FALSE(all_inside) << "without --delay the fit should miss the truth:\n" << undelayed.out;
  std::filesystem::remove(data);
  std::filesystem::remove(rt);
}

TEST(FitTlip, TwoExperimentsTogetherAndTheOverlayRedesignsTheLqr) {
  const std::string a = log_for_seed(2), b = log_for_seed(4), overlay = temp("fitted.yaml");
  const CommandResult fit = run_rigflow(kFit + " --data " + a + " --data " + b +
                                        " --input plant.V=drive.out --output plant.x=sample.out --hold zoh --out " + overlay);
  ASSERT_EQ(fit.exit_code, 0) << fit.out << fit.err;
  expect_truth_inside(fit.out, "two experiments");
  // The overlay is what --set with the same values does: analyze designs the LQR from it.
  const std::string diagram = source_path("diagrams/tlip_momentum.yaml");
  const CommandResult with_overlay = run_rigflow("analyze " + diagram + " --json --overlay " + overlay);
  ASSERT_EQ(with_overlay.exit_code, 0) << with_overlay.err;
  std::string sets;
  std::ifstream in(overlay);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(": "), hash = line.find("  #");
    sets += " --set " + line.substr(0, colon) + "=" + line.substr(colon + 2, hash - colon - 2);
  }
  EXPECT_NE(sets.find("plant.Jm="), std::string::npos) << sets;
  const CommandResult nominal = run_rigflow("analyze " + diagram + " --json");
  EXPECT_NE(with_overlay.out, nominal.out);  // the gains changed with the plant
  const std::string run_overlay = temp("run-overlay.csv"), run_sets = temp("run-sets.csv");
  ASSERT_EQ(run_rigflow("run " + diagram + " --t-end 0.5 --overlay " + overlay + " --out " + run_overlay).exit_code, 0);
  ASSERT_EQ(run_rigflow("run " + diagram + " --t-end 0.5" + sets + " --out " + run_sets).exit_code, 0);
  EXPECT_EQ(file_text(run_overlay), file_text(run_sets));
  for (const auto& f : {a, b, overlay, run_overlay, run_sets}) std::filesystem::remove(f);
}

// Kt and R enter the pendulum only as Kt/R (the torque Kt/R V and the back-EMF damping
// Kb Kt/R, Kb held): the data cannot tell them apart.
TEST(FitTlip, ParametersSeenOnlyAsARatioAreNamedWithTheirCorrelation) {
  const std::string data = log_for_seed(2);
  const CommandResult fit = run_rigflow("fit " + source_path("diagrams/tlip_momentum.yaml") + " --data " + data +
                                        " --param plant.Kt --param plant.R --segment 0.5 --max-step 0.005"
                                        " --input plant.V=drive.out --output plant.x=sample.out --hold zoh");
  EXPECT_EQ(fit.exit_code, 1) << fit.out;
  const std::regex message(R"(error: plant.Kt and plant.R cannot be told apart from this data \(correlation (\S+);)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(fit.err, m, message)) << fit.err;
  EXPECT_GT(std::abs(std::stod(m[1])), 0.999) << fit.err;
  std::filesystem::remove(data);
}

}  // namespace fit_tlip_test
}  // namespace rigflow::testing
