#include "sim/vehicle.hpp"

#include <doctest/doctest.h>

#include "sim/actuators.hpp"

using namespace gnc::sim;

TEST_CASE("sim/vehicle: the thesis quad carries the digest's figures") {
  const Vehicle quad = thesis_quad();
  CHECK(quad.mass_kg == 0.588);
  CHECK(quad.inertia_kg_m2.diagonal() == Eigen::Vector3d(0.002390945, 0.003543197, 0.002317318));
  CHECK(quad.inertia_kg_m2(0, 1) == 0.0);
  CHECK(quad.arm_x_m == std::array<double, 4>{0.081, 0.081, 0.081, 0.081});
  CHECK(quad.arm_y_m == std::array<double, 4>{0.076, 0.076, 0.080, 0.080});
  CHECK(quad.hover_thrust_N() == doctest::Approx(5.768).epsilon(1e-4));  // digest: 5.768 N
  for (const double max_N : quad.max_thrust_N) CHECK(max_N == doctest::Approx(0.225 * 9.81));
  // By hand: mean b = 409.2525, mean a = 0.305675, so 0.1 * 409.2525 - 0.305675 = 40.619575 gf.
  CHECK(quad.idle_thrust_N == doctest::Approx(40.619575e-3 * 9.81).epsilon(1e-12));
  CHECK(quad.yaw_coeff_m >= 0.01);  // the digest's typical 0.01-0.02 m for 6-inch props
  CHECK(quad.yaw_coeff_m <= 0.02);
}

TEST_CASE("sim/vehicle: both presets can hover and idle below hover") {
  for (const Vehicle& vehicle : {thesis_quad(), rolling_spider()}) {
    CAPTURE(vehicle.name);
    double max_total_N = 0;
    for (const double max_N : vehicle.max_thrust_N) max_total_N += max_N;
    CHECK(max_total_N > 1.2 * vehicle.hover_thrust_N());  // margin left to manoeuvre
    CHECK(4 * vehicle.idle_thrust_N < vehicle.hover_thrust_N());
    CHECK(vehicle.yaw_coeff_m > 0);
  }
  const Vehicle spider = rolling_spider();
  CHECK(spider.mass_kg == 0.0630);
  CHECK(spider.inertia_kg_m2.diagonal() == Eigen::Vector3d(0.00005829, 0.00007169, 0.0001));
  CHECK(spider.arm_x_m == std::array<double, 4>{0.0441, 0.0441, 0.0441, 0.0441});
  CHECK(spider.arm_y_m == std::array<double, 4>{0.0441, 0.0441, 0.0441, 0.0441});
}

TEST_CASE("sim/vehicle: to_abi copies every field as float with a row-major inertia") {
  Vehicle vehicle = thesis_quad();
  vehicle.inertia_kg_m2(0, 1) = 1e-5;  // asymmetric on purpose: reveals a transposed copy
  vehicle.inertia_kg_m2(1, 0) = 2e-5;
  vehicle.max_thrust_N = {2.0, 2.1, 2.2, 2.3};
  const gnc_vehicle abi = to_abi(vehicle, 119.0);
  CHECK(abi.struct_size == sizeof(gnc_vehicle));
  CHECK(abi.mass_kg == 0.588f);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      CHECK(abi.inertia_kg_m2[3 * row + col] == static_cast<float>(vehicle.inertia_kg_m2(row, col)));
    }
  }
  CHECK(abi.inertia_kg_m2[1] == 1e-5f);
  CHECK(abi.inertia_kg_m2[3] == 2e-5f);
  for (int i = 0; i < 4; ++i) {
    CHECK(abi.arm_x_m[i] == static_cast<float>(vehicle.arm_x_m[i]));
    CHECK(abi.arm_y_m[i] == static_cast<float>(vehicle.arm_y_m[i]));
    CHECK(abi.max_thrust_N[i] == static_cast<float>(vehicle.max_thrust_N[i]));
  }
  CHECK(abi.yaw_coeff_m == static_cast<float>(vehicle.yaw_coeff_m));
  CHECK(abi.gravity_m_s2 == 9.81f);
  CHECK(abi.idle_thrust_N == static_cast<float>(vehicle.idle_thrust_N));
  CHECK(abi.flight_rate_hz == 119.0f);
}

TEST_CASE("sim/vehicle: the presets' spins reproduce the thesis's yaw equation (4.22) bit for bit") {
  for (const Vehicle& vehicle : {thesis_quad(), rolling_spider()}) {
    CAPTURE(vehicle.name);
    CHECK(vehicle.spin == std::array<Spin, 4>{Spin::ccw, Spin::cw, Spin::ccw, Spin::cw});
    const std::array<double, 4> thrust_N{1.37, 1.51, 1.29, 1.44};
    const double c = vehicle.yaw_coeff_m;
    const double equation = c * (thrust_N[0] - thrust_N[1] + thrust_N[2] - thrust_N[3]);
    CHECK(wrench_from_motors(vehicle, thrust_N).moment_B_N_m.z() == equation);  // exactly
  }
}

TEST_CASE("sim/vehicle: a clockwise rotor (seen from above) yaws the airframe negative, a counter-clockwise one positive") {
  Vehicle vehicle = thesis_quad();
  vehicle.spin = {Spin::cw, Spin::ccw, Spin::cw, Spin::ccw};  // the thesis's wording
  // Motors 1 + 3 alone: both clockwise from above, so the airframe turns counter-clockwise
  // from above, negative yaw in the z-down frame: -c (T1 + T3).
  CHECK(wrench_from_motors(vehicle, {1.0, 0.0, 1.0, 0.0}).moment_B_N_m.z() == -2 * vehicle.yaw_coeff_m);
  CHECK(wrench_from_motors(vehicle, {0.0, 1.0, 0.0, 1.0}).moment_B_N_m.z() == 2 * vehicle.yaw_coeff_m);
  // Spin changes only the yaw row.
  const Wrench w = wrench_from_motors(vehicle, {1.0, 2.0, 3.0, 4.0});
  const Wrench preset = wrench_from_motors(thesis_quad(), {1.0, 2.0, 3.0, 4.0});
  CHECK(w.thrust_N == preset.thrust_N);
  CHECK(w.moment_B_N_m.head<2>() == preset.moment_B_N_m.head<2>());
  CHECK(w.moment_B_N_m.z() == -preset.moment_B_N_m.z());
}
