// A one-line progress bar with rate and time to go, for long runs and sweeps:
//
//   sweep [##########--------------]  42%  420/1000 runs  35.2 runs/s  ETA 16 s
//
// Drawn on stderr only when stderr is a terminal, and only once the work has taken longer
// than `delay` (quick runs stay silent); redrawn at most ten times a second; finish() clears
// the line. Not thread-safe: callers serialise update() (the sweep runner holds its lock).
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace rigflow {

class ProgressBar {
 public:
  struct Options {
    double delay = 1.0;           // seconds before the bar first appears
    std::FILE* stream = stderr;
    bool force = false;           // draw even if `stream` is not a terminal (tests)
    std::function<double()> clock;  // seconds; default: a steady clock
  };

  // `unit` names what `total` counts ("runs", "s" of simulated time).
  ProgressBar(std::string label, double total, std::string unit, Options options);
  ProgressBar(std::string label, double total, std::string unit);
  ~ProgressBar();  // finish()
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(double done);
  void set_total(double total) { total_ = total; }
  void finish();
  bool enabled() const { return enabled_; }  // would draw at all (a terminal, or forced)

  // The text of the line for `done` after `elapsed` seconds (no carriage return).
  std::string line(double done, double elapsed) const;

 private:
  double now() const;

  std::string label_, unit_;
  double total_;
  Options options_;
  bool enabled_ = false, shown_ = false;
  double start_ = 0, last_draw_ = -1;
  size_t last_width_ = 0;
};

}  // namespace rigflow
