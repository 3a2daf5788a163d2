// Issue 19 through the command line: the DC motor servo's poles, zeros and verdict from rigflow
// linearize, its loop margins, pictures and points from rigflow analyze, loop-at-a-time margins of
// a two-element loop, and the loops analyze names when it has nothing else to report.
// References: tests/diagrams/reference/dc_motor_servo_reference.py (numpy, SciPy) and closed
// forms derived in the comments.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "tests/support/json_numbers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace loop_report_test {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

double json_only(const std::string& json, const std::string& key) {
  const auto values = json_numbers(json, key);
  EXPECT_EQ(values.size(), 1u) << key << " in " << json;
  return values.empty() ? NAN : values[0];
}

// dc_motor_servo.csv: "quantity,case,values..." rows, keyed "quantity/case".
std::map<std::string, std::vector<double>> servo_reference() {
  std::ifstream in(source_path("tests/diagrams/reference/dc_motor_servo.csv"));
  EXPECT_TRUE(in.good());
  std::map<std::string, std::vector<double>> rows;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::stringstream fields(line);
    std::string quantity, which, field;
    std::getline(fields, quantity, ',');
    std::getline(fields, which, ',');
    auto& values = rows[quantity + "/" + which];
    while (std::getline(fields, field, ',')) values.push_back(std::stod(field));
  }
  return rows;
}

// Pairs [re, im] of a JSON list, and the reference's real and imaginary rows, as complex numbers.
std::vector<std::complex<double>> pairs(const std::vector<double>& flat) {
  std::vector<std::complex<double>> out;
  for (size_t i = 0; i + 1 < flat.size(); i += 2) out.emplace_back(flat[i], flat[i + 1]);
  return out;
}
std::vector<std::complex<double>> reference_roots(const std::map<std::string, std::vector<double>>& ref,
                                                  const std::string& what, const std::string& which) {
  const auto& re = ref.at(what + "_real/" + which);
  const auto& im = ref.at(what + "_imag/" + which);
  std::vector<std::complex<double>> out;
  for (size_t i = 0; i < re.size(); ++i) out.emplace_back(re[i], im[i]);
  return out;
}

// Every expected root has one within `tolerance` (relative to its size, at least 1) among `got`.
void expect_same_roots(const std::vector<std::complex<double>>& got, const std::vector<std::complex<double>>& expected,
                       double tolerance) {
  ASSERT_EQ(got.size(), expected.size());
  for (const auto& e : expected) {
    double nearest = INFINITY;
    for (const auto& g : got) nearest = std::min(nearest, std::abs(g - e));
    EXPECT_LT(nearest, tolerance * std::max(1.0, std::abs(e))) << e;
  }
}

const std::string kStable = "examples/servo/dc_motor_servo.yaml";
const std::string kUnstable = "tests/diagrams/dc_motor_servo_unstable.yaml";

TEST(LoopReport, LinearizeCallsTheUnstableServoUnstableAndNamesItsPolePair) {
  const auto ref = servo_reference();
  const CommandResult json =
      run_rigflow("linearize --json " + source_path(kUnstable) + " --input reference --output motor.out");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_NE(json.out.find("\"stability\": \"unstable\""), std::string::npos) << json.out;
  expect_same_roots(pairs(json_numbers(json.out, "poles")), reference_roots(ref, "poles", "unstable"), 1e-6);
  expect_same_roots(pairs(json_numbers(json.out, "zeros")), reference_roots(ref, "zeros", "unstable"), 1e-6);
  const auto unstable = pairs(json_numbers(json.out, "unstable_poles"));
  ASSERT_EQ(unstable.size(), 2u);
  EXPECT_NEAR(unstable[0].real(), 0.0519093, 1e-6);
  EXPECT_NEAR(std::abs(unstable[0].imag()), 4.38042, 1e-5);
  const CommandResult text =
      run_rigflow("linearize " + source_path(kUnstable) + " --input reference --output motor.out");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("verdict: unstable: 2 poles in the right half-plane (+0.05190"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(" ± 4.3804"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("transmission zeros (between the chosen inputs and outputs): -10"), std::string::npos)
      << text.out;
}

// With the example's gains every pole is in the left half-plane. Discretised by ZOH at T, each
// pole p maps to exactly exp(p T): the discrete poles' reference, and still stable.
TEST(LoopReport, LinearizeCallsTheExampleServoStableContinuousAndDiscrete) {
  const auto ref = servo_reference();
  const double T = 0.01;
  const CommandResult json =
      run_rigflow("linearize --json " + source_path(kStable) + " --input reference --output motor.out --discrete 0.01");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_NE(json.out.find("\"stability\": \"stable\""), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"discrete_stability\": \"stable\""), std::string::npos) << json.out;
  const auto poles = reference_roots(ref, "poles", "stable");
  expect_same_roots(pairs(json_numbers(json.out, "poles")), poles, 1e-6);
  expect_same_roots(pairs(json_numbers(json.out, "zeros")), reference_roots(ref, "zeros", "stable"), 1e-6);
  std::vector<std::complex<double>> sampled;
  for (const auto& p : poles) sampled.push_back(std::exp(p * T));
  expect_same_roots(pairs(json_numbers(json.out, "discrete_poles")), sampled, 1e-6);
  // The damping of a discrete pole is that of the continuous pole it samples: all real here, 1.
  for (double zeta : json_numbers(json.out, "discrete_damping")) EXPECT_NEAR(zeta, 1.0, 1e-6);
  const CommandResult text =
      run_rigflow("linearize " + source_path(kUnstable) + " --input reference --output motor.out --discrete 0.01");
  EXPECT_NE(text.out.find("verdict: unstable: 2 poles outside the unit circle"), std::string::npos) << text.out;
}

// The loop opened at the drive, against SciPy: margins, the disk margin, and the Bode points (interpolated in
// log w between rigflow's grid points, 200 a decade).
TEST(LoopReport, ServoMarginsAndBodePointsMatchSciPy) {
  const auto ref = servo_reference();
  const std::string csv = ::testing::TempDir() + "servo_bode.csv";
  const CommandResult result =
      run_rigflow("analyze --json --at initial --open-at drive " + source_path(kStable) + " --bode " + csv);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto& m = ref.at("margins/stable");
  const char* keys[] = {"gain_margin",    "phase_crossover", "phase_margin",
                        "gain_crossover", "delay_margin",    "sensitivity_peak"};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(json_only(result.out, std::string("loops.drive.") + keys[i]), m[i], 1e-5 * m[i]) << keys[i];
  const auto& disk = ref.at("disk/stable");
  EXPECT_NEAR(json_only(result.out, "loops.drive.disk_margin"), disk[0], 1e-6 * disk[0]);
  EXPECT_NEAR(json_only(result.out, "loops.drive.disk_margin_frequency"), disk[1], 1e-4 * disk[1]);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "loop,w,real,imag,magnitude_db,phase_deg");
  std::vector<double> w, db, phase;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string f[6];
    for (auto& field : f) std::getline(fields, field, ',');
    ASSERT_EQ(f[0], "drive");
    w.push_back(std::stod(f[1]));
    db.push_back(std::stod(f[4]));
    phase.push_back(std::stod(f[5]));
  }
  const auto& rw = ref.at("bode_w/stable");
  const auto& rdb = ref.at("bode_db/stable");
  const auto& rphase = ref.at("bode_phase_deg/stable");
  for (size_t k = 0; k < rw.size(); ++k) {
    const size_t i = std::lower_bound(w.begin(), w.end(), rw[k]) - w.begin();
    ASSERT_TRUE(i > 0 && i < w.size()) << rw[k];
    const double f = std::log(rw[k] / w[i - 1]) / std::log(w[i] / w[i - 1]);
    EXPECT_NEAR(db[i - 1] + f * (db[i] - db[i - 1]), rdb[k], 2e-3) << "at w = " << rw[k];
    EXPECT_NEAR(phase[i - 1] + f * (phase[i] - phase[i - 1]), rphase[k], 1e-2) << "at w = " << rw[k];
  }
}

TEST(LoopReport, DrawsBodeNyquistAndNicholsWithTheMarginsMarked) {
  const std::string dir = ::testing::TempDir();
  const CommandResult result =
      run_rigflow("analyze " + source_path(kStable) + " --at initial --open-at drive --bode " + dir +
                  "servo_bode.svg --nyquist " + dir + "servo_nyquist.svg --nichols " + dir + "servo_nichols.png");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string bode = file_text(dir + "servo_bode.svg");
  EXPECT_NE(bode.find("PM 82.4 deg at 2.88 rad/s"), std::string::npos);  // SciPy: 82.378 deg at 2.8815
  EXPECT_NE(bode.find("GM 35.8 dB at 101 rad/s"), std::string::npos);    // 20 log10 61.826 at 100.998
  EXPECT_NE(file_text(dir + "servo_nyquist.svg").find("critical point -1"), std::string::npos);
  EXPECT_EQ(file_text(dir + "servo_nichols.png").substr(1, 3), "PNG");
  EXPECT_NE(result.out.find("closed loop stable"), std::string::npos) << result.out;
  const CommandResult unstable = run_rigflow("analyze --at initial --open-at drive " + source_path(kUnstable));
  ASSERT_EQ(unstable.exit_code, 0) << unstable.err;
  EXPECT_NE(unstable.out.find("closed loop unstable: 2 poles in the right half-plane (+0.05190"), std::string::npos)
      << unstable.out;
  const CommandResult jpg =
      run_rigflow("analyze " + source_path(kStable) + " --at initial --open-at drive --bode " + dir + "servo.jpg");
  EXPECT_NE(jpg.exit_code, 0);
  EXPECT_NE(jpg.err.find("must be .png or .svg"), std::string::npos) << jpg.err;
}

// The servo's pid is made of gains: analyze finds no pid, and names the wires closing its loops.
TEST(LoopReport, AnalyzeNamesTheFeedbackLoopsWhenItHasNothingElseToReport) {
  const CommandResult text = run_rigflow("analyze " + source_path(kStable));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("feedback loops found"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("--open-at motor.out"), std::string::npos) << text.out;
  const CommandResult json = run_rigflow("analyze --json " + source_path(kStable));
  EXPECT_NE(json.out.find("\"open_at_candidates\": [\"motor.out\""), std::string::npos) << json.out;
  const CommandResult lag = run_rigflow("analyze " + source_path("diagrams/first_order_lag.yaml"));
  EXPECT_NE(lag.out.find("y.out -> error.in1"), std::string::npos) << lag.out;
  const std::string open_chain = ::testing::TempDir() + "open_chain.yaml";
  std::ofstream(open_chain) << "rigflow: 1\nname: open_chain\nblocks:\n  u: {type: constant, value: 1}\n"
                               "  y: {type: integrator}\nwires: [u.out -> y.in]\n";
  const CommandResult chain = run_rigflow("analyze " + open_chain);
  ASSERT_EQ(chain.exit_code, 0) << chain.err;
  EXPECT_NE(chain.out.find("no feedback loop found"), std::string::npos) << chain.out;
}

// Two integrators y' = u under u = -K y, K = [[2, 1], [1, 5]]. Opened at y0 with y1's loop
// closed: y1 = -y0 / (s + 5), so L0 = (2 - 1/(s + 5)) / s = (2s + 9) / (s (s + 5)); |L0| = 1 at
// w^4 + 21 w^2 - 81 = 0. At y1: L1 = (5s + 9) / (s (s + 2)), |L1| = 1 at w^4 - 21 w^2 - 81 = 0.
// PM = 180 + arg L = 90 + atan(2w/9) - atan(w/5) (and atan(5w/9) - atan(w/2) for L1).
TEST(LoopReport, LoopAtATimeMarginsOfATwoElementSignal) {
  const std::string path = ::testing::TempDir() + "loop_at_a_time.yaml";
  std::ofstream(path) << "rigflow: 1\nname: loop_at_a_time\nblocks:\n"
                         "  plant: {type: state_space, A: [[0, 0], [0, 0]], B: [[1, 0], [0, 1]], C: [[1, 0], [0, 1]]}\n"
                         "  feedback: {type: gain, k: [[-2, -1], [-1, -5]]}\n"
                         "  offset: {type: constant, value: [0, 0]}\n  measured: {type: sum}\n"
                         "wires: [plant.out -> measured.in0, offset.out -> measured.in1, measured.out -> feedback.in,\n"
                         "        feedback.out -> plant.in]\n";
  const CommandResult result = run_rigflow("analyze --json --at initial --open-at plant.out " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const double w0 = std::sqrt((-21 + std::sqrt(765.0)) / 2), w1 = std::sqrt((21 + std::sqrt(765.0)) / 2);
  EXPECT_NEAR(json_only(result.out, "loops.plant.out[0].gain_crossover"), w0, 1e-7);
  EXPECT_NEAR(json_only(result.out, "loops.plant.out[1].gain_crossover"), w1, 1e-7);
  EXPECT_NEAR(json_only(result.out, "loops.plant.out[0].phase_margin"),
              90 + (std::atan(2 * w0 / 9) - std::atan(w0 / 5)) * kDegreesPerRadian, 1e-5);
  EXPECT_NEAR(json_only(result.out, "loops.plant.out[1].phase_margin"),
              90 + (std::atan(5 * w1 / 9) - std::atan(w1 / 2)) * kDegreesPerRadian, 1e-5);
  EXPECT_EQ(json_only(result.out, "loops.plant.out.loop_at_a_time"), 2);
  EXPECT_NE(result.out.find("\"loops.plant.out[0].gain_margin_note\": \"the phase of L never reaches -180 deg"),
            std::string::npos)
      << result.out;
  // A source feeding the loop is on no loop at any element: an error, not two notes.
  const CommandResult source = run_rigflow("analyze --at initial --open-at offset " + path);
  EXPECT_NE(source.exit_code, 0);
  EXPECT_NE(source.err.find("the loop gain is zero at every one of its 2 elements"), std::string::npos) << source.err;
}

}  // namespace loop_report_test
}  // namespace rigflow::testing
