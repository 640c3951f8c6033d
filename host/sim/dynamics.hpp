// Rigid-body quadcopter dynamics of the thesis (digest section 3): the nonlinear 12-state model
// and its linearisation about hover, and a fixed-step RK4 integrator. Pure functions.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "sim/rotation.hpp"
#include "sim/vehicle.hpp"

namespace gnc::sim {

// [x y z phi theta psi x_dot y_dot z_dot p q r]: position and velocity in the inertial frame I
// (z down), Euler angles (yaw-pitch-roll), body rates.
using State = Eigen::Matrix<double, 12, 1>;
enum StateIndex { X = 0, Y, Z, PHI, THETA, PSI, VX, VY, VZ, P, Q, R };

struct Wrench {
  double thrust_N = 0;                                        // total, along -z_B
  Eigen::Vector3d moment_B_N_m = Eigen::Vector3d::Zero();     // tau_phi, tau_theta, tau_psi
  // Any other force on the body in the inertial frame: aerodynamic drag, and the departure of
  // gravity from the vehicle's g in the dynamic environment.
  Eigen::Vector3d external_force_I_N = Eigen::Vector3d::Zero();
};

enum class Model { linear, nonlinear };

// d/dt of the state. The linear model works on deviations from hover trim: it uses
// thrust_N - m g, and the state itself as the deviation (trim is at the origin, psi = 0).
// Both use only the diagonal of the inertia (digest section 3); the nonlinear model is singular
// at theta = +-pi/2 (Euler-angle kinematics).
State state_derivative(Model model, const Vehicle& vehicle, const State& x, const Wrench& u);
// The same with the sin and cos of x's Euler angles given.
State state_derivative(Model model, const Vehicle& vehicle, const State& x,
                       const EulerTrig& trig, const Wrench& u);

EulerTrig euler_trig(const State& x);

// The Euler-angle trig of the state the integrator produced last, carried from one step to the
// next by angle addition instead of three sincos per step. Computed afresh every 32 steps (so
// rounding cannot build up past about 1e-15) and whenever the angles were changed from outside
// (ground contact). One per simulated vehicle.
class TrigCarry {
 public:
  const EulerTrig& of(const State& x);  // sin and cos of x's angles
  void advance(const State& x_new);     // x_new: the state a step from of()'s state reached

 private:
  static constexpr int refresh_steps = 32;
  double angles_[3] = {NAN, NAN, NAN};  // the angles trig_ belongs to; NaN: none yet
  EulerTrig trig_{};
  int steps_ = 0;
};

// One classical 4th-order Runge-Kutta step of length dt_s with u held constant.
State rk4_step(Model model, const Vehicle& vehicle, const State& x, const Wrench& u, double dt_s);
// The same, taking the step's starting trig from `carry` and carrying it to the result.
State rk4_step(Model model, const Vehicle& vehicle, const State& x, const Wrench& u, double dt_s,
               TrigCarry& carry);

}  // namespace gnc::sim
