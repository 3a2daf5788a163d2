// `rigflow trim FILE --block BIKE --turn-radius R --speed V`: the optimal-posture steady turn of
// a bicycle block (paper 002, Fig. 2, steps 1-3) and its linearisation, optionally with the
// posture sweep of Figs. 4-5 as CSV. See framework/control/steady_turn.h and docs/bicycle.md.
#pragma once

#include <cmath>
#include <string>

namespace rigflow::cli {

struct TurnTrimOptions {
  std::string file, block, sweep_file;
  double radius = std::nan("");  // m, positive turns right
  double speed = std::nan(""), wheel_rate = std::nan("");  // exactly one of the two
  double lean_step_degrees = 0.5;                          // of the sign-change search
  double sweep_to_degrees = 40, sweep_step_degrees = 1;
  bool json = false;
};

// Prints the turn (and writes the sweep); throws UserError for bad options or no turn.
int run_turn_trim(const TurnTrimOptions& options);

// The sweep's CSV header, one self-explaining column name (with its unit) per column.
const char* turn_sweep_header();

}  // namespace rigflow::cli
