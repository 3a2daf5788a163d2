#include "blocks/control/state_feedback.h"

#include <stdexcept>

#include "framework/control/c2d.h"
#include "framework/control/care.h"
#include "framework/control/dare.h"
#include "framework/control/linearize.h"
#include "framework/control/trim.h"
#include "framework/diagram.h"

namespace rigflow {
namespace {

// A row of n > 1 values written for Q means diag(values).
Eigen::MatrixXd as_square(const Eigen::MatrixXd& m) {
  if (m.rows() == 1 && m.cols() > 1) return m.row(0).transpose().asDiagonal();
  return m;
}

std::string size_text(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

void check_size(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const std::string& name) {
  if (m.rows() != rows || m.cols() != cols)
    throw std::invalid_argument("'" + name + "' must be " + std::to_string(rows) + "x" + std::to_string(cols) +
                                ", it is " + size_text(m));
}

}  // namespace

StateFeedbackBlock::StateFeedbackBlock(StateFeedbackSettings settings) : settings_(std::move(settings)) {
  StateFeedbackSettings& s = settings_;
  s.Q = as_square(s.Q);
  const bool continuous_model = s.A.size() > 0 || s.B.size() > 0;
  const bool discrete_model = s.Ad.size() > 0 || s.Bd.size() > 0;
  const bool given_model = continuous_model || discrete_model;
  if (continuous_model && discrete_model) throw std::invalid_argument("give either 'A' and 'B' or 'Ad' and 'Bd', not both");
  if (given_model && !s.plant.empty())
    throw std::invalid_argument(std::string("give either ") + (discrete_model ? "'Ad' and 'Bd'" : "'A' and 'B'") +
                                " or 'plant', not both");
  // A given K alone is a plain state feedback (no model, so nothing to analyse).
  if (!given_model && s.plant.empty() && s.K.size() == 0)
    throw std::invalid_argument(std::string("give 'A' and 'B', ") + (discrete() ? "or 'Ad' and 'Bd', " : "") +
                                "or 'plant', or a fixed gain 'K'");
  if (continuous_model && (s.A.size() == 0 || s.B.size() == 0)) throw std::invalid_argument("'A' and 'B' go together");
  if (discrete_model && (s.Ad.size() == 0 || s.Bd.size() == 0)) throw std::invalid_argument("'Ad' and 'Bd' go together");
  if (!s.fix.empty() && s.plant.empty()) throw std::invalid_argument("'fix' needs 'plant'");
  if (s.K.size() == 0 && (s.Q.size() == 0 || s.R.size() == 0))
    throw std::invalid_argument("give 'Q' and 'R' (or a fixed gain 'K')");
  const Eigen::MatrixXd& A = discrete_model ? s.Ad : s.A;
  const Eigen::MatrixXd& B = discrete_model ? s.Bd : s.B;
  // Widths: from the model if given, else from x0/u0/K, else inherited (checked when designing).
  int n = kInheritedWidth, m = 1;
  if (given_model) {
    n = static_cast<int>(A.rows());
    m = static_cast<int>(B.cols());
  } else {
    if (s.x0.size() > 0) n = static_cast<int>(s.x0.size());
    else if (s.K.size() > 0) n = static_cast<int>(s.K.cols());
    if (s.u0.size() > 0) m = static_cast<int>(s.u0.size());
    else if (s.K.size() > 0) m = static_cast<int>(s.K.rows());
  }
  declare_input("x", n);
  // A dlqr is only evaluated at its sample hits, so x is sampled there and u held in between.
  declare_output("u", m, Feedthrough::kAll);
  if (discrete()) declare_sample_period(s.sample_period);
  if (s.plant.empty()) {
    // No plant to wait for: designed now, so the block also computes on its own (BlockEvaluator).
    if (!given_model && n == kInheritedWidth) n = static_cast<int>(s.K.cols());
    given_ = design_on(A, B, continuous_model, s.x0.size() ? s.x0 : Eigen::VectorXd::Zero(n),
                       s.u0.size() ? s.u0 : Eigen::VectorXd::Zero(m));
    K_ = declare_parameter("K", row_major(given_->K), /*tunable=*/true);
    x0_ = declare_parameter("x0", given_->x0, true);
    u0_ = declare_parameter("u0", given_->u0, true);
  } else {
    K_ = declare_parameter("K", Eigen::VectorXd(), true);  // sizes known once designed
    x0_ = declare_parameter("x0", Eigen::VectorXd(), true);
    u0_ = declare_parameter("u0", Eigen::VectorXd(), true);
  }
}

std::shared_ptr<StateFeedbackDesign> StateFeedbackBlock::design_on(Eigen::MatrixXd A, Eigen::MatrixXd B,
                                                                   bool continuous, Eigen::VectorXd x0,
                                                                   Eigen::VectorXd u0) const {
  const StateFeedbackSettings& s = settings_;
  auto result = std::make_shared<StateFeedbackDesign>();
  const bool model = A.size() > 0;
  const Eigen::Index n = model ? A.rows() : x0.size(), m = model ? B.cols() : u0.size();
  const std::string a_name = continuous ? "A" : "Ad", b_name = continuous ? "B" : "Bd";
  if (model) {
    if (A.cols() != n) throw std::invalid_argument("'" + a_name + "' must be square, it is " + size_text(A));
    if (B.rows() != n)
      throw std::invalid_argument("'" + b_name + "' must have " + std::to_string(n) + " rows, it is " + size_text(B));
    if (discrete() && continuous) {
      const control::StateSpaceModel zoh = control::c2d({A, B, {}, {}}, s.sample_period);
      A = zoh.A;
      B = zoh.B;
    }
  }
  if (x0.size() != n) throw std::invalid_argument("'x0' must have " + std::to_string(n) + " values");
  if (u0.size() != m) throw std::invalid_argument("'u0' must have " + std::to_string(m) + " values");
  result->A = std::move(A);
  result->B = std::move(B);
  result->x0 = std::move(x0);
  result->u0 = std::move(u0);
  result->sample_period = s.sample_period;
  if (s.K.size() > 0) {
    check_size(s.K, m, n, "K");
    result->K = s.K;
    return result;
  }
  check_size(s.Q, n, n, "Q");
  check_size(s.R, m, m, "R");
  if (s.N.size() > 0) check_size(s.N, n, m, "N");
  // Both throw std::invalid_argument with the reason (not stabilisable, R not positive definite, ...).
  result->K = discrete() ? control::dlqr_gain(result->A, result->B, s.Q, s.R, s.N)
                         : control::lqr_gain(result->A, result->B, s.Q, s.R);
  result->designed = true;
  return result;
}

std::vector<DesignDependency> StateFeedbackBlock::design_dependencies() const {
  if (settings_.plant.empty()) return {};
  return {{"plant", settings_.plant}};
}

std::shared_ptr<const DesignResult> StateFeedbackBlock::design(DesignContext& context) const {
  const StateFeedbackSettings& s = settings_;
  if (s.plant.empty()) return given_;
  const Block& plant = context.dependency(0);
  int plant_inputs = 0;
  for (const auto& port : plant.inputs()) plant_inputs += port.width;
  const int n = plant.num_states();
  if (n == 0) throw std::invalid_argument("'plant': block '" + s.plant + "' has no continuous state");
  if (inputs()[0].width != n)
    throw std::invalid_argument("input 'x' has width " + std::to_string(inputs()[0].width) + " but plant '" +
                                s.plant + "' has " + std::to_string(n) + " states");
  if (outputs()[0].width != plant_inputs)
    throw std::invalid_argument("output 'u' has width " + std::to_string(outputs()[0].width) + " but plant '" +
                                s.plant + "' has " + std::to_string(plant_inputs) +
                                " inputs (give 'u0' with that many values)");
  Eigen::VectorXd x = s.x0.size() ? s.x0 : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd u = s.u0.size() ? s.u0 : Eigen::VectorXd::Zero(plant_inputs);
  if (x.size() != n) throw std::invalid_argument("'x0' must have " + std::to_string(n) + " values");
  if (!s.fix.empty()) {
    try {
      const control::TrimResult trim = control::trim_block(plant, s.fix, x, u);
      x = trim.x;
      u = trim.u;
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("trimming plant '") + s.plant + "' failed: " + e.what());
    }
  }
  const control::LinearModel model = control::linearize_block(plant, x, u);
  std::shared_ptr<StateFeedbackDesign> result = design_on(model.A, model.B, /*continuous=*/true, x, u);
  context.set_parameter(K_, row_major(result->K));
  context.set_parameter(x0_, result->x0);
  context.set_parameter(u0_, result->u0);
  return result;
}

void StateFeedbackBlock::calc_outputs(const Context& context) const {
  const double* x = context.input(0);
  double* u = context.output(0);
  const double* K = context.parameter(K_);  // row-major m x n
  const double* x0 = context.parameter(x0_);
  const double* u0 = context.parameter(u0_);
  const int n = inputs()[0].width, m = outputs()[0].width;
  for (int i = 0; i < m; ++i) {
    double sum = u0[i];
    for (int j = 0; j < n; ++j) sum -= K[i * n + j] * (x[j] - x0[j]);
    u[i] = sum;
  }
}

std::optional<BlockJacobianPattern> StateFeedbackBlock::jacobian_pattern() const {
  BlockJacobianPattern p;
  for (int i = 0; i < outputs()[0].width; ++i)
    for (int j = 0; j < inputs()[0].width; ++j) p.output_input.emplace_back(i, j);
  return p;
}

void StateFeedbackBlock::calc_jacobian(const Context& context, BlockJacobianValues& values) const {
  const double* K = context.parameter(K_);  // row-major m x n, the order of the pattern
  const int entries = outputs()[0].width * inputs()[0].width;
  for (int i = 0; i < entries; ++i) values.output_input[i] = -K[i];
}

std::vector<ParameterDoc> state_feedback_parameter_docs() {
  return {{"Q", "matrix (n x n) or row (diag)", "", "state cost (required unless K is given)", "any"},
          {"R", "matrix (m x m)", "", "input cost (required unless K is given)", "any"},
          {"A", "matrix (n x n)", "", "continuous linear model (with B), instead of plant", "any"},
          {"B", "matrix (n x m)", "", "continuous linear model input matrix", "any"},
          {"K", "matrix (m x n)", "", "a given gain; Q and R are then not used", "any"},
          {"plant", "string", "", "name of the block to trim and linearise, instead of A and B", "none"},
          {"fix", "mapping name: value", "", "trim conditions: plant state names or inputs 'port[i]'", "any"},
          {"x0", "vector", "0", "operating-point state (or the trim's starting guess)", "inherited"},
          {"u0", "vector", "0", "operating-point input (or the trim's starting guess); sets m", "inherited"}};
}

StateFeedbackSettings read_state_feedback_settings(const BlockParameters& p) {
  StateFeedbackSettings s;
  if (p.has("Q")) s.Q = p.matrix("Q");
  if (p.has("R")) s.R = p.matrix("R");
  if (p.has("A")) s.A = p.matrix("A");
  if (p.has("B")) s.B = p.matrix("B");
  if (p.has("K")) s.K = p.matrix("K");
  if (p.has("plant")) s.plant = p.text("plant");
  if (p.has("x0")) s.x0 = p.vector("x0");
  if (p.has("u0")) s.u0 = p.vector("u0");
  if (p.has("fix")) s.fix = read_trim_conditions(p);
  return s;
}

std::vector<std::pair<std::string, double>> read_trim_conditions(const BlockParameters& p) {
  const YAML::Node fix = p.raw("fix");
  if (!fix.IsMap()) p.fail("fix", "'fix' must be a mapping of names to values, e.g. {theta2: -20 deg}");
  std::vector<std::pair<std::string, double>> conditions;
  for (auto it = fix.begin(); it != fix.end(); ++it)
    conditions.emplace_back(it->first.Scalar(), read_scalar(it->second, p.scope(), p.file()));
  return conditions;
}

}  // namespace rigflow
