// The momentum-balancing pendulum loop of diagrams/tlip_momentum.yaml (paper 000, Fig. 4) as
// a hand-written SUNDIALS CVODE program: the baseline of bench/tlip_bench.cc and an
// independent check of the tlip block (tests/bench/tlip_handwritten_test.cc).
//
// The equations are written here from the paper's equation (1) with the errata of
// /work/shared/notes/papers.md (J1, J2 linear in M1; theta1'^2 in C row 2; back-EMF as
// damping), not by calling the tlip block. Only numbers come from outside: the plant's
// parameters, the gyro range, the initial state and the LQR gain K (the gain is a design
// result, obtained from the diagram so that both programs run the same controller).
// The trim (equation (4), cos form, and V0) is recomputed here.
//
// Loop: the rate gyro clips theta1' to [-range, range] (modes linear/below/above, switched at
// zero crossings located by CVODE's root finder, CVODE re-initialised after each, as the
// diagram's saturation block does); u = V0 - K (measured - x_eq).
// Solver settings as rigflow uses them for a diagram with zero crossings: BDF, dense direct
// linear solver with a difference-quotient Jacobian, steps bounded by the output interval,
// stop time at the end, outputs interpolated (CV_NORMAL).
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace tlip_handwritten {

struct Physical {  // Table 1 of paper 000, SI
  double m1, m2, m3, m4, l1, l2, J1, J2, J3, J4, Jm, B, Kt, Kb, R, g;
};

struct Problem {
  Physical p;
  double gyro_range;            // rad/s
  double theta2_trim;           // rad, the waist angle the LQR was designed at
  std::array<double, 4> K;      // u = V0 - K (x - x_eq)
  std::array<double, 4> x0;     // initial state [theta1, theta1', theta2, theta2']
  double t_end, dt_out, rtol, atol;
};

// What the diagram logs, in its order: plant.x (4), gyro.out, controller.u,
// plant.center_of_mass_angle.
using LoggedRow = std::array<double, 7>;

struct Trajectory {
  std::vector<double> times;
  std::vector<LoggedRow> rows;  // at every output time
  long steps = 0, rhs_evaluations = 0, events = 0;
};

// The pendulum's equations of motion with the controller closed around them.
class Loop {
 public:
  explicit Loop(const Problem& problem) : problem_(problem) {
    const Physical& p = problem.p;
    const double half1 = p.l1 / 2, half2 = p.l2 / 2;
    // Kinetic energy = M1 th1'^2 + M2 (th1' + th2')^2 + M3 cos(th2) th1' (th1' + th2') + Jm th2'^2 / 2.
    M1_ = (p.m1 * half1 * half1 + p.J1 + (p.m2 + p.m3 + p.m4) * p.l1 * p.l1 + p.J2) / 2;
    M2_ = (p.m3 * half2 * half2 + p.J3 + p.m4 * p.l2 * p.l2 + p.J4) / 2;
    M3_ = p.l1 * p.l2 * (p.m3 / 2 + p.m4);
    // Potential energy = -M4 cos(th1) - M5 cos(th1 + th2).
    M4_ = -p.g * p.l1 * (p.m1 / 2 + p.m2 + p.m3 + p.m4);
    M5_ = -p.g * p.l2 * (p.m3 / 2 + p.m4);
    torque_per_volt_ = p.Kt / p.R;
    damping_ = p.B + p.Kt * p.Kb / p.R;
    // Equilibrium with the waist at theta2_trim: gravity's torque on the lower link vanishes,
    // M4 sin th1 + M5 sin(th1 + th2) = 0, and the motor holds the upper link.
    const double th2 = problem.theta2_trim;
    // sin th1 (M4 + M5 cos th2) = -M5 sin th2 cos th1 (equation (4), cos form).
    const double th1 = std::atan(-M5_ * std::sin(th2) / (M4_ + M5_ * std::cos(th2)));
    x_eq_ = {th1, 0.0, th2, 0.0};
    V0_ = M5_ * std::sin(th1 + th2) / torque_per_volt_;
  }

  const std::array<double, 4>& equilibrium() const { return x_eq_; }
  double trim_voltage() const { return V0_; }

  // The gyro's mode: 0 passes theta1', -1 / +1 hold the lower / upper limit.
  int gyro_mode = 0;

  double measured_rate(double rate) const {
    return gyro_mode < 0 ? -problem_.gyro_range : gyro_mode > 0 ? problem_.gyro_range : rate;
  }

  double voltage(const double* x) const {
    const double measured[4] = {x[0], measured_rate(x[1]), x[2], x[3]};
    double u = V0_;
    for (int j = 0; j < 4; ++j) u -= problem_.K[j] * (measured[j] - x_eq_[j]);
    return u;
  }

  void derivatives(const double* x, double* dx) const {
    const double th1 = x[0], w1 = x[1], th2 = x[2], w2 = x[3];
    const double c2 = std::cos(th2), s2 = std::sin(th2);
    const double top = std::sin(th1 + th2);
    // Mass matrix [[a, b], [b, d]] and generalised forces f (everything but inertia moved right).
    const double a = 2 * (M1_ + M2_) + 2 * M3_ * c2, b = 2 * M2_ + M3_ * c2, d = 2 * M2_ + problem_.p.Jm;
    const double f1 = M3_ * s2 * w2 * (2 * w1 + w2) - M4_ * std::sin(th1) - M5_ * top;
    const double f2 = torque_per_volt_ * voltage(x) - M3_ * s2 * w1 * w1 - damping_ * w2 - M5_ * top;
    const double inverse_det = 1.0 / (a * d - b * b);
    dx[0] = w1;
    dx[1] = (d * f1 - b * f2) * inverse_det;
    dx[2] = w2;
    dx[3] = (a * f2 - b * f1) * inverse_det;
  }

  // Angle of the whole pendulum's centre of mass from the vertical through the edge: its
  // horizontal and vertical offsets are proportional to the gravity torques' sine and cosine
  // terms, -M4 sin th1 - M5 sin(th1 + th2) and -M4 cos th1 - M5 cos(th1 + th2).
  double center_of_mass_angle(const double* x) const {
    return std::atan2(-M4_ * std::sin(x[0]) - M5_ * std::sin(x[0] + x[2]),
                      -M4_ * std::cos(x[0]) - M5_ * std::cos(x[0] + x[2]));
  }

  LoggedRow logged(const double* x) const {
    return {x[0], x[1], x[2], x[3], measured_rate(x[1]), voltage(x), center_of_mass_angle(x)};
  }

  // Zero crossings of the gyro's edges: theta1' + range, theta1' - range.
  void edges(const double* x, double* g) const {
    g[0] = x[1] + problem_.gyro_range;
    g[1] = x[1] - problem_.gyro_range;
  }

  // After edge `index` fired in `direction`; then the value decides wherever it is clear.
  void cross(int index, int direction, double rate) {
    if (index == 0) gyro_mode = direction < 0 ? -1 : 0;
    else gyro_mode = direction > 0 ? 1 : 0;
    settle(rate);
  }
  void settle(double rate) {
    if (rate < -problem_.gyro_range) gyro_mode = -1;
    else if (rate > problem_.gyro_range) gyro_mode = 1;
    else if (rate > -problem_.gyro_range && rate < problem_.gyro_range) gyro_mode = 0;
  }

 private:
  const Problem& problem_;
  double M1_, M2_, M3_, M4_, M5_, torque_per_volt_, damping_, V0_;
  std::array<double, 4> x_eq_;
};

inline int loop_rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
  static_cast<const Loop*>(user)->derivatives(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

inline int loop_roots(realtype, N_Vector y, realtype* g, void* user) {
  static_cast<const Loop*>(user)->edges(N_VGetArrayPointer(y), g);
  return 0;
}

inline void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string(what) + " failed with flag " + std::to_string(flag));
}

// Integrates the loop from problem.x0 over [0, t_end], recording what the diagram logs every dt_out.
inline Trajectory simulate(const Problem& problem) {
  Loop loop(problem);
  SUNContext context;
  check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(4, context);
  double* x = N_VGetArrayPointer(y);
  for (int i = 0; i < 4; ++i) x[i] = problem.x0[i];
  loop.settle(x[1]);
  void* cvode = CVodeCreate(CV_BDF, context);
  SUNMatrix matrix = SUNDenseMatrix(4, 4, context);
  SUNLinearSolver linear = SUNLinSol_Dense(y, matrix, context);
  check(CVodeInit(cvode, loop_rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(cvode, &loop), "CVodeSetUserData");
  check(CVodeSStolerances(cvode, problem.rtol, problem.atol), "CVodeSStolerances");
  check(CVodeSetLinearSolver(cvode, linear, matrix), "CVodeSetLinearSolver");
  check(CVodeSetMaxStep(cvode, problem.dt_out), "CVodeSetMaxStep");
  check(CVodeSetStopTime(cvode, problem.t_end), "CVodeSetStopTime");
  check(CVodeRootInit(cvode, 2, loop_roots), "CVodeRootInit");

  Trajectory out;
  const long outputs = std::lround(problem.t_end / problem.dt_out);
  out.times.reserve(static_cast<size_t>(outputs) + 1);
  out.rows.reserve(static_cast<size_t>(outputs) + 1);
  out.times.push_back(0.0);
  out.rows.push_back(loop.logged(x));
  auto count_steps = [&] {  // CVodeReInit zeroes the counters
    long steps = 0, rhs = 0;
    CVodeGetNumSteps(cvode, &steps);
    CVodeGetNumRhsEvals(cvode, &rhs);
    out.steps += steps, out.rhs_evaluations += rhs;
  };
  double t = 0.0;
  for (long k = 1; k <= outputs;) {
    const double t_out = k == outputs ? problem.t_end : static_cast<double>(k) * problem.dt_out;
    const int flag = CVode(cvode, t_out, y, &t, CV_NORMAL);
    check(flag, "CVode");
    if (flag == CV_ROOT_RETURN) {
      int fired[2] = {0, 0};
      check(CVodeGetRootInfo(cvode, fired), "CVodeGetRootInfo");
      for (int i = 0; i < 2; ++i)
        if (fired[i] != 0) loop.cross(i, fired[i], x[1]);
      ++out.events;
      count_steps();
      check(CVodeReInit(cvode, t, y), "CVodeReInit");
      if (t < t_out - 1e-12 * std::fmax(1.0, t_out)) continue;
    }
    out.times.push_back(t_out);
    out.rows.push_back(loop.logged(x));
    ++k;
  }
  count_steps();
  CVodeFree(&cvode);
  SUNLinSolFree(linear);
  SUNMatDestroy(matrix);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return out;
}

}  // namespace tlip_handwritten
