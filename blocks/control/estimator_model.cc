#include "blocks/control/estimator_model.h"

#include <cmath>
#include <stdexcept>

#include "blocks/continuous/state_space.h"
#include "blocks/control/state_feedback.h"
#include "framework/control/c2d.h"

namespace rigflow {

EstimatorModel estimator_model(const EstimatorModelSettings& s) {
  if (s.from_plant()) throw std::logic_error("estimator_model: a plant's model is made in the design stage");
  if (!s.fix.empty() || s.x_op.size() > 0 || s.u_op.size() > 0)
    throw std::invalid_argument(std::string(!s.fix.empty() ? "'fix'" : s.x_op.size() > 0 ? "'x_op'" : "'u_op'") +
                                " needs 'plant'");
  const bool continuous = s.A.size() > 0 || s.B.size() > 0;
  const bool discrete = s.Ad.size() > 0 || s.Bd.size() > 0;
  if (continuous && discrete) throw std::invalid_argument("give either 'A' and 'B' or 'Ad' and 'Bd', not both");
  if (!continuous && !discrete)
    throw std::invalid_argument(s.sample_period > 0
                                    ? "give the model: 'A' and 'B', or 'Ad' and 'Bd', with 'C'; or 'plant' with 'C'"
                                    : "give the model: 'A', 'B' and 'C', or 'plant' with 'C'");
  if (discrete && !(s.sample_period > 0)) throw std::invalid_argument("'Ad' and 'Bd' are a discrete model: give 'period'");
  const Eigen::MatrixXd& A = continuous ? s.A : s.Ad;
  const Eigen::MatrixXd& B = continuous ? s.B : s.Bd;
  const std::string a = continuous ? "A" : "Ad", b = continuous ? "B" : "Bd";
  if (A.size() == 0 || B.size() == 0) throw std::invalid_argument("'" + a + "' and '" + b + "' go together");
  if (s.C.size() == 0) throw std::invalid_argument("give the measurement matrix 'C'");
  if (!A.allFinite() || !B.allFinite() || !s.C.allFinite() || !s.D.allFinite())
    throw std::invalid_argument("the model matrices must be finite");
  EstimatorModel model;
  model.D = s.D;
  Eigen::VectorXd x0;
  try {
    check_state_space_shapes(A, B, s.C, model.D, x0);
  } catch (const std::invalid_argument& e) {
    // The shared check names the matrices A and B.
    throw std::invalid_argument(continuous ? e.what() : std::string(e.what()) + " (A, B here are 'Ad', 'Bd')");
  }
  model.A = A;
  model.B = B;
  model.C = s.C;
  model.sample_period = s.sample_period;
  if (continuous && s.sample_period > 0) {
    const control::StateSpaceModel zoh = control::c2d({A, B, {}, {}}, s.sample_period);
    model.A = zoh.A;
    model.B = zoh.B;
  }
  return model;
}

EstimatorWidths plant_route_widths(const EstimatorModelSettings& s) {
  const std::initializer_list<std::pair<const char*, const Eigen::MatrixXd*>> models = {
      {"A", &s.A}, {"B", &s.B}, {"Ad", &s.Ad}, {"Bd", &s.Bd}};
  for (const auto& [key, m] : models)
    if (m->size() > 0)
      throw std::invalid_argument(std::string("give either 'plant' or the model matrices, not both ('") + key + "')");
  if (s.C.size() == 0)
    throw std::invalid_argument("with 'plant', give the measurement matrix 'C' (p x n): it says what is measured, "
                                "and its shape gives the estimator's widths before the plant is linearised");
  if (!s.C.allFinite() || !s.D.allFinite()) throw std::invalid_argument("the model matrices must be finite");
  EstimatorWidths w;
  w.states = static_cast<int>(s.C.cols());
  w.outputs = static_cast<int>(s.C.rows());
  w.inputs = kInheritedWidth;
  if (s.D.size() > 0) {
    if (s.D.rows() != s.C.rows())
      throw std::invalid_argument("'D' must have " + std::to_string(s.C.rows()) + " rows (as 'C'), it has " +
                                  std::to_string(s.D.rows()));
    w.inputs = static_cast<int>(s.D.cols());
  }
  if (s.u_op.size() > 0) {
    if (w.inputs != kInheritedWidth && s.u_op.size() != w.inputs)
      throw std::invalid_argument("'u_op' must have " + std::to_string(w.inputs) + " values (the columns of 'D')");
    w.inputs = static_cast<int>(s.u_op.size());
  }
  if (s.x_op.size() > 0 && s.x_op.size() != w.states)
    throw std::invalid_argument("'x_op' must have " + std::to_string(w.states) + " values (the columns of 'C')");
  for (std::size_t j = 0; j < s.bias_on.size(); ++j) {
    if (s.bias_on[j] < 0 || s.bias_on[j] >= w.outputs)
      throw std::invalid_argument("'bias_on' lists row " + std::to_string(s.bias_on[j]) + " but 'C' has rows 0.." +
                                  std::to_string(w.outputs - 1));
    for (std::size_t i = 0; i < j; ++i)
      if (s.bias_on[i] == s.bias_on[j])
        throw std::invalid_argument("'bias_on' lists row " + std::to_string(s.bias_on[j]) + " twice");
  }
  w.states += static_cast<int>(s.bias_on.size());
  return w;
}

EstimatorModelSettings read_estimator_model(const BlockParameters& p, bool discrete_only) {
  EstimatorModelSettings s;
  const std::initializer_list<std::pair<const char*, Eigen::MatrixXd*>> matrices = {
      {"A", &s.A}, {"B", &s.B}, {"Ad", &s.Ad}, {"Bd", &s.Bd}, {"C", &s.C}, {"D", &s.D}};
  for (const auto& [key, target] : matrices)
    if (p.has(key)) *target = p.matrix(key);
  if (p.has("plant")) s.plant = p.text("plant");
  if (p.has("x_op")) s.x_op = p.vector("x_op");
  if (p.has("u_op")) s.u_op = p.vector("u_op");
  if (p.has("fix")) s.fix = read_trim_conditions(p);
  if (p.has("bias_on")) {
    const Eigen::VectorXd rows = p.vector("bias_on");
    for (const double r : rows) {
      if (r != std::floor(r)) p.fail("bias_on", "'bias_on' lists row indices of 'C': whole numbers");
      s.bias_on.push_back(static_cast<int>(r));
    }
    if (!s.from_plant()) p.fail("bias_on", "'bias_on' is for the 'plant' route: with given matrices, augment them");
  }
  if (discrete_only || p.has("period")) {
    s.sample_period = p.number("period");  // required when discrete_only
    if (!std::isfinite(s.sample_period) || s.sample_period < 0 || (discrete_only && s.sample_period == 0))
      p.fail("period", discrete_only ? "'period' must be positive and finite"
                                     : "'period' must be positive and finite, or 0 for the continuous observer");
  }
  return s;
}

std::vector<ParameterDoc> estimator_model_docs(bool discrete_only) {
  return {{"A", "matrix (n x n)", "",
           discrete_only ? "continuous model (with B), discretised by zero-order hold at the period"
                         : "continuous model (with B); discretised by zero-order hold when 'period' is given",
           "any"},
          {"B", "matrix (n x m)", "", "input matrix of the continuous model", "any"},
          {"Ad", "matrix (n x n)", "", "discrete model at the period (with Bd), instead of A and B", "any"},
          {"Bd", "matrix (n x m)", "", "input matrix of the discrete model", "any"},
          {"C", "matrix (p x n)", "", "measurement matrix: y = C x + D u (required; with 'plant' it sets n and p)", "any"},
          {"D", "matrix (p x m)", "zeros", "feedthrough of the known input into y", "any"},
          {"plant", "string", "",
           "instead of the model matrices: the block trimmed and linearised at its operating point in the design stage" +
               std::string(discrete_only ? ", then discretised by zero-order hold at the period" : ""),
           "none"},
          {"fix", "mapping name: value", "",
           "trim conditions of the plant: its state names or inputs 'port[i]'; for a plant with steady turns "
           "(bicycle_whipple), {turn_radius, forward_speed}: the turn's optimal posture",
           "any"},
          {"x_op", "vector (n)", "zeros", "plant only: the operating-point state (the trim's starting guess)", "inherited"},
          {"u_op", "vector (m)", "zeros", "plant only: the operating-point input (the trim's starting guess); sets m",
           "inherited"},
          {"bias_on", "vector of row indices of C", "none",
           "plant only: one constant bias state per listed measurement, appended to the state (random walk under Qn)",
           "none"}};
}

Eigen::VectorXcd read_poles(const BlockParameters& p, const std::string& key) {
  const YAML::Node node = p.raw(key);
  if (!node.IsSequence() || node.size() == 0)
    p.fail(key, "'" + key + "' must be a list of poles: numbers, or [re, im] for the pair re +- im i");
  std::vector<std::complex<double>> poles;
  for (const YAML::Node& entry : node) {
    if (entry.IsSequence()) {
      if (entry.size() != 2) p.fail(key, "a complex pole is written [re, im] (two numbers) for the pair re +- im i");
      const double re = read_scalar(entry[0], p.scope(), p.file()), im = read_scalar(entry[1], p.scope(), p.file());
      if (im == 0.0) p.fail(key, "a complex pole [re, im] needs im != 0; write a real pole as a number");
      poles.emplace_back(re, im);
      poles.emplace_back(re, -im);
    } else {
      poles.emplace_back(read_scalar(entry, p.scope(), p.file()), 0.0);
    }
  }
  return Eigen::Map<Eigen::VectorXcd>(poles.data(), static_cast<Eigen::Index>(poles.size()));
}

void delay_measurement(int samples, EstimatorModel& model, Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op) {
  if (samples <= 0) return;
  const Eigen::Index n = model.states(), m = model.inputs(), p = model.outputs(), size = n + p * samples;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size, size), B = Eigen::MatrixXd::Zero(size, m);
  A.topLeftCorner(n, n) = model.A;
  B.topRows(n) = model.B;
  A.block(n, 0, p, n) = model.C;
  B.middleRows(n, p) = model.D;
  for (Eigen::Index j = 1; j < samples; ++j) A.block(n + j * p, n + (j - 1) * p, p, p).setIdentity();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, size);
  C.rightCols(p).setIdentity();
  const Eigen::VectorXd y_op = model.C * x_op + model.D * u_op;
  x_op.conservativeResize(size);
  for (Eigen::Index j = 0; j < samples; ++j) x_op.segment(n + j * p, p) = y_op;
  model.A = std::move(A);
  model.B = std::move(B);
  model.C = std::move(C);
  model.D = Eigen::MatrixXd::Zero(p, m);
}

Eigen::MatrixXd diagonal_if_row(const Eigen::MatrixXd& m) {
  if (m.rows() == 1 && m.cols() > 1) return m.row(0).transpose().asDiagonal();
  return m;
}

}  // namespace rigflow
