#pragma once
// Classic fourth-order Runge-Kutta step with the input held over the step.

namespace fcs {

/// One RK4 step of dx/dt = f(x) of length h. State is any fixed-size Eigen vector.
template <class State, class Derivative>
State rk4Step(const State& x, double h, Derivative&& f) {
  const State k1 = f(x);
  const State k2 = f(State(x + 0.5 * h * k1));
  const State k3 = f(State(x + 0.5 * h * k2));
  const State k4 = f(State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace fcs
