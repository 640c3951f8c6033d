#include "sim/rotation.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

using gnc::sim::euler_rates_from_body_rates;
using gnc::sim::rotation_BI;
using gnc::sim::wrap_angle;

namespace {

constexpr double pi = std::numbers::pi;

// Passive elementary rotations, written out independently of the implementation.
Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

// A dozen flops per entry: anything beyond a few ulps of 1 is a wrong formula.
constexpr double roundoff = 1e-14;

// Inverse of R_BI = Rx Ry Rz for |theta| < pi/2.
Eigen::Vector3d euler_from_R_BI(const Eigen::Matrix3d& R_BI) {
  return {std::atan2(R_BI(1, 2), R_BI(2, 2)), -std::asin(R_BI(0, 2)),
          std::atan2(R_BI(0, 1), R_BI(0, 0))};
}

}  // namespace

TEST_CASE("sim/rotation: R_BI is a proper orthonormal matrix for any attitude") {
  for (const Eigen::Vector3d& euler : {Eigen::Vector3d(0.3, -0.7, 2.9),
                                       Eigen::Vector3d(-3.0, 1.4, -1.1),
                                       Eigen::Vector3d(1.0, 0.2, 0.5)}) {
    const Eigen::Matrix3d R_BI = rotation_BI(euler[0], euler[1], euler[2]);
    CHECK((R_BI * R_BI.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < roundoff);
    CHECK(std::abs(R_BI.determinant() - 1.0) < roundoff);
  }
}

TEST_CASE("sim/rotation: single-axis R_BI maps inertial axes to where a pilot sees them") {
  const Eigen::Vector3d north(1, 0, 0), down(0, 0, 1);
  // Yawed 90 deg right: north is off the left wing (body -y).
  CHECK((rotation_BI(0, 0, pi / 2) * north - Eigen::Vector3d(0, -1, 0)).norm() < roundoff);
  // Nose 90 deg up: down is toward the tail (body -x).
  CHECK((rotation_BI(0, pi / 2, 0) * down - Eigen::Vector3d(-1, 0, 0)).norm() < roundoff);
  // Rolled 90 deg right-wing-down: down is along the right wing (body +y).
  CHECK((rotation_BI(pi / 2, 0, 0) * down - Eigen::Vector3d(0, 1, 0)).norm() < roundoff);

  const double a = 0.4;
  CHECK((rotation_BI(a, 0, 0) - Rx(a)).cwiseAbs().maxCoeff() < roundoff);
  CHECK((rotation_BI(0, a, 0) - Ry(a)).cwiseAbs().maxCoeff() < roundoff);
  CHECK((rotation_BI(0, 0, a) - Rz(a)).cwiseAbs().maxCoeff() < roundoff);
}

TEST_CASE("sim/rotation: R_BI applies yaw first then pitch then roll") {
  const double phi = 0.5, theta = -0.3, psi = 1.2;
  const Eigen::Matrix3d R_BI = rotation_BI(phi, theta, psi);
  CHECK((R_BI - Rx(phi) * Ry(theta) * Rz(psi)).cwiseAbs().maxCoeff() < roundoff);
  // The opposite order is a different attitude (guards against a transposed composition).
  CHECK((R_BI - Rz(psi) * Ry(theta) * Rx(phi)).cwiseAbs().maxCoeff() > 0.1);
  // The nose points along heading psi, raised by theta: body x in inertial axes.
  const Eigen::Vector3d nose_I = R_BI.transpose() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d expected(std::cos(theta) * std::cos(psi), std::cos(theta) * std::sin(psi),
                                 -std::sin(theta));
  CHECK((nose_I - expected).norm() < roundoff);
}

TEST_CASE("sim/rotation: wrap_angle maps onto the half-open interval from minus pi to pi") {
  CHECK(wrap_angle(pi) == pi);
  CHECK(wrap_angle(-pi) == pi);
  CHECK(wrap_angle(0.0) == 0.0);
  CHECK(wrap_angle(1.0) == 1.0);  // inside the range: untouched, bit for bit
  CHECK(wrap_angle(-1.0) == -1.0);
  // Off the ends: one 2 pi subtraction carries a few ulps of pi.
  CHECK(wrap_angle(1.5 * pi) == doctest::Approx(-0.5 * pi).epsilon(1e-14));
  CHECK(wrap_angle(-1.5 * pi) == doctest::Approx(0.5 * pi).epsilon(1e-14));
  CHECK(std::abs(wrap_angle(2 * pi)) < 1e-15);
  CHECK(wrap_angle(pi + 1e-9) == doctest::Approx(-pi + 1e-9).epsilon(1e-14));
  const double many_turns = 100.0;  // 15.9 turns
  const double wrapped = wrap_angle(many_turns);
  CHECK(wrapped > -pi);
  CHECK(wrapped <= pi);
  CHECK(wrapped == doctest::Approx(many_turns - 16 * 2 * pi).epsilon(1e-13));
}

TEST_CASE("sim/rotation: wrap_angle equals remainder()'s wrap bit for bit, inside the range too") {
  // The angles inside skip remainder(): it would have returned them unchanged.
  for (double angle_rad : {std::nextafter(pi, 0.0), std::nextafter(-pi, 0.0), -0.0, 1e-300}) {
    CHECK(wrap_angle(angle_rad) == angle_rad);
    CHECK(std::signbit(wrap_angle(angle_rad)) == std::signbit(angle_rad));
  }
  for (int k = -40000; k <= 40000; ++k) {
    const double angle_rad = k * (4 * pi / 40000);  // four turns, either way
    const double wrapped = std::remainder(angle_rad, 2 * pi);
    REQUIRE(wrap_angle(angle_rad) == (wrapped <= -pi ? wrapped + 2 * pi : wrapped));
  }
}

TEST_CASE("sim/rotation: Euler rates equal body rates at zero attitude") {
  // sin(0) and cos(0) are exact, so the identity is too.
  CHECK(euler_rates_from_body_rates(0, 0) == Eigen::Matrix3d::Identity());
}

TEST_CASE("sim/rotation: Euler rates match the attitude change under a constant body rate") {
  const double phi = 0.4, theta = -0.6, psi = 2.0;
  const Eigen::Vector3d omega_B_rad_s(0.7, -1.3, 0.9);
  const Eigen::Matrix3d R_IB0 = rotation_BI(phi, theta, psi).transpose();
  // Rigid rotation at a constant body rate: R_IB(t) = R_IB(0) exp([omega_B]x t).
  const auto attitude_at = [&](double t_s) {
    const Eigen::Matrix3d R_IB =
        R_IB0 * Eigen::AngleAxisd(omega_B_rad_s.norm() * t_s, omega_B_rad_s.normalized())
                    .toRotationMatrix();
    return euler_from_R_BI(R_IB.transpose());
  };
  const double h_s = 1e-5;
  const Eigen::Vector3d euler_rates_fd = (attitude_at(h_s) - attitude_at(-h_s)) / (2 * h_s);
  const Eigen::Vector3d euler_rates = euler_rates_from_body_rates(phi, theta) * omega_B_rad_s;
  // Central difference: truncation ~h^2 = 1e-10, cancellation ~1e-16 / h = 1e-11.
  CHECK((euler_rates_fd - euler_rates).cwiseAbs().maxCoeff() < 1e-8);
}
