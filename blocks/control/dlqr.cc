#include "blocks/control/dlqr.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {
namespace {

// Checked before the shared constructor designs anything with the period.
StateFeedbackSettings with_period(StateFeedbackSettings s) {
  if (!(s.sample_period > 0.0) || !std::isfinite(s.sample_period))
    throw std::invalid_argument("'period' must be positive and finite");
  if (s.N.size() > 0 && s.K.size() > 0) throw std::invalid_argument("'N' is a cost: it is not used with a given 'K'");
  return s;
}

}  // namespace

Dlqr::Dlqr(StateFeedbackSettings settings) : StateFeedbackBlock(with_period(std::move(settings))) {}

void register_dlqr(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"period", "number (s)", "", "sample period h, > 0: x is sampled and u held at t = k h", "s"},
      {"Ad", "matrix (n x n)", "", "discrete model (with Bd) at the period, instead of A, B or plant", "any"},
      {"Bd", "matrix (n x m)", "", "discrete model input matrix", "any"},
      {"N", "matrix (n x m)", "0", "cross cost 2 x^T N u", "any"}};
  for (ParameterDoc& doc : state_feedback_parameter_docs()) parameters.push_back(std::move(doc));
  registry.add({"dlqr", "control",
                "Discrete LQR sampled every period; designs K (DARE) from Ad, Bd, or from A, B or a named "
                "plant's trim discretised by zero-order hold.",
                {{"x", "n", "state measurement, sampled at the hits"}},
                {{"u", "m", "u0 - K (x - x0), held between hits"}},
                std::move(parameters),
                "K = (R + Bd^T P Bd)^-1 (Bd^T P Ad + N^T) (DARE); u[k] = u0 - K (x[k] - x0)"},
               [](const BlockParameters& p) {
                 StateFeedbackSettings s = read_state_feedback_settings(p);
                 s.sample_period = p.number("period");
                 if (p.has("Ad")) s.Ad = p.matrix("Ad");
                 if (p.has("Bd")) s.Bd = p.matrix("Bd");
                 if (p.has("N")) s.N = p.matrix("N");
                 if (!(s.sample_period > 0.0)) p.fail("period", "'period' must be positive");
                 return std::make_unique<Dlqr>(std::move(s));
               });
}

}  // namespace rigflow
