// `rigflow fit` on bad input: each refusal with its placed message (docs/fit.md, "Errors"); and
// the defaults on a plain results file of tlip_momentum, whose true parameters are the nominal ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace fit_errors_test {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fit-errors-" + std::to_string(::getpid()) + "-" + name)).string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const std::string kDiagram = source_path("diagrams/tlip_momentum.yaml");

// A short noise-free results file of tlip_momentum (t, plant.x[0..3], gyro.out, controller.u, ...).
const std::string& results() {
  static const std::string path = [] {
    const std::string out = temp("results.csv");
    const CommandResult run = run_rigflow("run " + kDiagram + " --t-end 1 --out " + out);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return out;
  }();
  return path;
}

CommandResult fit(const std::string& arguments) { return run_rigflow("fit " + kDiagram + " " + arguments); }

void expect_error(const CommandResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << "expected: " << message << "\ngot: " << r.err;
}

TEST(FitErrors, DefaultsDriveTheWiredInputAndCompareTheLoggedOutputs) {
  const CommandResult r = fit("--data " + results() + " --param plant.Jm --param plant.Kt --segment 0.25 --max-step 0.005");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("plant.x[3]"), std::string::npos) << r.out;
  // Noise-free data of the nominal plant: the estimates are the nominal values (to the error of
  // interpolating the continuous command linearly between the 10 ms rows).
  const auto value = [&](const std::string& key) {
    const auto at = r.out.find("\n" + key + " ");
    std::istringstream row(r.out.substr(at + 1));
    std::string name;
    double start, estimate;
    row >> name >> start >> estimate;
    return estimate;
  };
  EXPECT_NEAR(value("plant.Jm"), 0.015, 0.015 * 1e-3) << r.out;
  EXPECT_NEAR(value("plant.Kt"), 2.986, 2.986 * 1e-3) << r.out;
}

// Bounds hold: B = 0 (the nominal data) below a lower bound of 0.01 ends at that bound, marked.
TEST(FitErrors, AnEstimateHeldAtItsBoundIsMarked) {
  const CommandResult r = fit("--data " + results() + " --param plant.Jm --param plant.B --bounds plant.B=0.01:1 "
                              "--segment 0.25 --max-step 0.005");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto at = r.out.find("\nplant.B ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string row = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
  std::istringstream fields(row);
  std::string name;
  double start, estimate;
  fields >> name >> start >> estimate;
  EXPECT_EQ(start, 0.01) << row;  // the start moved into the bounds
  EXPECT_EQ(estimate, 0.01) << row;
  EXPECT_NE(row.find("(at its bound)"), std::string::npos) << row;
}

TEST(FitErrors, AParameterThatDoesNotExist) {
  expect_error(fit("--data " + results() + " --param plant.Jmm"),
               "error: --param plant.Jmm: block 'plant' of type 'tlip' has no parameter 'Jmm' (did you mean 'Jm'?)");
  expect_error(fit("--data " + results() + " --param plnt.Jm"), "has no block 'plnt' (did you mean 'plant'?)");
}

TEST(FitErrors, AParameterThatIsNotANumber) {
  expect_error(fit("--data " + results() + " --param plant.tilt_stops"),
               "error: --param plant.tilt_stops: 'tilt_stops' of block 'plant' is a vector (2), not a number");
}

TEST(FitErrors, ReversedBounds) {
  expect_error(fit("--data " + results() + " --param plant.Jm --bounds plant.Jm=0.1:0.001"),
               "error: --bounds plant.Jm=0.1:0.001: the bounds are reversed (the lower 0.1 is not below the upper 0.001)");
}

TEST(FitErrors, ALogWithoutASignalTheFitNeeds) {
  expect_error(fit("--data " + results() + " --param plant.Jm --input plant.V=motor.volts"),
               results() + ":1:1: error: the log has no column 'motor.volts', which the fit needs for --input plant.V=motor.volts");
  const std::string rt = temp("no-sensor.csv");
  write(rt, "# rigflow-rt-log: 1\n# diagram: " + kDiagram + "\n# rig: " + source_path("diagrams/rigs/tlip_udp.yaml") +
                "\n# period: 0.001\ntick,t,rig.sensor.plant.x[0],rig.sensor.plant.x[1],rig.sensor.plant.x[3],"
                "rig.command.plant.V[0]\n0,0,0.1,0,0,0\n1,0.001,0.1,0,0,0\n");
  expect_error(fit("--data " + rt + " --param plant.Jm"),
               rt + ":5:1: error: the log has no column 'rig.sensor.plant.x[2]', which the fit needs for the sensor plant.x[2]");
  std::filesystem::remove(rt);
}

// An rt log is fitted through its rig file: the one its `# rig:` line names, or --rig.
TEST(FitErrors, AnRtLogWithoutItsRigFileNeedsRig) {
  const std::string rt = temp("no-rig.csv");
  write(rt, "# rigflow-rt-log: 1\n# diagram: " + kDiagram + "\n# period: 0.001\n"
            "tick,t,rig.sensor.plant.x[0],rig.sensor.plant.x[1],rig.sensor.plant.x[3],rig.command.plant.V[0]\n"
            "0,0,0.1,0,0,0\n1,0.001,0.1,0,0,0\n");
  expect_error(fit("--data " + rt + " --param plant.Jm"),
               rt + ":1:1: error: the rt log has no '# rig:' line; name the rig file with --rig");
  // With --rig the rig file is read, and the fit goes on to the log's missing sensor column.
  expect_error(fit("--data " + rt + " --param plant.Jm --rig " + source_path("diagrams/rigs/tlip_udp.yaml")),
               rt + ":4:1: error: the log has no column 'rig.sensor.plant.x[2]', which the fit needs for the sensor plant.x[2]");
  std::filesystem::remove(rt);
}

TEST(FitErrors, LogsOfDifferentDiagrams) {
  const std::string a = temp("a.csv"), b = temp("b.csv");
  const std::string rows = "tick,t,rig.sensor.plant.x[0],rig.sensor.plant.x[1],rig.sensor.plant.x[2],rig.sensor.plant.x[3],"
                           "rig.command.plant.V[0]\n0,0,0.1,0,-0.3,0,0\n1,0.001,0.1,0,-0.3,0,0\n";
  const std::string rig = "# rig: " + source_path("diagrams/rigs/tlip_udp.yaml") + "\n# period: 0.001\n";
  write(a, "# rigflow-rt-log: 1\n# diagram: " + kDiagram + "\n" + rig + rows);
  write(b, "# rigflow-rt-log: 1\n# diagram: /elsewhere/other.yaml\n" + rig + rows);
  expect_error(fit("--data " + a + " --data " + b + " --param plant.Jm"),
               b + ":2:3: error: this log is of the diagram '/elsewhere/other.yaml' but " + a + " of '" + kDiagram +
                   "': logs of different diagrams cannot be fitted together");
  // Results files: their columns say which diagram logged them.
  const std::string other = temp("other.csv");
  ASSERT_EQ(run_rigflow("run " + source_path("diagrams/tlip_momentum.yaml") + " --t-end 0.2 --out " + other).exit_code, 0);
  std::string text = file_text(other);
  text.replace(text.find("gyro.out[0]"), 11, "gyro.rate");  // another diagram's header
  write(other, text);
  expect_error(fit("--data " + results() + " --data " + other + " --param plant.Jm"),
               other + ":1:1: error: this results file's columns differ from those of " + results());
  for (const auto& f : {a, b, other}) std::filesystem::remove(f);
}

TEST(FitErrors, AFitThatDoesNotConvergeReportsItsLastIterateAndWhy) {
  const CommandResult r = fit("--data " + results() + " --param plant.Jm --param plant.Kt --segment 0.25 --max-step 0.005 "
                              "--set plant.Jm=0.03 --max-evaluations 2");
  expect_error(r, "error: the fit did not converge: it reached the limit of 2 evaluations (--max-evaluations); "
                  "its last iterate: plant.Jm = ");
  EXPECT_NE(r.err.find(", plant.Kt = "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("did not converge"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("last iterate"), std::string::npos) << r.out;
}

TEST(FitErrors, NonFiniteRowsAreRefusedWithTheirLines) {
  const std::string bad = temp("nan.csv");
  std::istringstream in(file_text(results()));
  std::string text, line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 5 || number == 9) line = line.substr(0, line.find(',')) + ",nan" + line.substr(line.find(',', line.find(',') + 1));
    text += line + "\n";
  }
  write(bad, text);
  expect_error(fit("--data " + bad + " --param plant.Jm"), bad + ":5:");
  expect_error(fit("--data " + bad + " --param plant.Jm"),
               "error: non-finite value in column 'plant.x[0]'; the fit refuses rows with NaN or infinite values, here at lines 5, 9");
  std::filesystem::remove(bad);
}

TEST(FitErrors, SegmentsNeedTheStateMeasured) {
  expect_error(fit("--data " + results() + " --param plant.Jm --segment 0.2 --output plant.x[0]=plant.x[0]"),
               "error: --segment needs every state of 'plant' measured, to start each segment from; no compared output "
               "equals state(s) 1, 2, 3");
}

TEST(FitErrors, ABadKeyInAnOverlayIsPlacedInTheOverlay) {
  const std::string overlay = temp("overlay.yaml");
  write(overlay, "# fitted\nplant.Jm: 0.018\nplant.Jmm: 1\n");
  const CommandResult r = run_rigflow("run " + kDiagram + " --t-end 0.1 --out " + temp("o.csv") + " --overlay " + overlay);
  expect_error(r, overlay + ":3:1: error: block 'plant' of type 'tlip' has no parameter 'Jmm' (did you mean 'Jm'?)");
  write(overlay, "plnt.Jm: 0.018\n");
  expect_error(run_rigflow("analyze " + kDiagram + " --overlay " + overlay),
               overlay + ":1:1: error: the diagram " + kDiagram + " has no block 'plnt' (did you mean 'plant'?)");
  write(overlay, "gyro_rang: 90 deg/s\n");
  expect_error(run_rigflow("trim " + kDiagram + " --block plant --fix theta2=-20deg --overlay " + overlay),
               overlay + ":1:1: error: the diagram " + kDiagram + " has no parameter 'gyro_rang' (did you mean 'gyro_range'?)");
  write(overlay, "plant.Jx: 1\n");
  expect_error(run_rigflow("rt " + kDiagram + " --rig " + source_path("diagrams/rigs/tlip_udp.yaml") +
                           " --duration 0.1 --overlay " + overlay),
               overlay + ":1:1: error: block 'plant' of type 'tlip' has no parameter 'Jx'");
  std::filesystem::remove(overlay);
  std::filesystem::remove(temp("o.csv"));
}

TEST(FitErrors, AnOverlayIsTheSameAsItsSets) {
  const std::string overlay = temp("good.yaml"), a = temp("a.csv"), b = temp("b.csv");
  write(overlay, "gyro_range: 90 deg/s\nplant.Jm: 0.018\n");
  ASSERT_EQ(run_rigflow("run " + kDiagram + " --t-end 0.2 --overlay " + overlay + " --out " + a).exit_code, 0);
  ASSERT_EQ(run_rigflow("run " + kDiagram + " --t-end 0.2 --set 'gyro_range=90 deg/s' --set plant.Jm=0.018 --out " + b).exit_code, 0);
  EXPECT_EQ(file_text(a), file_text(b));
  EXPECT_FALSE(file_text(a).empty());
  ASSERT_EQ(run_rigflow("run " + kDiagram + " --t-end 0.2 --out " + b).exit_code, 0);
  EXPECT_NE(file_text(a), file_text(b));  // the overlay changed the run
  for (const auto& f : {overlay, a, b}) std::filesystem::remove(f);
}

}  // namespace fit_errors_test
}  // namespace rigflow::testing
