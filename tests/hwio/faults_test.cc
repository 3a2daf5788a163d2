// The emulator's fault injection (hwio/faults.h): the --fault grammar and its errors, the
// seeded random source, and fault windows (once, and recurring at random intervals).
#include "hwio/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/error.h"

namespace rigflow::hwio {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_faults(text);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(Faults, ParsesEveryKind) {
  const FaultSpec f = parse_faults("drop=0.01,corrupt=1e-3,duplicate=0.5,delay=20 ms,delay-every=20:0.3,"
                                   "cut=4:1.5,gap=1:0.2,stuck=1:0.5@2,seed=7");
  EXPECT_DOUBLE_EQ(f.drop, 0.01);
  EXPECT_DOUBLE_EQ(f.corrupt, 1e-3);
  EXPECT_DOUBLE_EQ(f.duplicate, 0.5);
  EXPECT_DOUBLE_EQ(f.delay, 0.02);
  EXPECT_DOUBLE_EQ(f.hold_every, 20);
  EXPECT_DOUBLE_EQ(f.hold_length, 0.3);
  EXPECT_DOUBLE_EQ(f.cut_after, 4);
  EXPECT_DOUBLE_EQ(f.cut_length, 1.5);
  EXPECT_DOUBLE_EQ(f.gap_at, 1);
  EXPECT_DOUBLE_EQ(f.gap_length, 0.2);
  EXPECT_EQ(f.stuck_channel, 1);
  EXPECT_DOUBLE_EQ(f.stuck_value, 0.5);
  EXPECT_DOUBLE_EQ(f.stuck_after, 2);
  EXPECT_EQ(f.seed, 7u);
  const FaultSpec permanent = parse_faults("cut=3");
  EXPECT_DOUBLE_EQ(permanent.cut_after, 3);
  EXPECT_DOUBLE_EQ(permanent.cut_length, 0);  // for ever
  const FaultSpec random_cuts = parse_faults("cut-every=60:1");
  EXPECT_DOUBLE_EQ(random_cuts.cut_every, 60);
  EXPECT_DOUBLE_EQ(random_cuts.cut_length, 1);
}

TEST(Faults, RefusesBadItemsWithAClearError) {
  EXPECT_NE(error_of("dorp=0.1").find("unknown fault 'dorp'"), std::string::npos) << error_of("dorp=0.1");
  EXPECT_NE(error_of("dorp=0.1").find("drop"), std::string::npos);  // did you mean
  EXPECT_NE(error_of("drop").find("not key=value"), std::string::npos);
  EXPECT_NE(error_of("drop=1.5").find("probability"), std::string::npos);
  EXPECT_NE(error_of("corrupt=-0.1").find("probability"), std::string::npos);
  EXPECT_NE(error_of("delay-every=20").find("delay-every=MEAN:LENGTH"), std::string::npos);
  EXPECT_NE(error_of("delay-every=0:0.3").find("positive"), std::string::npos);
  EXPECT_NE(error_of("cut-every=10:0").find("positive"), std::string::npos);
  EXPECT_NE(error_of("cut=2:0").find("positive LENGTH"), std::string::npos);
  EXPECT_NE(error_of("cut=2,cut-every=10:1").find("not both"), std::string::npos);
  EXPECT_NE(error_of("seed=-1").find("non-negative integer"), std::string::npos);
  EXPECT_NE(error_of("seed=1.5").find("non-negative integer"), std::string::npos);
  EXPECT_NE(error_of("delay=-1").find("negative"), std::string::npos);
}

TEST(Faults, RandomIsSeededAndChanceHasItsFrequency) {
  FaultRandom a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    differs = differs || x != c.next();
  }
  EXPECT_TRUE(differs);
  // 200000 draws at p = 0.01: the count is binomial, standard deviation ~44.5; allow 5 sigma.
  FaultRandom r(1);
  int hits = 0;
  for (int i = 0; i < 200000; ++i) hits += r.chance(0.01) ? 1 : 0;
  EXPECT_NEAR(hits, 2000, 5 * std::sqrt(200000 * 0.01 * 0.99));
  EXPECT_FALSE(r.chance(0.0));
}

TEST(Faults, OnceWindowIsOnExactlyInItsInterval) {
  FaultRandom random(1);
  FaultWindow window = FaultWindow::once(2.0, 0.5);
  EXPECT_TRUE(window.enabled());
  EXPECT_FALSE(FaultWindow().enabled());
  int on = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-3;
    const bool active = window.active(t, random);
    EXPECT_EQ(active, t >= 2.0 && t < 2.5) << t;
    on += active;
  }
  EXPECT_NEAR(on, 500, 1);  // the edges fall on sample times
  EXPECT_EQ(window.windows_begun(), 1);
  FaultWindow forever = FaultWindow::once(1.0, 0);
  EXPECT_FALSE(forever.active(0.5, random));
  EXPECT_TRUE(forever.active(1.0, random));
  EXPECT_TRUE(forever.active(1e6, random));
}

TEST(Faults, RecurringWindowsDoNotOverlapAndComeAtTheMeanInterval) {
  // Mean quiet time 2 s, windows 0.3 s long, sampled at 1 kHz for 2000 s: about 870 windows.
  // The quiet times are exponential: their mean over n windows has a standard deviation of
  // 2 / sqrt(n), so 5 sigma is ~0.34 s.
  FaultRandom random(11);
  FaultWindow window = FaultWindow::recurring(2.0, 0.3);
  bool previous = false;
  double opened = 0, closed = 0, quiet_total = 0;
  std::vector<double> lengths;
  int quiet_count = 0;
  for (long k = 0; k <= 2000000; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const bool active = window.active(t, random);
    if (active && !previous) {
      opened = t;
      quiet_total += t - closed;
      ++quiet_count;
    }
    if (!active && previous) {
      closed = t;
      lengths.push_back(t - opened);
    }
    previous = active;
  }
  ASSERT_GT(quiet_count, 700);
  EXPECT_EQ(window.windows_begun(), quiet_count);
  for (double length : lengths) EXPECT_NEAR(length, 0.3, 1.5e-3);  // one sample either side
  EXPECT_NEAR(quiet_total / quiet_count, 2.0, 5 * 2.0 / std::sqrt(quiet_count));
}

TEST(Faults, ARecurringWindowIsNeverSkippedByAStalledCaller) {
  FaultRandom random(3);
  FaultWindow window = FaultWindow::recurring(1.0, 0.1);
  window.active(0.0, random);
  // The caller stalls for 100 s: the window due in between opens when it is next called.
  EXPECT_TRUE(window.active(100.0, random));
  EXPECT_EQ(window.windows_begun(), 1);
  EXPECT_TRUE(window.active(100.05, random));
  EXPECT_FALSE(window.active(100.1, random));
}

}  // namespace
}  // namespace rigflow::hwio
