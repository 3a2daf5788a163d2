// `rigflow fit`: which logged columns drive the fitted block and which it must reproduce.
//   rt log (its `# rig:` line names the rig file): the rig's replaced block is the model; its
//     actuator inputs are driven by the logged applied commands `rig.command.NAME` (after the
//     envelope, held over each period) and its sensor ports are compared with `rig.sensor.NAME`.
//   results file of `rigflow run`: each input of the block is driven by the logged column of the
//     signal wired to it (or the column named by --input PORT=COLUMN), linearly interpolated
//     unless --hold; every logged output of the block is compared (or those of --output).
#pragma once

#include <string>
#include <vector>

#include "framework/diagram.h"
#include "framework/fit/fit_problem.h"

namespace rigflow::cli {

struct ExperimentOptions {
  std::vector<std::string> inputs, outputs;  // PORT=COLUMN
  std::string hold;                          // "", "zoh" or "linear"
  std::string rig;                           // overrides the rt logs' `# rig:`
};

// The rig file of an rt log: `rig_option` (--rig) if given, else the one its `# rig:` line names.
// UserError when it names none.
std::string rt_log_rig(const fit::FitData& data, const std::string& rig_option);

// The block the rig file of the rt logs replaces (its only one), or "" for results files.
// Checks that every file is of the same kind and the same diagram.
std::string rig_model_block(const std::vector<fit::FitData>& data, const ExperimentOptions& options);

fit::Experiment make_experiment(const fit::FitData& data, const fit::ModelBlock& model, const Diagram& diagram,
                                const ExperimentOptions& options);

}  // namespace rigflow::cli
