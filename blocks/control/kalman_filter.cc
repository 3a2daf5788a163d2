#include "blocks/control/kalman_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "blocks/control/estimator_plant.h"
#include "framework/control/dare.h"
#include "framework/control/place.h"
#include "framework/control/riccati_input.h"

namespace rigflow {
namespace {

void check_covariance(const Eigen::MatrixXd& m, Eigen::Index size, const std::string& name, bool definite) {
  if (m.rows() != size || m.cols() != size)
    throw std::invalid_argument("'" + name + "' must be " + std::to_string(size) + "x" + std::to_string(size) +
                                " (or a row of " + std::to_string(size) + " variances), it is " +
                                control::size_text(m));
  if (!m.allFinite()) throw std::invalid_argument("'" + name + "' must be finite");
  if ((m - m.transpose()).norm() > 1e-12 * std::max(1.0, m.norm()))
    throw std::invalid_argument("'" + name + "' must be symmetric (a covariance)");
  const double smallest = m.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff();
  if (definite ? !(smallest > 0) : smallest < -1e-12 * std::max(1.0, m.norm()))
    throw std::invalid_argument("'" + name + "' must be positive " + std::string(definite ? "definite" : "semidefinite") +
                                " (a covariance); its smallest eigenvalue is " + std::to_string(smallest));
}

// The per-run matrices of the time-varying recursion (control::KalmanFilter's header).
struct KalmanScratch : BlockScratch {
  KalmanScratch(Eigen::Index n, Eigen::Index p)
      : PCt(n, p), S(p, p), Mt(p, n), APCt(n, p), Lt(p, n), AP(n, n), Pn(n, n), e(p), next(n), llt(p) {}
  Eigen::MatrixXd PCt, S, Mt, APCt, Lt, AP, Pn;
  Eigen::VectorXd e, next;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

// Each pending measurement is p states of the filter's model (and p^2 of its Riccati equation).
constexpr int kMaxMeasurementDelay = 100;

using RowMajorMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

KalmanFilter::KalmanFilter(KalmanSettings settings) : settings_(std::move(settings)) {
  const KalmanSettings& s = settings_;
  if (!(s.model.sample_period > 0)) throw std::invalid_argument("'period' must be positive");
  int n, m, p;
  EstimatorModel model;
  bool has_feedthrough;
  if (s.model.from_plant()) {
    const EstimatorWidths widths = plant_route_widths(s.model);
    n = widths.states;
    m = widths.inputs;
    p = widths.outputs;
    has_feedthrough = s.model.D.size() > 0 && (s.model.D.array() != 0.0).any();
    if (s.x0.size() > 0)
      throw std::invalid_argument("with 'plant' the first prediction is the operating point; 'x0' is for a given model");
  } else {
    model = estimator_model(s.model);
    n = model.states();
    m = model.inputs();
    p = model.outputs();
    has_feedthrough = (model.D.array() != 0.0).any();
  }
  Qn_ = diagonal_if_row(s.Qn);
  Rn_ = diagonal_if_row(s.Rn);
  if (Qn_.size() == 0 || Rn_.size() == 0) throw std::invalid_argument("give the noise covariances 'Qn' and 'Rn'");
  check_covariance(Qn_, n, "Qn", false);
  check_covariance(Rn_, p, "Rn", true);
  N_ = s.N.size() > 0 ? s.N : Eigen::MatrixXd::Zero(n, p);
  if (N_.rows() != n || N_.cols() != p)
    throw std::invalid_argument("'N' must be " + std::to_string(n) + "x" + std::to_string(p) + ", it is " +
                                control::size_text(N_));
  if (!N_.allFinite()) throw std::invalid_argument("'N' must be finite");
  time_varying_ = s.time_varying;
  if (time_varying_ && s.P0.size() == 0) throw std::invalid_argument("the time-varying filter needs 'P0'");
  if (!time_varying_ && s.P0.size() > 0)
    throw std::invalid_argument("'P0' is only used by the time-varying filter (gain: time_varying)");
  const int delay = s.measurement_delay;
  if (delay > 0 && time_varying_)
    throw std::invalid_argument("'measurement_delay' needs the steady-state gain (gain: steady_state)");
  // The noise of a delayed measurement is not the noise of the step it was taken in.
  if (delay > 0 && s.N.size() > 0) throw std::invalid_argument("'N' cannot be combined with 'measurement_delay'");
  states_ = n + p * delay;
  Qn_.conservativeResizeLike(Eigen::MatrixXd::Zero(states_, states_));  // no noise on the pending measurements
  N_.conservativeResizeLike(Eigen::MatrixXd::Zero(states_, p));
  std::vector<Eigen::VectorXd> values(kSlots);
  if (!s.model.from_plant()) given_ = design_on(model, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(m), values);
  static const char* const names[kSlots] = {"A", "B", "C", "D", "L", "M", "F", "G", "offset", "x_op", "C_x_op"};
  for (int i = 0; i < kSlots; ++i) slot_[i] = declare_parameter(names[i], values[i]);
  Eigen::VectorXd x0 = s.x0.size() > 0 ? s.x0 : Eigen::VectorXd::Zero(n);
  if (x0.size() != n) throw std::invalid_argument("'x0' must have " + std::to_string(n) + " values (one per state)");
  // A given model's pending measurements start as x0's (with the plant route all start at the
  // operating point: the deviation 0).
  if (s.model.from_plant()) x0 = Eigen::VectorXd::Zero(states_);
  else delay_measurement(delay, model, x0, Eigen::VectorXd::Zero(m));
  Eigen::VectorXd state;
  if (time_varying_) {
    const Eigen::MatrixXd P0 = diagonal_if_row(s.P0);
    check_covariance(P0, n, "P0", false);
    state.resize(n + n * n);
    state << x0, Eigen::Map<const Eigen::VectorXd>(P0.data(), n * n);
  } else {
    state = Eigen::VectorXd::Zero(2 * states_);  // x_hat[k|k-1], then room for x_hat[k+1|k]
    state.head(states_) = x0;
  }
  declare_input("u", m);
  declare_input("y", p);
  // Both outputs read y[k]; u only through D (so a controller fed by x_hat may drive u).
  const std::vector<int> direct = has_feedthrough ? std::vector<int>{0, 1} : std::vector<int>{1};
  declare_output("x_hat", n, direct);
  declare_output("innovation", p, direct);
  declare_discrete_state(state);
  declare_sample_period(s.model.sample_period);
}

std::shared_ptr<EstimatorDesign> KalmanFilter::design_on(const EstimatorModel& plant_model,
                                                         const Eigen::VectorXd& plant_x_op, const Eigen::VectorXd& u_op,
                                                         std::vector<Eigen::VectorXd>& values) const {
  const Eigen::Index estimated = plant_model.states();
  EstimatorModel model = plant_model;
  Eigen::VectorXd x_op = plant_x_op;
  delay_measurement(settings_.measurement_delay, model, x_op, u_op);
  auto design = std::make_shared<EstimatorDesign>();
  EstimatorDesign& d = *design;
  d.A = model.A;
  d.B = model.B;
  d.C = model.C;
  d.D = model.D;
  d.sample_period = model.sample_period;
  // Without detectability the error of an unseen unstable mode grows whatever the gain.
  if (const auto mode = control::unreachable_mode(d.A.transpose(), d.C.transpose(), 1.0))
    throw std::invalid_argument("(A, C) is not detectable: the mode at eigenvalue " + control::complex_text(*mode) +
                                " (|lambda| = " + std::to_string(std::abs(*mode)) +
                                " >= 1) is not seen by the measurement C");
  // The steady state, by duality: the filter DARE is the control DARE of (Ad^T, C^T, Qn, Rn, N).
  Eigen::MatrixXd M;
  try {
    const Eigen::MatrixXd P = control::solve_dare(d.A.transpose(), d.C.transpose(), Qn_, Rn_, N_);
    const Eigen::MatrixXd S = d.C * P * d.C.transpose() + Rn_;
    const Eigen::LLT<Eigen::MatrixXd> S_factor(S);
    M = S_factor.solve(d.C * P).transpose();  // P C^T S^-1
    d.L = S_factor.solve((d.A * P * d.C.transpose() + N_).transpose()).transpose();
    d.gain = time_varying_ ? "time-varying Kalman (its steady-state limit, DARE)" : "steady-state Kalman (DARE)";
  } catch (const std::invalid_argument& e) {
    if (!time_varying_) throw std::invalid_argument(std::string("steady-state Kalman gain: ") + e.what());
    d.gain = std::string("time-varying Kalman (no steady state: ") + e.what() + ")";
  }
  values.assign(kSlots, Eigen::VectorXd());
  values[kA] = row_major(d.A);
  values[kB] = row_major(d.B);
  values[kC] = row_major(d.C);
  values[kD] = row_major(d.D);
  values[kXop] = x_op;
  values[kCXop] = d.C * x_op;
  if (time_varying_) {
    values[kOffset] = -(d.B * u_op);
  } else {
    values[kL] = row_major(d.L);
    values[kM] = row_major(M.topRows(estimated));  // x_hat: the plant's states only
    values[kF] = row_major(d.A - d.L * d.C);
    values[kG] = row_major(d.B - d.L * d.D);
    values[kOffset] = -(d.B * u_op + d.L * (d.C * x_op));
  }
  return design;
}

std::vector<DesignDependency> KalmanFilter::design_dependencies() const {
  return estimator_design_dependencies(settings_.model);
}

std::shared_ptr<const DesignResult> KalmanFilter::design(DesignContext& context) const {
  return design_estimator(context, settings_.model, inputs()[0].width, slot_, given_,
                          [this](const OperatingModel& op, std::vector<Eigen::VectorXd>& values) {
                            return design_on(op.model, op.x_op, op.u_op, values);
                          });
}

std::unique_ptr<BlockScratch> KalmanFilter::make_scratch(const std::vector<Eigen::VectorXd>&) const {
  if (!time_varying_) return nullptr;
  return std::make_unique<KalmanScratch>(states_, inputs()[1].width);
}

void KalmanFilter::calc_outputs(const Context& context) const {
  const Eigen::Index n = outputs()[0].width, m = inputs()[0].width, p = inputs()[1].width;
  const Eigen::Map<const Eigen::VectorXd> x(context.discrete_state(), states_), u(context.input(0), m),
      y(context.input(1), p);
  const RowMajorMap C(context.parameter(slot_[kC]), p, states_), D(context.parameter(slot_[kD]), p, m);
  Eigen::Map<Eigen::VectorXd> x_hat(context.output(0), n), e(context.output(1), p);
  e = y - Eigen::Map<const Eigen::VectorXd>(context.parameter(slot_[kCXop]), p);
  e.noalias() -= C * x;
  e.noalias() -= D * u;
  x_hat = x.head(n) + Eigen::Map<const Eigen::VectorXd>(context.parameter(slot_[kXop]), n);
  if (!time_varying_) {
    x_hat.noalias() += RowMajorMap(context.parameter(slot_[kM]), n, p) * e;
    return;
  }
  KalmanScratch& sc = context.scratch<KalmanScratch>();
  const Eigen::Map<const Eigen::MatrixXd> P(context.discrete_state() + n, n, n);
  sc.PCt.noalias() = P * C.transpose();
  sc.S = Rn_;
  sc.S.noalias() += C * sc.PCt;
  sc.llt.compute(sc.S);
  sc.Mt = sc.llt.solve(sc.PCt.transpose());  // M^T = S^-1 C P
  x_hat.noalias() += sc.Mt.transpose() * e;
}

void KalmanFilter::update_discrete_state(const Context& context) const {
  const Eigen::Index n = states_, m = inputs()[0].width, p = inputs()[1].width;
  const Eigen::Map<const Eigen::VectorXd> u(context.input(0), m), y(context.input(1), p);
  const Eigen::Map<const Eigen::VectorXd> offset(context.parameter(slot_[kOffset]), n);
  Eigen::Map<Eigen::VectorXd> x(context.discrete_state(), n);
  if (!time_varying_) {
    Eigen::Map<Eigen::VectorXd> next(context.discrete_state() + n, n);
    next.noalias() = RowMajorMap(context.parameter(slot_[kF]), n, n) * x;
    next.noalias() += RowMajorMap(context.parameter(slot_[kG]), n, m) * u;
    next.noalias() += RowMajorMap(context.parameter(slot_[kL]), n, p) * y;
    x = next + offset;
    return;
  }
  const RowMajorMap A(context.parameter(slot_[kA]), n, n), B(context.parameter(slot_[kB]), n, m);
  const RowMajorMap C(context.parameter(slot_[kC]), p, n), D(context.parameter(slot_[kD]), p, m);
  KalmanScratch& sc = context.scratch<KalmanScratch>();
  Eigen::Map<Eigen::MatrixXd> P(context.discrete_state() + n, n, n);
  sc.e = y - Eigen::Map<const Eigen::VectorXd>(context.parameter(slot_[kCXop]), p);
  sc.e.noalias() -= C * x;
  sc.e.noalias() -= D * u;
  sc.PCt.noalias() = P * C.transpose();
  sc.S = Rn_;
  sc.S.noalias() += C * sc.PCt;
  sc.llt.compute(sc.S);
  sc.APCt = N_;
  sc.APCt.noalias() += A * sc.PCt;
  sc.Lt = sc.llt.solve(sc.APCt.transpose());  // L^T = S^-1 (Ad P C^T + N)^T
  sc.next = offset;
  sc.next.noalias() += A * x;
  sc.next.noalias() += B * u;
  sc.next.noalias() += sc.Lt.transpose() * sc.e;
  x = sc.next;
  // P[k+1|k] = Ad P Ad^T + Qn - L S L^T, and L S L^T = L (Ad P C^T + N)^T.
  sc.AP.noalias() = A * P;
  sc.Pn = Qn_;
  sc.Pn.noalias() += sc.AP * A.transpose();
  sc.Pn.noalias() -= sc.Lt.transpose() * sc.APCt.transpose();
  for (Eigen::Index i = 0; i < n; ++i)  // kept symmetric against rounding
    for (Eigen::Index j = 0; j < n; ++j) P(i, j) = 0.5 * (sc.Pn(i, j) + sc.Pn(j, i));
}

void register_kalman_filter(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"period", "number (s)", "", "sample period h > 0: y and u are sampled at t = k h", "s"}};
  for (ParameterDoc& doc : estimator_model_docs(true)) parameters.push_back(std::move(doc));
  parameters.push_back({"Qn", "matrix (n x n) or row (diag)", "", "process noise covariance E[w w^T] per step", "any"});
  parameters.push_back({"Rn", "matrix (p x p) or row (diag)", "", "measurement noise covariance E[v v^T], > 0", "any"});
  parameters.push_back({"N", "matrix (n x p)", "0", "cross covariance E[w v^T]", "any"});
  parameters.push_back({"gain", "one of: steady_state, time_varying", "steady_state",
                        "steady_state: M and L from the DARE; time_varying: the covariance recursion from P0", "none"});
  parameters.push_back({"P0", "matrix (n x n) or row (diag)", "",
                        "covariance of the first prediction x_pred[0] (time-varying filter only; required there)", "any"});
  parameters.push_back({"x0", "vector (n)", "zeros",
                        "the first prediction x_pred[0] (a given model; with 'plant' it is the operating point)", "any"});
  parameters.push_back({"measurement_delay", "integer", "0",
                        "samples by which y is late, y[k] = C x[k-d] + D u[k-d] (0..100); x_hat stays the estimate "
                        "of x[k] (steady-state gain only)",
                        "1"});
  registry.add({"kalman_filter", "control",
                "Discrete Kalman filter sampled every period (current-estimator form); steady-state gain from the "
                "DARE or time-varying covariance recursion.",
                {{"u", "m", "the known input"}, {"y", "p", "the measurement"}},
                {{"x_hat", "n", "the filtered estimate of x[k], using y[k]; held between hits"},
                 {"innovation", "p", "y[k] - C x_pred[k] - D u[k], x_pred[k] the prediction from the samples before k"}},
                std::move(parameters),
                "e = y - C x_pred - D u; x_hat = x_pred + M e; x_pred[k+1] = Ad x_pred + Bd u + L e; "
                "M = P C^T S^-1, L = (Ad P C^T + N) S^-1, S = C P C^T + Rn (P: covariance of x_pred)"},
               [](const BlockParameters& p) {
                 KalmanSettings s;
                 s.model = read_estimator_model(p, true);
                 if (p.has("Qn")) s.Qn = p.matrix("Qn");
                 if (p.has("Rn")) s.Rn = p.matrix("Rn");
                 if (p.has("N")) s.N = p.matrix("N");
                 const std::string gain = p.text("gain", "steady_state");
                 if (gain != "steady_state" && gain != "time_varying")
                   p.fail("gain", "'gain' must be steady_state or time_varying, not '" + gain + "'");
                 s.time_varying = gain == "time_varying";
                 if (p.has("P0")) s.P0 = p.matrix("P0");
                 if (p.has("x0")) s.x0 = p.vector("x0");
                 s.measurement_delay = p.integer("measurement_delay", 0);
                 if (s.measurement_delay < 0 || s.measurement_delay > kMaxMeasurementDelay)
                   p.fail("measurement_delay", "'measurement_delay' must be a whole number of samples in 0.." +
                                                   std::to_string(kMaxMeasurementDelay) + ", not " +
                                                   std::to_string(s.measurement_delay));
                 return std::make_unique<KalmanFilter>(std::move(s));
               });
}

}  // namespace rigflow
