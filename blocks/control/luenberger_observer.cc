#include "blocks/control/luenberger_observer.h"

#include <stdexcept>

#include "blocks/control/estimator_plant.h"
#include "framework/control/riccati_input.h"

namespace rigflow {
namespace {

using RowMajorMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

LuenbergerObserver::LuenbergerObserver(LuenbergerSettings settings) : settings_(std::move(settings)) {
  const LuenbergerSettings& s = settings_;
  if (s.L.size() > 0 && s.poles.size() > 0) throw std::invalid_argument("give either 'L' or 'poles', not both");
  if (s.L.size() == 0 && s.poles.size() == 0) throw std::invalid_argument("give the observer gain 'L' or its 'poles'");
  std::vector<Eigen::VectorXd> values(kSlots);
  int n, m, p;
  const auto check_gain = [&] {
    if (s.L.size() > 0 && (s.L.rows() != n || s.L.cols() != p))
      throw std::invalid_argument("'L' must be " + std::to_string(n) + "x" + std::to_string(p) +
                                  " (states x measurements), it is " + control::size_text(s.L));
    if (s.L.size() > 0 && !s.L.allFinite()) throw std::invalid_argument("'L' must be finite");
  };
  Eigen::VectorXd x0;
  if (s.model.from_plant()) {
    const EstimatorWidths widths = plant_route_widths(s.model);
    n = widths.states;
    m = widths.inputs;
    p = widths.outputs;
    check_gain();
    if (s.x0.size() > 0)
      throw std::invalid_argument("with 'plant' the estimate starts at the operating point; 'x0' is for a given model");
    x0 = Eigen::VectorXd::Zero(n);
    has_feedthrough_ = s.model.D.size() > 0 && (s.model.D.array() != 0.0).any();
  } else {
    const EstimatorModel model = estimator_model(s.model);
    n = model.states();
    m = model.inputs();
    p = model.outputs();
    check_gain();
    given_ = design_on(model, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(m), values);
    x0 = s.x0.size() > 0 ? s.x0 : Eigen::VectorXd::Zero(n);
    if (x0.size() != n) throw std::invalid_argument("'x0' must have " + std::to_string(n) + " values (one per state)");
    has_feedthrough_ = (model.D.array() != 0.0).any();
  }
  static const char* const names[kSlots] = {"F", "G", "L", "C", "D", "offset", "x_op", "C_x_op"};
  for (int i = 0; i < kSlots; ++i) slot_[i] = declare_parameter(names[i], values[i]);
  declare_input("u", m);
  declare_input("y", p);
  declare_output("x_hat", n, Feedthrough::kNone);
  declare_output("y_hat", p, has_feedthrough_ ? std::vector<int>{0} : std::vector<int>{});
  if (discrete()) {
    Eigen::VectorXd state = Eigen::VectorXd::Zero(2 * n);  // x_hat[k], then room for x_hat[k+1]
    state.head(n) = x0;
    declare_discrete_state(state);
    declare_sample_period(s.model.sample_period);
  } else {
    declare_continuous_state(x0);
  }
}

std::shared_ptr<EstimatorDesign> LuenbergerObserver::design_on(const EstimatorModel& model, const Eigen::VectorXd& x_op,
                                                               const Eigen::VectorXd& u_op,
                                                               std::vector<Eigen::VectorXd>& values) const {
  const LuenbergerSettings& s = settings_;
  auto d = std::make_shared<EstimatorDesign>();
  d->A = model.A;
  d->B = model.B;
  d->C = model.C;
  d->D = model.D;
  d->sample_period = model.sample_period;
  if (s.L.size() > 0) {
    d->L = s.L;
    d->gain = "given";
  } else {
    d->L = control::place_observer_poles(model.A, model.C, s.poles, s.method);
    d->gain = s.method == control::PlacementMethod::kAckermann ? "placed (Ackermann)" : "placed (robust)";
  }
  values.assign(kSlots, Eigen::VectorXd());
  values[kF] = row_major(d->A - d->L * d->C);
  values[kG] = row_major(d->B - d->L * d->D);
  values[kL] = row_major(d->L);
  values[kC] = row_major(d->C);
  values[kD] = row_major(d->D);
  values[kOffset] = -(d->B * u_op + d->L * (d->C * x_op));
  values[kXop] = x_op;
  values[kYop] = d->C * x_op;
  return d;
}

std::vector<DesignDependency> LuenbergerObserver::design_dependencies() const {
  return estimator_design_dependencies(settings_.model);
}

std::shared_ptr<const DesignResult> LuenbergerObserver::design(DesignContext& context) const {
  return design_estimator(context, settings_.model, inputs()[0].width, slot_, given_,
                          [this](const OperatingModel& op, std::vector<Eigen::VectorXd>& values) {
                            return design_on(op.model, op.x_op, op.u_op, values);
                          });
}

template <class Out>
void LuenbergerObserver::step(const Context& context, const double* deviation, Out&& out) const {
  const Eigen::Index n = outputs()[0].width, m = inputs()[0].width, p = inputs()[1].width;
  const Eigen::Map<const Eigen::VectorXd> x(deviation, n), u(context.input(0), m), y(context.input(1), p);
  out.noalias() = RowMajorMap(context.parameter(slot_[kF]), n, n) * x;
  out.noalias() += RowMajorMap(context.parameter(slot_[kG]), n, m) * u;
  out.noalias() += RowMajorMap(context.parameter(slot_[kL]), n, p) * y;
  out += Eigen::Map<const Eigen::VectorXd>(context.parameter(slot_[kOffset]), n);
}

void LuenbergerObserver::calc_outputs(const Context& context) const {
  const Eigen::Index n = outputs()[0].width, m = inputs()[0].width, p = inputs()[1].width;
  const double* state = discrete() ? context.discrete_state() : context.state();
  const Eigen::Map<const Eigen::VectorXd> deviation(state, n), x_op(context.parameter(slot_[kXop]), n);
  Eigen::Map<Eigen::VectorXd>(context.output(0), n) = deviation + x_op;
  Eigen::Map<Eigen::VectorXd> y_hat(context.output(1), p);
  y_hat.noalias() = RowMajorMap(context.parameter(slot_[kC]), p, n) * deviation;
  y_hat += Eigen::Map<const Eigen::VectorXd>(context.parameter(slot_[kYop]), p);
  if (has_feedthrough_) {
    const Eigen::Map<const Eigen::VectorXd> u(context.input(0), m);
    y_hat.noalias() += RowMajorMap(context.parameter(slot_[kD]), p, m) * u;
  }
}

void LuenbergerObserver::calc_derivatives(const Context& context) const {
  if (discrete()) return;
  step(context, context.state(), Eigen::Map<Eigen::VectorXd>(context.derivative(), outputs()[0].width));
}

void LuenbergerObserver::update_discrete_state(const Context& context) const {
  const Eigen::Index n = outputs()[0].width;
  double* x = context.discrete_state();
  Eigen::Map<Eigen::VectorXd> next(x + n, n);
  step(context, x, next);
  Eigen::Map<Eigen::VectorXd>(x, n) = next;
}

void register_luenberger_observer(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = estimator_model_docs(false);
  parameters.push_back({"period", "number (s)", "0", "sample period h of the discrete observer; 0 for the continuous one", "s"});
  parameters.push_back({"L", "matrix (n x p)", "", "a given observer gain, instead of poles", "any"});
  parameters.push_back({"poles", "list of numbers or [re, im] pairs", "",
                        "the n eigenvalues of A - L C (z-plane when discrete); [re, im] is the pair re +- im i",
                        "any"});
  parameters.push_back({"method", "one of: robust, ackermann", "robust",
                        "placement: robust (Kautsky-Nichols-Van Dooren, each pole at most rank(C) times) or "
                        "ackermann (one measurement only; repeated poles allowed)",
                        "none"});
  parameters.push_back({"x0", "vector (n)", "zeros",
                        "initial estimate (a given model; with 'plant' the estimate starts at the operating point)", "any"});
  registry.add({"luenberger_observer", "control",
                "Luenberger state observer, continuous or discrete (period); the gain L given or placed from "
                "the poles of A - L C.",
                {{"u", "m", "the known input"}, {"y", "p", "the measurement"}},
                {{"x_hat", "n", "the state estimate (no direct feedthrough)"},
                 {"y_hat", "p", "C x_hat + D u, the predicted measurement"}},
                std::move(parameters),
                "x_hat' = A x_hat + B u + L (y - C x_hat - D u), or x_hat[k+1] = Ad x_hat[k] + Bd u[k] + "
                "L (y[k] - C x_hat[k] - D u[k]); error dynamics A - L C"},
               [](const BlockParameters& p) {
                 LuenbergerSettings s;
                 s.model = read_estimator_model(p, false);
                 if (p.has("L")) s.L = p.matrix("L");
                 if (p.has("poles")) s.poles = read_poles(p, "poles");
                 if (p.has("method")) {
                   if (!p.has("poles")) p.fail("method", "'method' places 'poles'; it is not used with a given 'L'");
                   try {
                     s.method = control::parse_placement_method(p.text("method"));
                   } catch (const std::invalid_argument& e) {
                     p.fail("method", e.what());
                   }
                 }
                 if (p.has("x0")) s.x0 = p.vector("x0");
                 return std::make_unique<LuenbergerObserver>(std::move(s));
               });
}

}  // namespace rigflow
