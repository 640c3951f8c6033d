// Rigid-body quadcopter dynamics of the thesis (digest section 3): the nonlinear 12-state model
// and its linearisation about hover, and a fixed-step RK4 integrator: pure functions, and the
// Integrator that carries one vehicle's attitude from step to step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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

// How the nonlinear model integrates attitude. `quaternion`: a unit quaternion q_IB, renormalised
// every step, from which the state's Euler angles are worked out (no singularity: it flies
// through theta = +-90 deg). `euler`: the thesis's Euler-angle kinematics (singular at
// theta = +-90 deg), kept to reproduce its verification cases bit for bit. The linear model is
// Euler by construction.
enum class Attitude { euler, quaternion };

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
  void set(const State& x_new, const EulerTrig& trig);  // trig: x_new's, worked out elsewhere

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

// What acts on the body over one step when it changes within the step. A lagging motor's thrust
// follows its exact first-order response to the held command, so the rotors' wrench is given at
// the instants the RK4 stages sample (the step's start, middle and end); linear drag follows
// each stage's velocity. Both make the step 4th order where a wrench held at the step's start
// was 1st. The external force other than drag (gravity's change with height) stays held.
struct StepInput {
  explicit StepInput(const Wrench& held) : start(held), middle(held), end(held) {}  // held over the step

  Wrench start;  // everything at the step's start, drag at the start's velocity included
  // The rotors' thrust and moment at dt / 2 and dt (their external force is not used); only
  // read when rotors_vary.
  Wrench middle, end;
  bool rotors_vary = false;
  double drag_coeff_N_s_m = 0;  // > 0: the drag -k (v - wind) of start's changes with v
};

// One vehicle's integration: the model, the attitude representation and what is carried from
// one step to the next (the Euler trig, the quaternion). Each step takes the state the previous
// one produced; angles changed in between (ground contact) are taken up afresh.
class Integrator {
 public:
  Integrator(Model model, Attitude attitude) : model_(model), attitude_(attitude) {}

  // x at t to x at t + dt_s. With the input constant over the step (rotors_vary false, no drag)
  // and Euler attitude it is exactly rk4_step(model, vehicle, x, input.start, dt_s, carry).
  State step(const Vehicle& vehicle, const State& x, const StepInput& input, double dt_s);
  // The sin and cos of x's Euler angles, carried when x is the state step() produced last.
  const EulerTrig& trig(const State& x) { return trig_.of(x); }

 private:
  State quaternion_step(const Vehicle& vehicle, const State& x, const StepInput& input, double dt_s);

  Model model_;
  Attitude attitude_;
  TrigCarry trig_;
  // Quaternion attitude: q_IB (body to inertial) and the Euler angles it was reported as; the
  // state's angles differing from those means they were set from outside, and q is rebuilt.
  Eigen::Quaterniond q_IB_ = Eigen::Quaterniond::Identity();
  double q_angles_[3] = {NAN, NAN, NAN};
};

// q_IB of the Euler angles [phi theta psi] (R_IB = Rz(psi) Ry(theta) Rx(phi) as active rotations).
Eigen::Quaterniond quaternion_IB(double phi_rad, double theta_rad, double psi_rad);

}  // namespace gnc::sim
