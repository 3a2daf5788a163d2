// The tlip plant's hard stops (blocks/plants/hard_stop.h): inelastic impacts on the floor and at
// the joint's ends, checked against the pendulum's energy from first principles
// (tlip_energy_reference.h), not against the block's own mass matrix:
//  - an impulse on one coordinate leaves the other coordinate's generalised momentum
//    p_j = dT/dq_j' unchanged (the floor touches the lower link, whose position depends on
//    theta1 alone; a joint stop is a torque between the links, which does work through theta2
//    alone), so the state after the impact follows from the state before it;
//  - without damping, back-EMF or voltage the energy is constant between impacts, held or free;
//  - a pendulum resting on a stop stays there exactly when the plant without stops would push
//    further into it, and otherwise moves as that plant does.
#include <cmath>
#include <cstdio>
#include <string>

#include "tests/blocks/plants/tlip_energy_reference.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace tlip_stops_test {

std::string exact_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// A pendulum with no damping, no back-EMF and `voltage` at the motor.
std::string pendulum(const std::string& stops, const std::string& initial, double t_end, double voltage = 0,
                     const std::string& solver = "") {
  return "rigflow: 1\nname: tlip_stops\nblocks:\n  motor: {type: constant, value: " + exact_text(voltage) +
         "}\n  plant: {type: tlip, B: 0, Kb: 0, " + stops + (stops.empty() ? "" : ", ") + "initial: " + initial +
         "}\nwires:\n  - motor.out -> plant.V\nlog: [plant.x]\nsimulation: {t_end: " + exact_text(t_end) +
         ", dt_out: 0.001, solver: {rtol: 1e-10, atol: 1e-12" + solver + "}}\n";
}

struct State {
  double theta1, rate1, theta2, rate2;
};
State state_at(const ResultTable& table, int row) {
  const int c = table.column("plant.x[0]");
  return {table.value(row, c), table.value(row, c + 1), table.value(row, c + 2), table.value(row, c + 3)};
}
State final_state(const std::string& yaml) {
  const ResultTable table = simulate_text(yaml);
  return state_at(table, table.rows() - 1);
}

const TlipParameters kNoLosses = [] {
  TlipParameters p;
  p.B = 0;
  p.Kb = 0;
  return p;
}();

double energy(const State& s) { return cartesian_energy(kNoLosses, s.theta1, s.rate1, s.theta2, s.rate2); }
double kinetic(const State& s) { return energy(s) - energy({s.theta1, 0, s.theta2, 0}); }
// p1 and p2: T is quadratic in the rates, so the central difference is exact up to rounding.
double momentum(const State& s, int which) {
  const double h = 1e-3;
  State up = s, down = s;
  (which == 0 ? up.rate1 : up.rate2) += h;
  (which == 0 ? down.rate1 : down.rate2) -= h;
  return (kinetic(up) - kinetic(down)) / (2 * h);
}
// The diagonal entry of the mass matrix of coordinate `which`: 2 T(unit rate of it alone).
double inertia(const State& s, int which) {
  return 2 * kinetic(which == 0 ? State{s.theta1, 1, s.theta2, 0} : State{s.theta1, 0, s.theta2, 1});
}

TEST(TlipStops, FallsOntoTheFloorLosingTheEnergyAnInelasticImpulseOnTheLowerLinkTakes) {
  const std::string stops = "tilt_stops: [-1.2, 1.2]", initial = "[0.137, -0.0015, -0.3517, 0]";
  const SimulationRun run = simulate_with_events(*compile_text(pendulum(stops, initial, 3)));
  ASSERT_EQ(run.events.size(), 1u) << "one impact, and it stays on the floor";
  const double impact = run.events[0];
  EXPECT_GT(impact, 0.5);
  const State before = final_state(pendulum(stops, initial, impact - 1e-7));
  const State just_after = final_state(pendulum(stops, initial, impact + 1e-7));
  EXPECT_GT(before.rate1, 1.0) << "it hits the floor moving";
  // theta2's momentum carries through the impact; theta1 stops on the floor.
  EXPECT_NEAR(momentum(just_after, 1), momentum(before, 1), 1e-6);
  EXPECT_EQ(just_after.theta1, 1.2);
  EXPECT_EQ(just_after.rate1, 0.0);
  // The state after, from the momentum alone: theta1' = 0, theta2' = p2 / m22.
  const State expected{1.2, 0, before.theta2, momentum(before, 1) / inertia(before, 1)};
  EXPECT_NEAR(just_after.rate2, expected.rate2, 1e-5);
  const double lost = energy(before) - energy(expected);
  EXPECT_GT(lost, 0.2 * kinetic(before)) << "an inelastic impact takes a good part of the kinetic energy";
  // Held on the floor, energy is conserved again (the floor's reaction does no work).
  const double start_energy = energy(state_at(run.table, 0));
  for (int r = 0; r < run.table.rows(); ++r) {
    const State s = state_at(run.table, r);
    const bool after = run.table.times()[r] > impact;
    EXPECT_NEAR(energy(s), after ? energy(expected) : start_energy, 1e-6) << "t = " << run.table.times()[r];
    if (after) {
      ASSERT_EQ(s.theta1, 1.2) << "t = " << run.table.times()[r];
      ASSERT_EQ(s.rate1, 0.0);
    }
  }
}

TEST(TlipStops, JointStopTakesTheRelativeRateAndKeepsTheLowerLinksMomentum) {
  const std::string stops = "joint_stops: [-0.5, 0.5]", initial = "[0, 0, 0.3, 3]";
  const SimulationRun run = simulate_with_events(*compile_text(pendulum(stops, initial, 0.3)));
  ASSERT_GE(run.events.size(), 1u);
  const double impact = run.events[0];
  const State before = final_state(pendulum(stops, initial, impact - 1e-7));
  const State just_after = final_state(pendulum(stops, initial, impact + 1e-7));
  EXPECT_GT(before.rate2, 1.0);
  EXPECT_NEAR(momentum(just_after, 0), momentum(before, 0), 1e-6);
  EXPECT_EQ(just_after.theta2, 0.5);
  EXPECT_EQ(just_after.rate2, 0.0);
  EXPECT_NEAR(just_after.rate1, momentum(before, 0) / inertia(before, 0), 1e-5);
  // Energy after the impact is conserved until the next event, whatever the joint does.
  const double next = run.events.size() > 1 ? run.events[1] : 1e9;
  const State expected{before.theta1, momentum(before, 0) / inertia(before, 0), 0.5, 0};
  EXPECT_GT(energy(before) - energy(expected), 0.2 * kinetic(before));
  for (int r = 0; r < run.table.rows(); ++r) {
    const double t = run.table.times()[r];
    if (t > impact && t < next) {
      EXPECT_NEAR(energy(state_at(run.table, r)), energy(expected), 1e-6) << "t = " << t;
    }
  }
}

// Resting on the floor at theta1 = 1.2 with the rates zero: held while the plant without stops
// would fall further, and moving exactly as that plant does when the motor lifts the link off.
TEST(TlipStops, RestingOnTheFloorItStaysOrLiftsOffAsThePlantWithoutStopsWould) {
  const std::string stops = "tilt_stops: [-1.2, 1.2]", initial = "[1.2, 0, -0.3, 0]";
  for (double voltage : {0.0, 12.0, -12.0}) {
    const ResultTable free = simulate_text(pendulum("", initial, 0.05, voltage));
    const ResultTable held = simulate_text(pendulum(stops, initial, 0.05, voltage));
    const bool lifts_off = state_at(free, 1).theta1 < 1.2;
    for (int r = 0; r < held.rows(); ++r) {
      const State f = state_at(free, r), h = state_at(held, r);
      if (!lifts_off) {
        ASSERT_EQ(h.theta1, 1.2) << "V = " << voltage << ", t = " << held.times()[r];
      } else if (f.theta1 < 1.2) {
        ASSERT_NEAR(h.theta1, f.theta1, 1e-7) << "V = " << voltage << ", t = " << held.times()[r];
        ASSERT_NEAR(h.theta2, f.theta2, 1e-7);
      }
    }
    if (voltage == 0.0) {
      EXPECT_FALSE(lifts_off) << "gravity alone keeps a fallen pendulum on the floor";
    }
  }
  // One of the two voltages turns the lower link up off the floor (the motor's reaction).
  const bool up = state_at(simulate_text(pendulum("", initial, 0.05, 12.0)), 1).theta1 < 1.2;
  const bool down = state_at(simulate_text(pendulum("", initial, 0.05, -12.0)), 1).theta1 < 1.2;
  EXPECT_NE(up, down) << "the test must see both a held and a lifted pendulum";
}

// The fixed-step path (rk4, as `rigflow rt` and the rig emulator integrate) notices the impact at
// the end of the step that passes the floor, and puts the pendulum on it.
TEST(TlipStops, FixedStepPutsThePendulumOnTheFloorAtTheEndOfTheStepThatPassesIt) {
  const std::string stops = "tilt_stops: [-1.2, 1.2]", initial = "[0.137, -0.0015, -0.3517, 0]";
  const ResultTable fixed = simulate_text(pendulum(stops, initial, 3, 0, ", method: rk4, step: 1e-3"));
  const ResultTable exact = simulate_text(pendulum(stops, initial, 3));
  int first_on_floor = -1;
  for (int r = 0; r < fixed.rows(); ++r) {
    const State s = state_at(fixed, r);
    ASSERT_LE(s.theta1, 1.2) << "never below the floor, t = " << fixed.times()[r];
    if (first_on_floor < 0 && s.theta1 == 1.2) first_on_floor = r;
    if (first_on_floor >= 0) {
      ASSERT_EQ(s.rate1, 0.0) << "t = " << fixed.times()[r];
    }
  }
  ASSERT_GT(first_on_floor, 0);
  const State end_fixed = state_at(fixed, fixed.rows() - 1), end_exact = state_at(exact, exact.rows() - 1);
  // The impact happens up to one step late, after a step's worth of fall: close, not equal.
  EXPECT_NEAR(energy(end_fixed), energy(end_exact), 0.02 * std::abs(energy(end_exact)) + 1e-3);
}

TEST(TlipStops, BadStopsArePlacedErrors) {
  auto error = [](const std::string& stops, const std::string& initial = "[0, 0, 0, 0]") {
    const std::string initial_key = initial.empty() ? "" : ", initial: " + initial;
    return load_error("rigflow: 1\nname: bad\nblocks:\n  plant: {type: tlip, " + stops + initial_key +
                      "}\n  motor: {type: constant, value: 0}\nwires:\n  - motor.out -> plant.V\n");
  };
  EXPECT_EQ(error("tilt_stops: [1, -1]").rfind("test.yaml:4:35: error: block 'plant': 'tilt_stops' must be increasing", 0),
            0u)
      << error("tilt_stops: [1, -1]");
  EXPECT_EQ(error("tilt_stops: [-1, .inf]").rfind("test.yaml:4:40: error: '.inf' is not a finite number", 0), 0u);
  EXPECT_NE(error("tilt_stops: [-1, 0, 1]").find("'tilt_stops' needs two values"), std::string::npos);
  EXPECT_NE(error("tilt_stops: [-2, 1]").find("'tilt_stops' lies outside the range of theta1"), std::string::npos);
  EXPECT_NE(error("joint_stops: [-4, 1]").find("'joint_stops' lies outside the range of theta2"), std::string::npos);
  EXPECT_NE(error("tilt_stops: [-80 deg, 80 deg]", "[1.5, 0, 0, 0]").find("the initial theta1 = 1.5 rad lies beyond"),
            std::string::npos);
  EXPECT_NE(error("joint_stops: [0.1, 0.5]", "").find("give 'initial'"), std::string::npos)
      << "the declared initial state, 0, lies beyond the joint's stops";
  const std::string beyond = error("joint_stops: [-0.5, 0.5]", "[0, 0, 0.7, 0]");
  EXPECT_EQ(beyond.rfind("test.yaml:4:58: error: block 'plant': the initial theta2 = 0.7 rad", 0), 0u) << beyond;
}

}  // namespace tlip_stops_test
}  // namespace rigflow::testing
