#include "framework/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace rigflow {

namespace {

std::string compact(double value) {
  char text[32];
  if (value == std::floor(value) && std::abs(value) < 1e9) {
    std::snprintf(text, sizeof text, "%.0f", value);
  } else {
    std::snprintf(text, sizeof text, "%.3g", value);
  }
  return text;
}

std::string duration(double seconds) {
  char text[32];
  if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.0f s", std::ceil(seconds));
  } else if (seconds < 3600) {
    std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(seconds / 60), static_cast<int>(seconds) % 60);
  } else {
    std::snprintf(text, sizeof text, "%d h %02d min", static_cast<int>(seconds / 3600),
                  static_cast<int>(seconds / 60) % 60);
  }
  return text;
}

}  // namespace

ProgressBar::ProgressBar(std::string label, double total, std::string unit, Options options)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), options_(std::move(options)) {
  enabled_ = options_.force || (options_.stream && ::isatty(::fileno(options_.stream)));
  start_ = now();
}

ProgressBar::ProgressBar(std::string label, double total, std::string unit)
    : ProgressBar(std::move(label), total, std::move(unit), Options{}) {}

ProgressBar::~ProgressBar() { finish(); }

double ProgressBar::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ProgressBar::line(double done, double elapsed) const {
  const double fraction = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 0.0;
  const int cells = 24, filled = static_cast<int>(fraction * cells);
  std::string text = label_ + " [" + std::string(filled, '#') + std::string(cells - filled, '-') + "] ";
  char percent[16];
  std::snprintf(percent, sizeof percent, "%3.0f%%", 100 * fraction);
  text += percent;
  text += "  " + compact(done) + "/" + compact(total_) + " " + unit_;
  if (elapsed > 0 && done > 0) {
    const double rate = done / elapsed;
    char r[48];
    std::snprintf(r, sizeof r, "  %.3g %s/s", rate, unit_.c_str());
    text += r;
    text += "  ETA " + duration(std::max(0.0, total_ - done) / rate);
  }
  return text;
}

void ProgressBar::update(double done) {
  if (!enabled_) return;
  const double t = now(), elapsed = t - start_;
  if (elapsed < options_.delay) return;
  if (shown_ && t - last_draw_ < 0.1 && done < total_) return;
  const std::string text = line(done, elapsed);
  const size_t pad = last_width_ > text.size() ? last_width_ - text.size() : 0;
  std::fprintf(options_.stream, "\r%s%s", text.c_str(), std::string(pad, ' ').c_str());
  std::fflush(options_.stream);
  last_width_ = text.size();
  last_draw_ = t;
  shown_ = true;
}

void ProgressBar::finish() {
  if (!shown_) return;
  std::fprintf(options_.stream, "\r%s\r", std::string(last_width_, ' ').c_str());
  std::fflush(options_.stream);
  shown_ = false;
}

}  // namespace rigflow
