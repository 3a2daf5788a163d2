#include "blocks/control/lqr.h"

#include <stdexcept>

namespace rigflow {
namespace {

// The continuous design has no period, cross term or discrete model (the factory reads none;
// this guards a block built in C++).
LqrSettings continuous(LqrSettings s) {
  if (s.sample_period != 0.0 || s.N.size() > 0 || s.Ad.size() > 0 || s.Bd.size() > 0)
    throw std::invalid_argument("lqr: a sample period, N, Ad and Bd belong to dlqr");
  return s;
}

}  // namespace

Lqr::Lqr(LqrSettings settings) : StateFeedbackBlock(continuous(std::move(settings))) {}

void register_lqr(BlockRegistry& registry) {
  registry.add({"lqr", "control", "Linear-quadratic regulator; designs K from A, B or from a named plant's trim.",
                {{"x", "n", "state measurement"}},
                {{"u", "m", "u0 - K (x - x0)"}},
                state_feedback_parameter_docs(),
                "K = R^-1 B^T P (CARE); u = u0 - K (x - x0)"},
               [](const BlockParameters& p) { return std::make_unique<Lqr>(read_state_feedback_settings(p)); });
}

}  // namespace rigflow
