#include "blocks/continuous/state_space.h"

#include <stdexcept>
#include <string>

namespace rigflow {

namespace {

std::string shape(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

}  // namespace

void check_state_space_shapes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                              Eigen::MatrixXd& d, Eigen::VectorXd& x0) {
  if (a.rows() != a.cols()) throw std::invalid_argument("'A' must be square (n x n), got " + shape(a));
  const Eigen::Index n = a.rows();
  if (b.cols() == 0) throw std::invalid_argument("'B' must have at least one column (one per input)");
  if (c.rows() == 0) throw std::invalid_argument("'C' must have at least one row (one per output)");
  if (b.rows() != n)
    throw std::invalid_argument("'B' is " + shape(b) + " but 'A' is " + shape(a) + ": B needs " +
                                std::to_string(n) + " rows, one per state");
  if (c.cols() != n)
    throw std::invalid_argument("'C' is " + shape(c) + " but 'A' is " + shape(a) + ": C needs " +
                                std::to_string(n) + " columns, one per state");
  if (d.size() == 0) d = Eigen::MatrixXd::Zero(c.rows(), b.cols());
  if (d.rows() != c.rows() || d.cols() != b.cols())
    throw std::invalid_argument("'D' is " + shape(d) + " but 'C' is " + shape(c) + " and 'B' is " + shape(b) +
                                ": D needs rows(C) x cols(B) = " + std::to_string(c.rows()) + "x" +
                                std::to_string(b.cols()));
  if (x0.size() == 0) x0 = Eigen::VectorXd::Zero(n);
  if (x0.size() != n)
    throw std::invalid_argument("'x0' has " + std::to_string(x0.size()) + " values but 'A' is " + shape(a) +
                                ": x0 needs " + std::to_string(n) + ", one per state");
}

StateSpace::StateSpace(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                       const Eigen::MatrixXd& d, const Eigen::VectorXd& x0)
    : a_(a), b_(b), c_(c), d_(d) {
  Eigen::VectorXd initial = x0;
  check_state_space_shapes(a_, b_, c_, d_, initial);
  has_feedthrough_ = (d_.array() != 0.0).any();
  declare_input("in", static_cast<int>(b_.cols()));
  declare_output("out", static_cast<int>(c_.rows()), has_feedthrough_ ? Feedthrough::kAll : Feedthrough::kNone);
  declare_continuous_state(initial);
}

// Two separate products written straight into the output: no temporaries, so no allocation.
void StateSpace::calc_outputs(const Context& context) const {
  Eigen::Map<Eigen::VectorXd> y(context.output(0), c_.rows());
  Eigen::Map<const Eigen::VectorXd> x(context.state(), a_.rows());
  y.noalias() = c_ * x;
  if (has_feedthrough_) y.noalias() += d_ * Eigen::Map<const Eigen::VectorXd>(context.input(0), b_.cols());
}

void StateSpace::calc_derivatives(const Context& context) const {
  Eigen::Map<Eigen::VectorXd> dx(context.derivative(), a_.rows());
  Eigen::Map<const Eigen::VectorXd> x(context.state(), a_.rows());
  dx.noalias() = a_ * x;
  dx.noalias() += b_ * Eigen::Map<const Eigen::VectorXd>(context.input(0), b_.cols());
}

namespace state_space_cc {  // named: the blocks are compiled in unity batches

// Visits the nonzero entries of m in row-major order.
template <typename Visit>
void for_nonzeros(const Eigen::MatrixXd& m, Visit&& visit) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (m(r, c) != 0.0) visit(static_cast<int>(r), static_cast<int>(c), m(r, c));
}

}  // namespace state_space_cc

std::optional<BlockJacobianPattern> StateSpace::jacobian_pattern() const {
  BlockJacobianPattern p;
  state_space_cc::for_nonzeros(c_, [&](int r, int c, double) { p.output_state.emplace_back(r, c); });
  state_space_cc::for_nonzeros(d_, [&](int r, int c, double) { p.output_input.emplace_back(r, c); });
  state_space_cc::for_nonzeros(a_, [&](int r, int c, double) { p.derivative_state.emplace_back(r, c); });
  state_space_cc::for_nonzeros(b_, [&](int r, int c, double) { p.derivative_input.emplace_back(r, c); });
  return p;
}

void StateSpace::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  int k = 0;
  state_space_cc::for_nonzeros(c_, [&](int, int, double v) { values.output_state[k++] = v; });
  k = 0;
  state_space_cc::for_nonzeros(d_, [&](int, int, double v) { values.output_input[k++] = v; });
  k = 0;
  state_space_cc::for_nonzeros(a_, [&](int, int, double v) { values.derivative_state[k++] = v; });
  k = 0;
  state_space_cc::for_nonzeros(b_, [&](int, int, double v) { values.derivative_input[k++] = v; });
}

void register_state_space(BlockRegistry& registry) {
  registry.add({"state_space", "continuous", "A continuous linear system dx/dt = A x + B u, y = C x + D u.",
                {{"in", "m = cols(B)", "the input u"}},
                {{"out", "p = rows(C)", "the output y; direct feedthrough only if D is nonzero"}},
                {{"A", "matrix", "", "n x n state matrix", "any"},
                 {"B", "matrix", "", "n x m input matrix (a column for one input: [[b1], [b2]])", "any"},
                 {"C", "matrix", "", "p x n output matrix", "any"},
                 {"D", "matrix", "zeros", "p x m feedthrough matrix", "any"},
                 {"x0", "vector", "zeros", "initial state (n values)", "any"}},
                "dx/dt = A x + B u;  y = C x + D u"},
               [](const BlockParameters& p) {
                 return std::make_unique<StateSpace>(p.matrix("A"), p.matrix("B"), p.matrix("C"),
                                                     p.matrix("D", Eigen::MatrixXd()),
                                                     p.vector("x0", Eigen::VectorXd()));
               });
}

}  // namespace rigflow
