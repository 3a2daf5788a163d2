// `rigflow fit`: which logged columns drive the fitted block and which it must reproduce.
//   rt log (its `# rig:` line names the rig file): the rig's replaced block is the model; its
//     actuator inputs are driven by the logged applied commands `rig.command.NAME` (after the
//     envelope, held over each period) and its sensor ports are compared with `rig.sensor.NAME`.
//   results file of `rigflow run`: each input of the block is driven by the logged column of the
//     signal wired to it (or the column named by --input PORT=COLUMN), linearly interpolated
//     unless --hold; every logged output of the block is compared (or those of --output).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "framework/diagram.h"
#include "framework/fit/fit_problem.h"
#include "hwio/rig_file.h"

namespace rigflow::cli {

struct ExperimentOptions {
  std::vector<std::string> inputs, outputs;  // PORT=COLUMN
  std::string hold;                          // "", "zoh" or "linear"
  std::string rig;                           // overrides the rt logs' `# rig:`
};

// The rig files of the rt logs, each read once: the one --rig names (`rig_option`) if given,
// else the one each log's `# rig:` line names.
class RtLogRigs {
 public:
  explicit RtLogRigs(std::string rig_option) : option_(std::move(rig_option)) {}
  // The rig of `log`; UserError when neither --rig nor the log names one, or the file is wrong.
  const hwio::RigSpec& of(const fit::FitData& log);

 private:
  std::string option_;
  std::map<std::string, hwio::RigSpec> read_;  // by path
};

// The block the rig file of the rt logs replaces (its only one), or "" for results files.
// Checks that every file is of the same kind and the same diagram.
std::string rig_model_block(const std::vector<fit::FitData>& data, RtLogRigs& rigs);

fit::Experiment make_experiment(const fit::FitData& data, const fit::ModelBlock& model, const Diagram& diagram,
                                const ExperimentOptions& options, RtLogRigs& rigs);

}  // namespace rigflow::cli
