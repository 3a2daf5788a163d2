// `rigflow fit --inputs replay`: the commands that drive the fitted block recomputed by replaying
// the controller of DIAGRAM on each rt log's sensor values (as `rigflow replay` does, through
// the same envelope), instead of the commands the log recorded.
#pragma once

#include <string>

#include "framework/fit/fit_data.h"

namespace rigflow::cli {

// Replaces the log's `rig.command.*` columns with the replayed commands; rows after a tick whose
// inputs the rig run lost are dropped. `rig`: the rig file ("" : the one the log names).
void replay_commands(const std::string& diagram, const std::string& rig, fit::FitData& data);

}  // namespace rigflow::cli
