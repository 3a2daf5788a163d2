// An rt log put on the rig's ticks by the tick its sensors frames carry (rig_clock.h).
#include <algorithm>

#include "framework/error.h"
#include "framework/fit/rig_clock.h"

namespace rigflow::fit {

namespace rig_ticks {

// A frame the host read: its sequence number and rig tick (both unwrapped) and the host row that
// first read it.
struct ReadFrame {
  long long sequence, tick;
  int row;
};

// The frames as the host first read them, in order; refuses a tick column that is not said (-1)
// or that does not advance by at least one per frame made (a rig that restarted, or a bad log).
std::vector<ReadFrame> read_frames(const FitData& log, int tick_column, int sequence_column) {
  const std::vector<double>& said = log.columns[tick_column];
  for (int k = 0; k < log.rows(); ++k)
    if (said[k] < 0)
      throw UserError(SourceLocation{log.path, log.lines[k], 1},
                      "rig.tick is -1 (a frame without the rig's tick) in a log whose first frame carries it");
  const std::vector<long long> sequence = rig_clock_detail::unwrapped(log.columns[sequence_column], 16),
                               tick = rig_clock_detail::unwrapped(said, 32);
  std::vector<ReadFrame> frames;
  for (int k = 0; k < log.rows(); ++k) {
    if (!frames.empty() && sequence[k] == frames.back().sequence) continue;  // read again
    if (!frames.empty() && tick[k] - frames.back().tick < sequence[k] - frames.back().sequence)
      throw UserError(SourceLocation{log.path, log.lines[k], 1},
                      "rig.tick advances by " + std::to_string(tick[k] - frames.back().tick) + " over " +
                          std::to_string(sequence[k] - frames.back().sequence) +
                          " frame(s): a rig makes at most one frame a tick (did it restart?)");
    frames.push_back({sequence[k], tick[k], k});
  }
  return frames;
}

// Whether every frame made between read frames a and b (b = a + 1) was made one tick after the
// one before: then none of those ticks was late.
bool one_tick_apart(const ReadFrame& a, const ReadFrame& b) { return b.tick - a.tick == b.sequence - a.sequence; }

}  // namespace rig_ticks

RigClockLog on_rig_ticks(const FitData& log, const std::vector<int>& sensor_columns, double rig_period) {
  using rig_ticks::ReadFrame;
  const int sequence_column = log.required_column("rig.sequence", "the rig's clock (the sensor frames' sequence numbers)");
  const int rows = log.rows();
  if (rows < 2) throw UserError(SourceLocation{log.path, log.header_line, 1}, "the rt log has fewer than two rows");
  const std::vector<ReadFrame> frames = rig_ticks::read_frames(log, log.column("rig.tick"), sequence_column);
  const long long first = frames.front().tick;
  const int ticks = static_cast<int>(frames.back().tick - first) + 1;
  if (frames.size() < 2)
    throw UserError(SourceLocation{log.path, log.lines.back(), 1}, "the rt log read only one sensors frame");
  if (ticks > 100 * rows)
    throw UserError(SourceLocation{log.path, log.lines[frames.back().row], 1},
                    "rig.tick spans " + std::to_string(ticks) + " ticks in " + std::to_string(rows) + " rows");
  const double period = rig_period > 0 ? rig_period : (log.time.back() - log.time.front()) / (ticks - 1);

  RigClockLog out;
  out.on_ticks = true;
  out.data.path = log.path;
  out.data.meta = log.meta;
  out.data.meta_lines = log.meta_lines;
  out.data.names = log.names;
  out.data.header_line = log.header_line;
  out.data.columns.assign(log.columns.size(), std::vector<double>(ticks));
  out.received.assign(ticks, 0);
  std::vector<char> is_sensor(log.columns.size(), 0);
  for (const int c : sensor_columns) is_sensor[c] = 1;

  // Per rig tick: the read frame made at it (-1: none read), and the last read frame at or before it.
  std::vector<int> frame_at(ticks, -1), last_frame(ticks, 0);
  for (std::size_t f = 0; f < frames.size(); ++f) frame_at[frames[f].tick - first] = static_cast<int>(f);
  for (int m = 0, f = 0; m < ticks; ++m) {
    if (frame_at[m] >= 0) f = frame_at[m];
    last_frame[m] = f;
  }
  for (std::size_t f = 1; f < frames.size(); ++f) {
    out.missed += static_cast<int>(frames[f].sequence - frames[f - 1].sequence - 1);
    out.skipped += static_cast<int>(frames[f].tick - frames[f - 1].tick - (frames[f].sequence - frames[f - 1].sequence));
  }
  const std::vector<int> applied = rig_clock_detail::applied_rows(log);
  const bool names = rig_clock_detail::names_applied(log);

  for (int m = 0; m < ticks; ++m) {
    // Its sensors: a frame whose rig made the frame before it one tick earlier.
    const int f = frame_at[m];
    const bool compared = f >= 0 && (f == 0 || rig_ticks::one_tick_apart(frames[f - 1], frames[f]));
    if (f > 0 && !compared) ++out.late_frames;
    out.received[m] = compared ? 1 : 0;
    // Its command: the one in force from tick m + 1 on, which the rig applied at its last tick up
    // to m + 1. That tick's frame names it where the host read the frame and, between read
    // frames, where the rig made no frame in between (it skipped those ticks).
    const int j = std::min(m + 1, ticks - 1), g = last_frame[j];
    const bool made_at_g =
        frames[g].tick - first == j ||
        (static_cast<std::size_t>(g + 1) < frames.size() && frames[g + 1].sequence == frames[g].sequence + 1);
    const int said = m + 1 < ticks && made_at_g ? applied[frames[g].row] : -1;
    // Without the rig's word: the command computed from the last frame read before the tick that
    // applied it (before tick m + 1 where that tick is not known).
    const long long applying = made_at_g ? frames[g].tick - first : m + 1;
    const int assumed = frames[last_frame[std::max<long long>(0, applying - 1)]].row;
    const int command_row = said >= 0 ? said : assumed;
    if (said >= 0) ++out.said;
    if (said >= 0 && said != assumed) ++out.late;
    if (said < 0 && names && m + 1 < ticks) out.assumed.push_back(m);
    out.data.time.push_back(log.time.front() + m * period);
    out.data.lines.push_back(log.lines[f >= 0 ? frames[f].row : frames[last_frame[m]].row]);
    for (std::size_t c = 0; c < log.columns.size(); ++c) {
      // A tick without a frame: its sensor values are not compared; the last frame's stand in.
      const int from = is_sensor[c] ? frames[f >= 0 ? f : last_frame[m]].row : command_row;
      out.data.columns[c][m] = log.columns[c][from];
    }
  }
  for (int k = 1; k < rows; ++k)
    if (log.columns[sequence_column][k] == log.columns[sequence_column][k - 1]) ++out.repeated;
  if (out.data.column("t") >= 0) out.data.columns[out.data.column("t")] = out.data.time;
  return out;
}

}  // namespace rigflow::fit
