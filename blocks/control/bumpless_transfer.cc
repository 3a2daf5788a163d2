#include "blocks/control/bumpless_transfer.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/error.h"

namespace rigflow {

BumplessTransfer::BumplessTransfer(int inputs, int width, double time_constant)
    : inputs_(inputs), width_(width), time_constant_(time_constant) {
  if (inputs_ < 2) throw std::invalid_argument("'inputs' must be at least 2");
  if (width_ < 1) throw std::invalid_argument("'width' must be at least 1");
  if (!(time_constant_ >= 0) || !std::isfinite(time_constant_))
    throw std::invalid_argument("'time_constant' must be zero or positive");
  declare_input("mode", 1);
  for (int i = 0; i < inputs_; ++i) declare_input("in" + std::to_string(i), width_);
  declare_output("out", width_, Feedthrough::kAll);
  declare_continuous_state(Eigen::VectorXd::Zero(width_));
  declare_modes(1);  // the active command + 1; 0 before the run starts
}

int BumplessTransfer::requested(const Context& context) const {
  const double mode = context.input(0)[0];
  const long index = std::lround(mode);
  if (!(std::isfinite(mode)) || index < 0 || index >= inputs_)
    throw SimulationError("block '" + name() + "' (bumpless_transfer): mode input " + std::to_string(mode) +
                          " at t = " + std::to_string(context.time()) + " is not a command index in [0, " +
                          std::to_string(inputs_ - 1) + "]");
  return static_cast<int>(index);
}

int BumplessTransfer::active(const Context& context) const {
  const int stored = context.modes()[0];
  return stored > 0 ? stored - 1 : requested(context);
}

void BumplessTransfer::calc_outputs(const Context& context) const {
  const double* command = context.input(1 + active(context));
  const double* offset = context.state();
  double* out = context.output(0);
  for (int i = 0; i < width_; ++i) out[i] = command[i] + offset[i];
}

void BumplessTransfer::calc_derivatives(const Context& context) const {
  const double* offset = context.state();
  double* rate = context.derivative();
  for (int i = 0; i < width_; ++i) rate[i] = time_constant_ > 0 ? -offset[i] / time_constant_ : 0.0;
}

void BumplessTransfer::update_modes(const Context& context) const {
  int* stored = context.modes();
  const int wanted = requested(context);
  if (stored[0] == 0) {  // the run starts: no command to carry over
    stored[0] = wanted + 1;
    return;
  }
  if (stored[0] == wanted + 1) return;
  stored[0] = wanted + 1;
  if (time_constant_ == 0) return;
  // out still holds the outgoing command (computed before this change): carry it over.
  const double* out = context.output(0);
  const double* incoming = context.input(1 + wanted);
  double* offset = context.reset_state();
  for (int i = 0; i < width_; ++i) offset[i] = out[i] - incoming[i];
}

void register_bumpless_transfer(BlockRegistry& registry) {
  registry.add({"bumpless_transfer", "control",
                "Passes on the command its mode input selects; at a change the outgoing command is carried "
                "over and decays into the incoming one.",
                {{"mode", "1", "0-based index of the command to pass on (e.g. a switch_supervisor's mode)"},
                 {"in0 .. in{n-1}", "width", "the candidate commands"}},
                {{"out", "width", "in_active + d"}},
                {{"inputs", "integer", "2", "number of candidate commands n", "1"},
                 {"width", "integer", "1", "width of each command", "1"},
                 {"time_constant", "number", "", "decay time of the carried-over difference, s (0: plain switch)", "s"}},
                "dd/dt = -d / time_constant; at a mode change d = out(before) - in_new, so out is continuous"},
               [](const BlockParameters& p) {
                 return std::make_unique<BumplessTransfer>(p.integer("inputs", 2), p.integer("width", 1),
                                                           p.number("time_constant"));
               });
}

}  // namespace rigflow
