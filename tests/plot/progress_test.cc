// The progress bar: silent off a terminal and before its delay, and what its line says.
#include "framework/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace rigflow {
namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buffer[256];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  return text;
}

TEST(ProgressBar, QuietWhenTheStreamIsNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  double now = 0;
  {
    ProgressBar::Options o;
    o.stream = f;
    o.delay = 0;
    o.clock = [&] { return now; };
    ProgressBar bar("sweep", 10, "runs", o);
    EXPECT_FALSE(bar.enabled());
    for (int i = 1; i <= 10; ++i) now = i, bar.update(i);
  }
  EXPECT_EQ(contents(f), "");
  std::fclose(f);
}

TEST(ProgressBar, WaitsForItsDelayThenShowsRateAndEta) {
  std::FILE* f = std::tmpfile();
  double now = 100;
  ProgressBar::Options o;
  o.stream = f;
  o.force = true;
  o.delay = 1.0;
  o.clock = [&] { return now; };
  ProgressBar bar("run", 6, "s", o);
  now = 100.5;
  bar.update(1.5);  // within the delay: nothing
  EXPECT_EQ(contents(f), "");
  now = 102;  // 2 s for 3 of 6 simulated seconds: 1.5 s/s, 2 s to go
  bar.update(3);
  const std::string text = contents(f);
  EXPECT_NE(text.find("run ["), std::string::npos) << text;
  EXPECT_NE(text.find(" 50%"), std::string::npos) << text;
  EXPECT_NE(text.find("3/6 s"), std::string::npos) << text;
  EXPECT_NE(text.find("1.5 s/s"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA 2 s"), std::string::npos) << text;
  bar.finish();  // the line is wiped: it ends with a carriage return
  EXPECT_EQ(contents(f).back(), '\r');
  std::fclose(f);
}

TEST(ProgressBar, LineForAHalfDoneSweep) {
  ProgressBar::Options o;
  o.force = true;
  ProgressBar bar("sweep", 1000, "runs", o);
  // 420 runs in 12 s: 35 runs/s, 580 to go -> 16.57 s, shown rounded up
  const std::string line = bar.line(420, 12);
  EXPECT_NE(line.find("[##########--------------]"), std::string::npos) << line;  // 42 % of 24 cells
  EXPECT_NE(line.find("420/1000 runs"), std::string::npos) << line;
  EXPECT_NE(line.find("35 runs/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 17 s"), std::string::npos) << line;
  EXPECT_NE(bar.line(1, 3700).find("ETA"), std::string::npos);
}

}  // namespace
}  // namespace rigflow
