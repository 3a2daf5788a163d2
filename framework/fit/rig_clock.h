// An rt log seen on the rig's clock. The host and the rig tick with separate clocks of the same
// nominal period, so now and then the host reads a sensor frame twice (it ticked before the next
// frame arrived) or misses one (two arrived between its ticks). On the host's rows the sensor
// samples then slip by a period, a timing error the fit's model does not have. The sensor
// frames carry the rig's sequence number (`rig.sequence`, one per rig tick), which restores the
// rig's time base:
//   - row m of the result is rig tick m: its sensor values are those of frame m as the host
//     first read it, or, for a frame the host never read, not compared (`received` 0);
//   - its other columns (the applied commands) are those of the host row whose command the rig
//     applied at tick m + 1, so a command's delay in rows means the same as on the host's rows:
//     * where the rig says which command it applied (the sensors frames' applied-command field,
//       logged as `rig.applied` beside the host's own `rig.command_sequence`,
//       docs/rig-protocol.md), the row that sent that command, as frame m + 1 names it;
//     * otherwise (a rig that does not send the field, a frame the host never read, a command
//       sent before the log began) the last host row that had read a frame up to m: the rig
//       applies the latest command it has at its tick, assumed to be that one. A command that
//       arrives after the tick that should have applied it breaks this assumption unseen;
//   - where the host read one frame three times or more (no frame for two periods or longer:
//     the rig, or the link, stalled), the time between that frame and the next is not known:
//     a segment of the fit ends there and the next starts at the next frame (`breaks`).
// Where the frames also carry the rig's tick (`rig.tick`, docs/rig-protocol.md, "The rig's
// tick"), the rows are the rig's ticks themselves, the periods a late tick of the rig skipped
// included, and nothing about the time is assumed (on_rig_ticks, rig_ticks.cc):
//   - row m is rig tick m; a tick at which the rig made no frame is not compared, and neither is
//     the frame of a late tick that covered several periods: what its sensors hold depends on the
//     rig's pipeline (the emulator's delay-1 sensor blocks hold the sample of its previous tick,
//     the one before the skipped periods); the frame after it is compared again;
//   - the command in force at a tick the rig skipped is the one it applied at its last tick
//     before, which that tick's frame names: over a gap the rig holds its actuators;
//   - no segment ends at a stall: its length is known.
// In both cases a row whose command the rig does not name, in a log where it names the others
// (a frame the host never read), is listed in `assumed`: the fit starts a new segment where that
// command's effect begins, so no compared row depends on an assumed command.
#pragma once

#include <string>
#include <vector>

#include "framework/fit/fit_data.h"

namespace rigflow::fit {

struct RigClockLog {
  FitData data;                // one row per rig tick, times t0 + (m - m0) period
  std::vector<char> received;  // per row: 1 if the host read that tick's frame
  int repeated = 0;            // host rows that re-read the frame of the row before
  int missed = 0;              // rig ticks whose frame the host never used
  std::vector<int> breaks;     // rows that start a new segment: the first frame after a stall
  int said = 0;                // rig ticks whose applied command the log names
  int late = 0;                // ... of which the command was not the one assumed without it
  std::vector<int> assumed;    // rows whose command the log does not name, where it names others
  bool on_ticks = false;       // the rows are the rig's ticks (the log has rig.tick)
  int skipped = 0;             // with rig.tick: rig ticks at which the rig made no frame
  int late_frames = 0;         // ... and frames read but not compared: of a late tick (or after one)
};

// `sensor_columns` are the indices of the columns read from the frame; the column
// `rig.sequence` (16 bits, wrapping) must exist; `rig.applied` and `rig.command_sequence` are
// used where both exist (-1 in rig.applied: not said). `period` is the rig's tick (its rig
// file's period); 0: the log's mean row spacing, which is longer than the rig's tick when the
// host skipped periods (its rows are fewer than the rig's ticks over the same time).
// A log with the column rig.tick (not -1) is put on the rig's ticks (on_rig_ticks).
RigClockLog on_rig_clock(const FitData& log, const std::vector<int>& sensor_columns, double period = 0);

// The rows on the rig's ticks, by the column `rig.tick`; rows with -1 there (frames without the
// field) are refused at their line.
RigClockLog on_rig_ticks(const FitData& log, const std::vector<int>& sensor_columns, double period);

namespace rig_clock_detail {
// Counter values unwrapped from `bits` bits: each step taken modulo 2^bits into -2^(bits-1)..
std::vector<long long> unwrapped(const std::vector<double>& values, int bits);
// Per host row: the row that sent the command the frame read at that row says the rig applied,
// or -1 where the log does not say.
std::vector<int> applied_rows(const FitData& log);
// Whether the log names any applied command (rig.applied >= 0 somewhere, rig.command_sequence).
bool names_applied(const FitData& log);
}  // namespace rig_clock_detail

}  // namespace rigflow::fit
