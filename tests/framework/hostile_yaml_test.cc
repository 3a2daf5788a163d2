// Hostile diagram files: each gets a placed error (FILE:LINE:COL: error: ...) quickly,
// never a crash, a hang or unbounded memory.
#include <chrono>
#include <filesystem>
#include <fstream>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

namespace fs = std::filesystem;

// The error loading `yaml` gives, asserting it took less than `seconds`.
std::string timed_error(const std::string& yaml, double seconds = 5) {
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
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5);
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

}  // namespace
}  // namespace rigflow::testing
