// Explicit one-step integrators for the 2D flight model, state y = (x, z, vx, vz).
//
// These few lines are written here rather than taken from Boost.Odeint because the flight
// must stop exactly at valve switching times and locate events (leaving the jet, crossing
// the container opening) by re-taking a partial step from the same start state; each
// function below is therefore a pure "one step of size h from y" with no hidden state.
#pragma once

#include <Eigen/Core>
#include <string>

namespace sorter::engine {

enum class Integrator {
  kForwardEuler = 1,     // order 1, the seed's choice (1e-4 s)
  kHeun = 2,             // explicit trapezoid, order 2
  kRungeKutta4 = 3,      // classic RK4, order 4
  kDormandPrince45 = 4,  // adaptive, order 5 with a 4th-order error estimate
};

const char* IntegratorName(Integrator i);
bool ParseIntegrator(const std::string& name, Integrator* out);
int IntegratorOrder(Integrator i);

using State4 = Eigen::Vector4d;

template <class Rhs>
State4 StepForwardEuler(const Rhs& f, const State4& y, double h) {
  return y + h * f(y);
}

template <class Rhs>
State4 StepHeun(const Rhs& f, const State4& y, double h) {
  const State4 k1 = f(y);
  const State4 k2 = f(y + h * k1);
  return y + 0.5 * h * (k1 + k2);
}

template <class Rhs>
State4 StepRungeKutta4(const Rhs& f, const State4& y, double h) {
  const State4 k1 = f(y);
  const State4 k2 = f(y + 0.5 * h * k1);
  const State4 k3 = f(y + 0.5 * h * k2);
  const State4 k4 = f(y + h * k3);
  return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// One Dormand-Prince 5(4) step; *error receives the difference of the two embedded
// solutions (an estimate of the local error of the 4th-order one).
template <class Rhs>
State4 StepDormandPrince45(const Rhs& f, const State4& y, double h, State4* error) {
  const State4 k1 = f(y);
  const State4 k2 = f(y + h * (1.0 / 5.0) * k1);
  const State4 k3 = f(y + h * (3.0 / 40.0 * k1 + 9.0 / 40.0 * k2));
  const State4 k4 = f(y + h * (44.0 / 45.0 * k1 - 56.0 / 15.0 * k2 + 32.0 / 9.0 * k3));
  const State4 k5 = f(y + h * (19372.0 / 6561.0 * k1 - 25360.0 / 2187.0 * k2 + 64448.0 / 6561.0 * k3 -
                               212.0 / 729.0 * k4));
  const State4 k6 = f(y + h * (9017.0 / 3168.0 * k1 - 355.0 / 33.0 * k2 + 46732.0 / 5247.0 * k3 +
                               49.0 / 176.0 * k4 - 5103.0 / 18656.0 * k5));
  const State4 y5 = y + h * (35.0 / 384.0 * k1 + 500.0 / 1113.0 * k3 + 125.0 / 192.0 * k4 -
                             2187.0 / 6784.0 * k5 + 11.0 / 84.0 * k6);
  const State4 k7 = f(y5);
  const State4 y4 = y + h * (5179.0 / 57600.0 * k1 + 7571.0 / 16695.0 * k3 + 393.0 / 640.0 * k4 -
                             92097.0 / 339200.0 * k5 + 187.0 / 2100.0 * k6 + 1.0 / 40.0 * k7);
  if (error) *error = y5 - y4;
  return y5;
}

}  // namespace sorter::engine
