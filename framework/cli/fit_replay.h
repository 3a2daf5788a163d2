// `rigflow fit --inputs replay`: the commands that drive the fitted block recomputed by replaying
// the controller of DIAGRAM on each rt log's sensor values (as `rigflow replay` does, through
// the same envelope), instead of the commands the log recorded.
#pragma once

#include <string>

#include "framework/cli/fit_experiments.h"
#include "framework/fit/fit_data.h"

namespace rigflow::cli {

// Replaces the log's `rig.command.*` columns with the replayed commands; rows after a tick whose
// inputs the rig run lost are dropped. `rigs`: where the log's rig file is read.
void replay_commands(const std::string& diagram, RtLogRigs& rigs, fit::FitData& data);

}  // namespace rigflow::cli
