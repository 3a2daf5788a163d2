#include "blocks/discrete/discrete_state_space.h"

#include "blocks/continuous/state_space.h"

namespace rigflow {

DiscreteStateSpace::DiscreteStateSpace(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                       const Eigen::MatrixXd& d, const Eigen::VectorXd& x0, double period,
                                       double offset)
    : a_(a), b_(b), c_(c), d_(d) {
  Eigen::VectorXd initial = x0;
  check_state_space_shapes(a_, b_, c_, d_, initial);
  has_feedthrough_ = (d_.array() != 0.0).any();
  const Eigen::Index n = a_.rows();
  declare_input("in", static_cast<int>(b_.cols()));
  declare_output("out", static_cast<int>(c_.rows()), has_feedthrough_ ? Feedthrough::kAll : Feedthrough::kNone);
  Eigen::VectorXd state = Eigen::VectorXd::Zero(2 * n);
  state.head(n) = initial;
  declare_discrete_state(state);
  declare_sample_period(period, offset);
}

void DiscreteStateSpace::calc_outputs(const Context& context) const {
  Eigen::Map<Eigen::VectorXd> y(context.output(0), c_.rows());
  Eigen::Map<const Eigen::VectorXd> x(context.discrete_state(), a_.rows());
  y.noalias() = c_ * x;
  if (has_feedthrough_) y.noalias() += d_ * Eigen::Map<const Eigen::VectorXd>(context.input(0), b_.cols());
}

void DiscreteStateSpace::update_discrete_state(const Context& context) const {
  const Eigen::Index n = a_.rows();
  Eigen::Map<Eigen::VectorXd> x(context.discrete_state(), n);
  Eigen::Map<Eigen::VectorXd> next(context.discrete_state() + n, n);
  next.noalias() = a_ * x;
  next.noalias() += b_ * Eigen::Map<const Eigen::VectorXd>(context.input(0), b_.cols());
  x = next;
}

void register_discrete_state_space(BlockRegistry& registry) {
  registry.add({"discrete_state_space", "discrete",
                "A discrete linear system x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], held between hits.",
                {{"in", "m = cols(B)", "the input u, sampled at the hits"}},
                {{"out", "p = rows(C)", "the output y; direct feedthrough only if D is nonzero"}},
                {{"A", "matrix", "", "n x n state matrix", "any"},
                 {"B", "matrix", "", "n x m input matrix (a column for one input: [[b1], [b2]])", "any"},
                 {"C", "matrix", "", "p x n output matrix", "any"},
                 {"D", "matrix", "zeros", "p x m feedthrough matrix", "any"},
                 {"x0", "vector", "zeros", "initial state x[0] (n values)", "any"},
                 {"period", "number (s)", "", "sample period, > 0", "s"},
                 {"offset", "number (s)", "0", "time of the first hit, in [0, period)", "s"}},
                "y[k] = C x[k] + D u[k];  x[k+1] = A x[k] + B u[k];  t_k = offset + k*period"},
               [](const BlockParameters& p) {
                 return std::make_unique<DiscreteStateSpace>(p.matrix("A"), p.matrix("B"), p.matrix("C"),
                                                             p.matrix("D", Eigen::MatrixXd()),
                                                             p.vector("x0", Eigen::VectorXd()), p.number("period"),
                                                             p.number("offset", 0.0));
               });
}

}  // namespace rigflow
