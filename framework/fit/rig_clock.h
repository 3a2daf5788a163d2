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
};

// `sensor_columns` are the indices of the columns read from the frame; the column
// `rig.sequence` (16 bits, wrapping) must exist; `rig.applied` and `rig.command_sequence` are
// used where both exist (-1 in rig.applied: not said). `period` is the rig's tick (its rig
// file's period); 0: the log's mean row spacing, which is longer than the rig's tick when the
// host skipped periods (its rows are fewer than the rig's ticks over the same time).
RigClockLog on_rig_clock(const FitData& log, const std::vector<int>& sensor_columns, double period = 0);

}  // namespace rigflow::fit
