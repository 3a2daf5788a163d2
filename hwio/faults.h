// Faults the rig emulator injects on request (`rigflow rig-emulator --fault SPEC`, docs/rig.md):
// per-frame random faults (drop, corrupt, duplicate), a constant delay, a stuck sensor, and
// faults that come and go in windows (a sensor gap, sensor frames held back past the time-out,
// a link cut), either once at a fixed time or recurring at random, seeded intervals. Everything
// here runs on the emulator's loop thread: no allocation after construction.
#pragma once

#include <cstdint>
#include <string>

namespace rigflow::hwio {

struct FaultSpec {
  double drop = 0;        // probability that a sensor frame is not sent
  double corrupt = 0;     // probability that a sent frame has a byte flipped
  double duplicate = 0;   // probability that a frame is sent twice
  double delay = 0;       // s: every sensor frame leaves this much later
  int stuck_channel = -1; // sensor channel stuck at stuck_value (SI) ...
  double stuck_value = 0;
  double stuck_after = 0;  // ... from this time on (s)
  double cut_after = -1;   // s: the link goes dead (nothing sent or received) from then on ...
  double cut_length = 0;   // ... for this long (0: for ever)
  double cut_every = 0;    // s: mean interval between random cuts of cut_length (0: none)
  double gap_at = -1, gap_length = 0;  // s: no sensor frame is sent in [gap_at, gap_at + gap_length)
  double hold_every = 0;   // s: mean interval between random holds: sensor frames are held back ...
  double hold_length = 0;  // ... for this long, then sent all at once (late)
  std::uint64_t seed = 1;
};

// "drop=0.1,corrupt=0.01,delay=20ms,stuck=1:0.5@2,cut=3:1,delay-every=20:0.3,seed=7".
// Throws UserError naming the bad item.
FaultSpec parse_faults(const std::string& text);

// xorshift64: cheap, allocation-free, and the same sequence for the same seed.
class FaultRandom {
 public:
  explicit FaultRandom(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 1) {}
  std::uint64_t next();
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  bool chance(double probability) { return probability > 0 && uniform() < probability; }

 private:
  std::uint64_t state_;
};

// A fault that is on during windows of time: once, [at, at + length) (length 0: for ever),
// or recurring, each window `length` long and the quiet time before it exponentially
// distributed with mean `every` (so no two windows overlap: one at a time).
class FaultWindow {
 public:
  FaultWindow() = default;
  static FaultWindow once(double at, double length);
  static FaultWindow recurring(double every, double length);
  // Whether the fault is on at `time`; times must not decrease from call to call.
  bool active(double time, FaultRandom& random);
  bool enabled() const { return kind_ != Kind::kNone; }
  long windows_begun() const { return begun_; }
  double end() const { return end_; }  // of the current (or last) window

 private:
  enum class Kind { kNone, kOnce, kRecurring };
  Kind kind_ = Kind::kNone;
  double every_ = 0, length_ = 0;
  double start_ = -1, end_ = -1;
  bool on_ = false, scheduled_ = false;
  long begun_ = 0;
};

}  // namespace rigflow::hwio
