#include "sim/vehicle.hpp"

namespace gnc::sim {
namespace {

constexpr double gram_force_N = 1e-3 * 9.81;  // the thesis's g, so 225 gf matches its simulator

// Bench fit of one motor + ESC (digest section 4): command = (grams + a) / b, the command as a
// fraction of full throttle (b is about the grams at 100 %).
struct EscThrustFit {
  double a_g, b_g;
};

// Thrust at the simulator's 10 % minimum ESC command, averaged over the four measured motors.
double thesis_idle_thrust_N() {
  constexpr EscThrustFit fits[4] = {
      {+0.4455, 398.55}, {-1.6841, 396.23}, {-0.7114, 410.05}, {+3.1727, 432.18}};
  constexpr double min_command = 0.10;
  double mean_g = 0;
  for (const EscThrustFit& fit : fits) mean_g += (min_command * fit.b_g - fit.a_g) / 4.0;
  return mean_g * gram_force_N;  // about 40.6 gf = 0.398 N
}

}  // namespace

Vehicle thesis_quad() {
  Vehicle v;
  v.name = "thesis_quad";
  v.mass_kg = 0.588;
  v.inertia_kg_m2.diagonal() << 0.002390945, 0.003543197, 0.002317318;
  v.arm_x_m = {0.081, 0.081, 0.081, 0.081};
  v.arm_y_m = {0.076, 0.076, 0.080, 0.080};  // measured per motor, not the mask's 78.125 mm
  // The thesis left c = 0; 0.016 m lies in the 0.01-0.02 m typical of 6-inch props, on the
  // high side because its props are triple-bladed (more drag torque per unit thrust).
  v.yaw_coeff_m = 0.016;
  v.gravity_m_s2 = 9.81;
  // The thesis simulator's motor saturation (225 gf, digest section 4), not the bench's ~400 gf
  // at full throttle; 225 gf is about a 56 % command, inside the 0-60 % span of the linear fits.
  v.max_thrust_N.fill(0.225 * 1000.0 * gram_force_N);
  v.idle_thrust_N = thesis_idle_thrust_N();
  v.spin = thesis_equation_spin;  // reproduces the thesis's (4.22); check the real props' spin
  return v;
}

// Motor figures are not in the digest; they are our assumptions for a 65 mm-prop micro quad.
Vehicle rolling_spider() {
  Vehicle v;
  v.name = "rolling_spider";
  v.mass_kg = 0.0630;
  v.inertia_kg_m2.diagonal() << 0.00005829, 0.00007169, 0.0001;
  v.arm_x_m.fill(0.0441);
  v.arm_y_m.fill(0.0441);
  // Crazyflie 2.0's measured torque/thrust ratio, 0.005964 m for 46 mm props (Foerster 2015,
  // ETH system identification), scaled with prop diameter (c = (C_Q / C_T) D) to 65 mm.
  v.yaw_coeff_m = 0.0084;
  v.gravity_m_s2 = 9.81;
  v.max_thrust_N.fill(0.30);  // thrust-to-weight about 1.9, typical of toy-class micro quads
  v.idle_thrust_N = 0.0;
  v.spin = thesis_equation_spin;  // the thesis's (4.22), as for the thesis quad
  return v;
}

gnc_vehicle to_abi(const Vehicle& vehicle, double flight_rate_hz) {
  gnc_vehicle abi{};
  abi.struct_size = sizeof(gnc_vehicle);
  abi.mass_kg = static_cast<float>(vehicle.mass_kg);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      abi.inertia_kg_m2[3 * row + col] = static_cast<float>(vehicle.inertia_kg_m2(row, col));
    }
  }
  for (int i = 0; i < 4; ++i) {
    abi.arm_x_m[i] = static_cast<float>(vehicle.arm_x_m[i]);
    abi.arm_y_m[i] = static_cast<float>(vehicle.arm_y_m[i]);
    abi.max_thrust_N[i] = static_cast<float>(vehicle.max_thrust_N[i]);
  }
  abi.yaw_coeff_m = static_cast<float>(vehicle.yaw_coeff_m);
  abi.gravity_m_s2 = static_cast<float>(vehicle.gravity_m_s2);
  abi.idle_thrust_N = static_cast<float>(vehicle.idle_thrust_N);
  abi.flight_rate_hz = static_cast<float>(flight_rate_hz);
  for (int i = 0; i < 4; ++i)  // ABI 1.1: the spins the plant's yaw torque follows
    abi.rotor_spin[i] = vehicle.spin[i] == Spin::cw ? GNC_SPIN_CW : GNC_SPIN_CCW;
  return abi;
}

}  // namespace gnc::sim
