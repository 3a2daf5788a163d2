// Hostile YAML files: each gets a placed error (FILE:LINE:COL: error: ...) quickly, never a
// crash, a hang or unbounded memory. First diagram files, then the hazards every kind of file
// rigflow reads (diagram, rig, sweep) shares, then the same through the command line.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "framework/sweep/sweep_spec.h"
#include "hwio/rig_file.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

namespace fs = std::filesystem;

// Every refusal must come within this bound: a hang detector, generous against a 2-core machine.
// Under AddressSanitizer the same work runs several times slower (the alias bomb's expansion to
// 100,000 blocks took 8.2 s in clang's sanitized build, with the fuzzer's coverage counters in
// the libraries), so the bound is four times as long there; a hang still exceeds it.
constexpr double kRefusalSeconds = RIGFLOW_UNDER_ASAN ? 20.0 : 5.0;

// The error loading `yaml` gives, asserting it took less than `seconds`.
std::string timed_error(const std::string& yaml, double seconds = kRefusalSeconds) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = load_error(yaml);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), seconds);
  return message;
}

std::string file_error(const std::string& path) {
  try {
    compile_file(path);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

// A fresh directory for files a test writes.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rigflow_hostile_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// Levels l0..l9, each a list of ten aliases to the level below: 10^9 leaves if expanded.
std::string list_bomb() {
  std::string text = "  l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level < 10; ++level) {
    const std::string below = "*l" + std::to_string(level - 1);
    text += "  l" + std::to_string(level) + ": &l" + std::to_string(level) + " [" + below;
    for (int i = 1; i < 10; ++i) text += ", " + below;
    text += "]\n";
  }
  return text;
}

// An alias is placed where its anchor is: the first entry of l9 is l8 (line 11, column 7).
TEST(HostileYaml, AliasBombInParameterList) {
  const std::string message = timed_error("rigflow: 1\nparameters:\n" + list_bomb() +
                                          "blocks:\n  c: {type: constant, value: l9}\n");
  EXPECT_NE(message.find("test.yaml:11:7: error: expected a number in this list"), std::string::npos) << message;
}

TEST(HostileYaml, AliasBombAsMatrix) {
  const std::string message = timed_error("rigflow: 1\nparameters:\n" + list_bomb() +
                                          "blocks:\n  g: {type: gain, k: l9}\n");
  EXPECT_NE(message.find("test.yaml:10:7: error: expected a number in this list"), std::string::npos) << message;
}

// Inline subsystems whose blocks are aliases of the level below: 10^9 blocks if expanded.
TEST(HostileYaml, AliasBombInBlocks) {
  std::string yaml =
      "rigflow: 1\nblocks:\n"
      "  s0: &s0 {type: subsystem, ports: {outputs: [y]}, blocks: {c: {type: constant, value: 1}}, wires: [c.out -> y]}\n";
  for (int level = 1; level < 10; ++level) {
    const std::string below = "*s" + std::to_string(level - 1);
    yaml += "  s" + std::to_string(level) + ": &s" + std::to_string(level) +
            " {type: subsystem, ports: {outputs: [y]}, wires: [b0.y -> y], blocks: {b0: " + below;
    for (int i = 1; i < 10; ++i) yaml += ", b" + std::to_string(i) + ": " + below;
    yaml += "}}\n";
  }
  const std::string message = timed_error(yaml);
  EXPECT_NE(message.find("test.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find(": error: the diagram expands to more than 100000 blocks"), std::string::npos) << message;
}

// An alias inside its own anchor: a subsystem that contains itself.
TEST(HostileYaml, AliasCycleInBlocks) {
  const std::string message = timed_error(
      "rigflow: 1\nblocks:\n  s: &s {type: subsystem, ports: {outputs: [y]}, blocks: {inner: *s}}\n");
  EXPECT_NE(message.find("test.yaml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find(": error: subsystems nested more than 32 deep"), std::string::npos) << message;
}

TEST(HostileYaml, DeepFlowNesting) {
  for (const auto& [open, close] : {std::pair{"[", "]"}, std::pair{"{a: ", "}"}}) {
    const std::string message =
        timed_error("rigflow: 1\nblocks:\n  c: {type: constant, value: " + repeat(open, 100000) + "1" +
                    repeat(close, 100000) + "}\n");
    EXPECT_NE(message.find("test.yaml:3:"), std::string::npos) << message;
    EXPECT_NE(message.find(": error: nesting deeper than 200 levels"), std::string::npos) << message;
  }
}

TEST(HostileYaml, DeepBlockNesting) {
  const std::string message =
      timed_error("rigflow: 1\nblocks:\n  c:\n    value: " + repeat("- ", 100000) + "1\n");
  EXPECT_NE(message.find("test.yaml:4:"), std::string::npos) << message;
  EXPECT_NE(message.find(": error: nesting deeper than 200 levels"), std::string::npos) << message;
}

TEST(HostileYaml, EnormousSequence) {
  // Two million entries (4 MB): refused before yaml-cpp builds a node for each.
  std::string message = timed_error("rigflow: 1\nparameters:\n  big: [" + repeat("0,", 2000000) +
                                          "0]\nblocks:\n  c: {type: constant, value: big}\n");
  EXPECT_NE(message.find("test.yaml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find(": error: more than 100000 entries"), std::string::npos) << message;
  // The same as a block-style list, one entry a line (every line counts, the three above too).
  message = timed_error("rigflow: 1\nparameters:\n  big:\n" + repeat("    - 0\n", 200000) +
                        "blocks:\n  c: {type: constant, value: big}\n");
  EXPECT_NE(message.find("test.yaml:100001:5: error: more than 100000 entries"), std::string::npos) << message;
}

TEST(HostileYaml, HugeNumbers) {
  for (const std::string value : {"1e999", "-1e999", "1e308*10"}) {
    const std::string message = load_error("rigflow: 1\nblocks:\n  g: {type: gain, k: " + value + "}\n");
    EXPECT_NE(message.find("test.yaml:3:22: error: '" + value + "' is not a finite number"), std::string::npos)
        << message;
  }
}

// An element index with more digits than an int holds (found by the fuzzer: an uncaught
// std::out_of_range from std::stoi ended the process).
TEST(HostileYaml, HugeElementIndexInAWire) {
  for (const std::string wire : {"c.out[99999999999999999999] -> g.in", "c.out[0:4294967296] -> g.in"}) {
    const std::string message = load_error("rigflow: 1\nblocks:\n  c: {type: constant, value: [1, 2]}\n"
                                           "  g: {type: gain, k: 2}\nwires:\n  - " + wire + "\n");
    EXPECT_NE(message.find("test.yaml:6:5: error: element index "), std::string::npos) << message;
    EXPECT_NE(message.find("is out of range"), std::string::npos) << message;
  }
}

TEST(HostileYaml, NanAndInfinityInParameters) {
  for (const std::string value : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "nan", "inf", "1/0", "0/0", "sqrt(-1)"}) {
    const std::string message = load_error("rigflow: 1\nparameters:\n  k: " + value +
                                           "\nblocks:\n  g: {type: gain, k: k}\n");
    EXPECT_NE(message.find("test.yaml:3:6: error: '" + value + "' is not a finite number"), std::string::npos)
        << message;
  }
  const std::string message = load_error("rigflow: 1\nblocks:\n  c: {type: constant, value: [1, 2, .nan]}\n");
  EXPECT_NE(message.find("test.yaml:3:37: error: '.nan' is not a finite number"), std::string::npos) << message;
}

TEST(HostileYaml, NonUtf8Bytes) {
  // Column counts characters: 'é' (two bytes) is one column.
  std::string message = load_error("rigflow: 1\n# é fine\nblocks:\n  c: {type: constant, value: 1} # é\xff\n");
  EXPECT_NE(message.find("test.yaml:4:36: error: invalid UTF-8 (byte 0xff)"), std::string::npos) << message;
  message = load_error("rigflow: 1\nname: \xc3\n");  // a truncated two-byte sequence
  EXPECT_NE(message.find("test.yaml:2:7: error: invalid UTF-8 (byte 0xc3)"), std::string::npos) << message;
  message = load_error("rigflow: 1\nname: \xc0\xaf\n");  // an overlong '/'
  EXPECT_NE(message.find("test.yaml:2:7: error: invalid UTF-8 (byte 0xc0)"), std::string::npos) << message;
}

TEST(HostileYaml, DirectoryOrDeviceAsTheFile) {
  const fs::path dir = scratch("dir");
  EXPECT_NE(file_error(dir.string()).find(dir.string() + ": error: '" + dir.string() + "' is a directory"),
            std::string::npos);
  for (const std::string device : {"/dev/zero", "/dev/null"}) {
    const std::string message = file_error(device);
    EXPECT_NE(message.find(device + ": error: '" + device + "' is not a regular file"), std::string::npos) << message;
  }
  // The same as a subsystem's file: placed at the 'file' key.
  write(dir / "main.yaml", "rigflow: 1\nblocks:\n  s: {type: subsystem, file: /dev/zero}\n");
  const std::string message = file_error((dir / "main.yaml").string());
  EXPECT_NE(message.find("main.yaml:3:30: error: '/dev/zero' is not a regular file"), std::string::npos) << message;
}

TEST(HostileYaml, FileTooLarge) {
  const fs::path path = scratch("large") / "large.yaml";
  {
    std::ofstream out(path, std::ios::binary);
    out << "rigflow: 1\n";
    const std::string line(1023, '#');
    for (int i = 0; i < 17 * 1024; ++i) out << line << '\n';
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string message = file_error(path.string());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), kRefusalSeconds);
  EXPECT_NE(message.find(path.string() + ": error: '" + path.string() + "' is larger than 16 MiB"), std::string::npos)
      << message;
  // Text in memory is held to the same limit.
  EXPECT_NE(load_error(std::string(17 << 20, '#')).find("test.yaml: error: 'test.yaml' is larger than 16 MiB"),
            std::string::npos);
}

TEST(HostileYaml, SubsystemFileIncludingItself) {
  const fs::path dir = scratch("self");
  write(dir / "self.yaml",
        "rigflow: 1\nports: {outputs: [y]}\nblocks:\n  again: {type: subsystem, file: self.yaml}\n");
  write(dir / "a.yaml", "rigflow: 1\nports: {outputs: [y]}\nblocks:\n  b: {type: subsystem, file: b.yaml}\n");
  write(dir / "b.yaml", "rigflow: 1\nports: {outputs: [y]}\nblocks:\n  a: {type: subsystem, file: a.yaml}\n");
  write(dir / "main.yaml",
        "rigflow: 1\nblocks:\n  s: {type: subsystem, file: self.yaml}\n  t: {type: subsystem, file: a.yaml}\n");
  std::string message = file_error((dir / "main.yaml").string());
  EXPECT_NE(message.find("self.yaml:4:34: error: subsystem file '" + (dir / "self.yaml").string() + "' includes itself"),
            std::string::npos)
      << message;
  write(dir / "main.yaml", "rigflow: 1\nblocks:\n  t: {type: subsystem, file: a.yaml}\n");
  message = file_error((dir / "main.yaml").string());
  EXPECT_NE(message.find("b.yaml:4:30: error: subsystem file '" + (dir / "a.yaml").string() + "' includes itself"),
            std::string::npos)
      << message;
}

TEST(HostileYaml, CommandLineReportsAndExits) {
  const CommandResult result = run_rigflow("run /dev/zero");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("/dev/zero: error: '/dev/zero' is not a regular file"), std::string::npos) << result.err;
}

// ---------- every kind of file: diagram, rig and sweep ----------

struct FileKind {
  std::string name;    // for the test names
  std::string header;  // the file's first line, its schema version
  std::string what;    // how messages call such a file
  std::function<void(const std::string& path)> load;
};

void PrintTo(const FileKind& kind, std::ostream* out) { *out << kind.name; }

const FileKind kDiagram{"diagram", "rigflow: 1\n", "diagram file", [](const std::string& path) { compile_file(path); }};
const FileKind kRig{"rig", "rigflow_rig: 1\n", "rig file", [](const std::string& path) { hwio::load_rig_file(path); }};
const FileKind kSweep{"sweep", "rigflow_sweep: 1\n", "sweep file",
                      [](const std::string& path) { sweep::load_sweep_file(path); }};

class HostileFile : public ::testing::TestWithParam<FileKind> {
 protected:
  // The UserError loading the file at `path` gives, asserting it took less than kRefusalSeconds.
  std::string error_at(const std::string& path) const {
    const auto start = std::chrono::steady_clock::now();
    std::string message;
    try {
      GetParam().load(path);
    } catch (const UserError& e) {
      message = e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), kRefusalSeconds);
    return message;
  }
  // The same for a file of this kind holding the header, then `body`.
  std::string error_of(const std::string& body) {
    write(file_, GetParam().header + body);
    return error_at(file_.string());
  }
  // "FILE:LINE:COL: error: " for this test's file.
  std::string at(int line, int column) const {
    return file_.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: ";
  }

  const fs::path dir_ = scratch(GetParam().name);
  const fs::path file_ = dir_ / (GetParam().name + ".yaml");
};

TEST_P(HostileFile, NonUtf8Bytes) {
  const std::string message = error_of("name: \xc3(\n");  // a two-byte sequence cut short
  EXPECT_NE(message.find(at(2, 7) + "invalid UTF-8 (byte 0xc3): " + GetParam().what + "s must be UTF-8 text"),
            std::string::npos)
      << message;
}

// 200 brackets inside the top-level mapping are 201 levels: the 200th is refused.
TEST_P(HostileFile, DeepFlowNesting) {
  const std::string message = error_of("x: " + repeat("[", 100000) + "1" + repeat("]", 100000) + "\n");
  EXPECT_NE(message.find(at(2, 3 + 200) + "nesting deeper than 200 levels"), std::string::npos) << message;
}

// The mapping, the indented line and 199 dashes make 201 levels; the 199th dash is at 2 + 2 * 198 + 1.
TEST_P(HostileFile, DeepBlockNesting) {
  const std::string message = error_of("x:\n  " + repeat("- ", 100000) + "1\n");
  EXPECT_NE(message.find(at(3, 2 + 2 * 198 + 1) + "nesting deeper than 200 levels"), std::string::npos) << message;
}

// Two entries on the first two lines, then the 99999th comma is entry 100001.
TEST_P(HostileFile, EnormousSequence) {
  const std::string message = error_of("x: [" + repeat("0, ", 200000) + "0]\n");
  EXPECT_NE(message.find(at(2, 4 + 3 * 99998 + 2) + "more than 100000 entries in lists and mappings"), std::string::npos)
      << message;
}

TEST_P(HostileFile, UnclosedBracket) {
  const std::string message = error_of("x: [1, 2\ny: 3\n");
  EXPECT_NE(message.find(file_.string() + ":"), std::string::npos) << message;
  EXPECT_NE(message.find(": error: invalid YAML: "), std::string::npos) << message;
  EXPECT_NE(message.find("(a '[' is not closed by ']')"), std::string::npos) << message;
}

// A key that is a list is no name (yaml-cpp would read it as empty, or throw from as<string>).
TEST_P(HostileFile, KeyThatIsAList) {
  const std::string message = error_of("[a, b]: 1\n");
  EXPECT_NE(message.find(at(2, 1) + "a key in "), std::string::npos) << message;
  EXPECT_NE(message.find(" must be a name, not a list or mapping"), std::string::npos) << message;
}

TEST_P(HostileFile, DirectoryOrDevice) {
  const std::string dir = dir_.string();
  std::string message = error_at(dir);
  EXPECT_NE(message.find(dir + ": error: '" + dir + "' is a directory, not a " + GetParam().what), std::string::npos)
      << message;
  for (const std::string device : {"/dev/zero", "/dev/null"}) {
    message = error_at(device);
    EXPECT_NE(message.find(device + ": error: '" + device + "' is not a regular file"), std::string::npos) << message;
  }
}

TEST_P(HostileFile, FileTooLarge) {
  {
    std::ofstream out(file_, std::ios::binary);
    out << GetParam().header;
    const std::string line(1023, '#');
    for (int i = 0; i < 17 * 1024; ++i) out << line << '\n';
  }
  const std::string message = error_at(file_.string());
  fs::remove(file_);
  EXPECT_NE(message.find(file_.string() + ": error: '" + file_.string() + "' is larger than 16 MiB, the limit for a " +
                         GetParam().what),
            std::string::npos)
      << message;
}

INSTANTIATE_TEST_SUITE_P(EveryKind, HostileFile, ::testing::Values(kDiagram, kRig, kSweep),
                         [](const auto& instance) { return instance.param.name; });

// Aliases: a diagram bounds them where it expands them (the AliasBomb tests above); rig and
// sweep files are walked whole, aliases expanded, when read.
class HostileAliases : public HostileFile {};

// The overflowing entry is the 9th of a copy of l0 (the walk goes 12347 entries through l0..l3
// and the start of l4, then 7 whole copies of l3 in l4, 8 of l2, 8 of l1, 8 of l0 inside the
// 8th and 9th): an alias's node is placed at its anchor, l0's at 3:7.
TEST_P(HostileAliases, AliasBomb) {
  const std::string message = error_of("bomb:\n" + list_bomb());
  EXPECT_NE(message.find(at(3, 7) + "aliases expand the file to more than 100000 entries"), std::string::npos)
      << message;
}

TEST_P(HostileAliases, AliasInsideItsOwnAnchor) {
  const std::string message = error_of("x: &x {a: 1, b: *x}\n");
  EXPECT_NE(message.find(at(2, 4) + "nesting deeper than 200 levels of lists and mappings (does an alias sit "
                                    "inside its own anchor?)"),
            std::string::npos)
      << message;
}

INSTANTIATE_TEST_SUITE_P(RigAndSweep, HostileAliases, ::testing::Values(kRig, kSweep),
                         [](const auto& instance) { return instance.param.name; });

// Rig values of the wrong shape or size: placed errors (yaml-cpp's conversions threw before,
// and a double beyond int's range was converted regardless).
TEST(HostileYaml, RigValuesOfTheWrongShape) {
  const auto rig_error = [](const std::string& text) {
    try {
      hwio::load_rig_text(text, "rig.yaml");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string transport = "transport: {type: udp, port: 47000}\n";
  std::string message = rig_error("rigflow_rig: [1]\n" + transport);
  EXPECT_NE(message.find("rig.yaml:1:1: error: a rig file starts with 'rigflow_rig: 1'"), std::string::npos) << message;
  message = rig_error("rigflow_rig: 1\n" + transport + "replaces: [[plant]]\n");
  EXPECT_NE(message.find("rig.yaml:3:12: error: 'replaces' must be a list of block names"), std::string::npos) << message;
  message = rig_error("rigflow_rig: 1\ntransport: {type: udp, port: 1e12}\n");
  EXPECT_NE(message.find("rig.yaml:2:30: error: 'port' must be an integer"), std::string::npos) << message;
  message = rig_error("rigflow_rig: 1\n" + transport + "sensors:\n  - {channel: 0, port: \"plant.x[99999999999]\"}\n");
  EXPECT_NE(message.find("rig.yaml:4:24: error: element index 99999999999 is out of range"), std::string::npos)
      << message;
}

// ---------- the command line: exit status 1 and the file named, for every kind ----------

TEST(HostileYaml, DeviceAsTheRigFile) {
  const CommandResult result = run_rigflow("rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig /dev/zero");
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(result.err, "/dev/zero: error: '/dev/zero' is not a regular file\n");
}

TEST(HostileYaml, DirectoryAsTheRigFile) {
  const std::string dir = scratch("rig_dir").string();
  for (const std::string& command : {"rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig " + dir,
                                    "rig-emulator --rig " + dir + " --plant " + source_path("diagrams/rigs/tlip_plant.yaml")}) {
    const CommandResult result = run_rigflow(command);
    EXPECT_EQ(result.exit_code, 1) << command << ": " << result.err;
    EXPECT_EQ(result.err, dir + ": error: '" + dir + "' is a directory, not a rig file\n") << command;
  }
}

TEST(HostileYaml, DeviceAsTheSweepFileOrItsDiagram) {
  CommandResult result = run_rigflow("sweep /dev/zero");
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(result.err, "/dev/zero: error: '/dev/zero' is not a regular file\n");
  const fs::path sweep = scratch("sweep_device") / "sweep.yaml";
  write(sweep, "rigflow_sweep: 1\ndiagram: /dev/zero\nvariables: {k: {list: [1]}}\nmetrics: {e: {events: {}}}\n");
  result = run_rigflow("sweep " + sweep.string() + " --out " + (sweep.parent_path() / "out.csv").string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(result.err, sweep.string() + ":2:10: error: '/dev/zero' is not a regular file\n");
}

}  // namespace
}  // namespace rigflow::testing
