#include "framework/fit/rig_clock.h"

#include <algorithm>

#include "framework/error.h"

namespace rigflow::fit {

namespace rig_clock_detail {

std::vector<long long> unwrapped(const std::vector<double>& values, int bits) {
  const long long modulus = 1LL << bits, half = modulus / 2;
  std::vector<long long> out(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k == 0) {
      out[k] = static_cast<long long>(values[k]);
      continue;
    }
    long long step = (static_cast<long long>(values[k]) - static_cast<long long>(values[k - 1])) & (modulus - 1);
    if (step >= half) step -= modulus;
    out[k] = out[k - 1] + step;
  }
  return out;
}

// The command was sent before the frame was read: the latest earlier row whose command frame has
// the 16-bit sequence number the frame names.
std::vector<int> applied_rows(const FitData& log) {
  const int rows = log.rows();
  std::vector<int> out(rows, -1);
  const int applied_column = log.column("rig.applied"), sent_column = log.column("rig.command_sequence");
  if (applied_column < 0 || sent_column < 0) return out;
  const std::vector<long long> sent = unwrapped(log.columns[sent_column], 16);
  for (int k = 0; k < rows; ++k) {
    const double applied = log.columns[applied_column][k];
    if (applied < 0) continue;
    const long long back = (sent[k] - static_cast<long long>(applied)) & 0xFFFF;  // commands sent since
    if (back == 0) continue;  // this row's own command: not yet sent when the frame was made
    const auto begin = sent.begin(), end = sent.begin() + k;
    const auto at = std::lower_bound(begin, end, sent[k] - back);
    if (at != end && *at == sent[k] - back) out[k] = static_cast<int>(at - begin);
  }
  return out;
}

bool names_applied(const FitData& log) {
  const int applied_column = log.column("rig.applied");
  if (applied_column < 0 || log.column("rig.command_sequence") < 0) return false;
  const auto& applied = log.columns[applied_column];
  return std::any_of(applied.begin(), applied.end(), [](double a) { return a >= 0; });
}

}  // namespace rig_clock_detail

namespace {

using rig_clock_detail::applied_rows;

// A frame read this many times more than once: no new frame for two periods, more than the
// clocks' slipping past each other (one re-read) explains.
constexpr int kStallRereads = 2;

}  // namespace

RigClockLog on_rig_clock(const FitData& log, const std::vector<int>& sensor_columns, double rig_period) {
  const int sequence_column = log.required_column("rig.sequence", "the rig's clock (the sensor frames' sequence numbers)");
  const int tick_column = log.column("rig.tick");
  if (tick_column >= 0 && !log.columns[tick_column].empty() && log.columns[tick_column].front() >= 0)
    return on_rig_ticks(log, sensor_columns, rig_period);
  const std::vector<long long> tick = rig_clock_detail::unwrapped(log.columns[sequence_column], 16);
  const int rows = log.rows();
  if (rows < 2) throw UserError(SourceLocation{log.path, log.header_line, 1}, "the rt log has fewer than two rows");
  const double period = rig_period > 0 ? rig_period : (log.time.back() - log.time.front()) / (rows - 1);
  const long long first = tick.front(), last = *std::max_element(tick.begin(), tick.end());

  RigClockLog out;
  out.data.path = log.path;
  out.data.meta = log.meta;
  out.data.meta_lines = log.meta_lines;
  out.data.names = log.names;
  out.data.header_line = log.header_line;
  const int ticks = static_cast<int>(last - first) + 1;
  out.data.columns.assign(log.columns.size(), std::vector<double>(ticks));
  out.received.assign(ticks, 0);
  std::vector<char> is_sensor(log.columns.size(), 0);
  for (const int c : sensor_columns) is_sensor[c] = 1;

  // Per rig tick: the host row that first read its frame (-1: never), and the last host row
  // whose frame is at or before it.
  std::vector<int> first_reading(ticks, -1), last_row(ticks, 0);
  int row = 0;
  for (int m = 0; m < ticks; ++m) {
    const long long wanted = first + m;
    while (row + 1 < rows && tick[row + 1] <= wanted) {
      ++row;
      if (tick[row] == wanted && first_reading[m] < 0 && tick[row - 1] != wanted) first_reading[m] = row;
    }
    if (m == 0) first_reading[m] = 0;
    last_row[m] = row;
  }
  const std::vector<int> applied = applied_rows(log);
  const bool names = rig_clock_detail::names_applied(log);
  for (int m = 0; m < ticks; ++m) {
    const int reading = first_reading[m];
    // The command in effect after tick m: the one the rig says it applied at tick m + 1.
    const int next = m + 1 < ticks ? first_reading[m + 1] : -1;
    const int said = next >= 0 ? applied[next] : -1;
    if (said >= 0) ++out.said;
    if (said >= 0 && said != last_row[m]) ++out.late;
    if (said < 0 && names && m + 1 < ticks) out.assumed.push_back(m);
    const int command_row = said >= 0 ? said : last_row[m];
    out.received[m] = reading >= 0;
    out.data.time.push_back(log.time.front() + m * period);
    out.data.lines.push_back(log.lines[reading >= 0 ? reading : last_row[m]]);
    for (std::size_t c = 0; c < log.columns.size(); ++c) {
      // A frame never read: its sensor values are not compared; the row before's stand in.
      const int from = is_sensor[c] ? reading : command_row;
      out.data.columns[c][m] = from >= 0 ? log.columns[c][from] : (m > 0 ? out.data.columns[c][m - 1] : 0.0);
    }
    if (!out.received[m]) ++out.missed;
  }
  int run = 0;  // consecutive re-reads of one frame
  for (int k = 1; k < rows; ++k) {
    if (tick[k] == tick[k - 1]) {
      ++out.repeated;
      ++run;
      continue;
    }
    if (run >= kStallRereads && tick[k] > first) out.breaks.push_back(static_cast<int>(tick[k] - first));
    run = 0;
  }
  if (out.data.column("t") >= 0) out.data.columns[out.data.column("t")] = out.data.time;
  return out;
}

}  // namespace rigflow::fit
