// What the loopback tests (real `rigflow rt` and `rigflow rig-emulator` processes on
// 127.0.0.1) share: reading CSV logs, starting processes, and rig files with ports and
// pseudo-terminal paths of their own, so tests running at the same time never meet.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/csv_table.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {

// Starts `rigflow ARGS` in the background (stdout to `output`, stderr to `output`.err).
inline pid_t spawn_rigflow(const std::vector<std::string>& arguments, const std::string& output) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = RIGFLOW_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = arguments;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(output.c_str(), "w", stdout) || !freopen((output + ".err").c_str(), "w", stderr)) _exit(126);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Exit status, or -signal if the process was killed by one.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}


class RigLoopback : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() / ("rigflow_rig_" + std::to_string(getpid()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  // A copy of the rig file `relative` (in the source tree) in this test's directory, with UDP
  // ports and the pseudo-terminal path made unique to this process: ctest runs tests of this
  // binary in parallel, and other builds may run theirs on the same machine.
  std::string private_rig(const std::string& relative) {
    std::string text = file_text(source_path(relative));
    const int base = 20000 + static_cast<int>(getpid() % 20000) * 2;
    text = std::regex_replace(text, std::regex(R"(\bport: \d+)"), "port: " + std::to_string(base));
    text = std::regex_replace(text, std::regex(R"(\bhost_port: \d+)"), "host_port: " + std::to_string(base + 1));
    pseudo_terminal_ = path("pty");
    text = std::regex_replace(text, std::regex(R"(device: \S+?([,}]))"), "device: " + pseudo_terminal_ + "$1");
    const std::string copy = path(std::filesystem::path(relative).filename().string());
    std::ofstream(copy) << text;
    return copy;
  }
  const std::string& pseudo_terminal() const { return pseudo_terminal_; }

  std::filesystem::path directory_;
  std::string pseudo_terminal_;
};

}  // namespace rigflow::testing
