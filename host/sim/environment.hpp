// The air and gravity the vehicle flies in (digest section 5, "Environment"): `constant` keeps
// g and air density fixed, `dynamic` lets them vary with altitude (inverse-square gravity, the
// ISA troposphere). Heights are above the ground reference (h = -z); the launch site's altitude
// above mean sea level is configured. Pure functions.
#pragma once

namespace gnc::sim {

enum class EnvironmentModel { constant, dynamic };

struct EnvironmentConfig {
  EnvironmentModel model = EnvironmentModel::constant;
  double gravity_m_s2 = 9.81;          // constant model: the digest's g (hover trim 0.588 * 9.81)
  double air_density_kg_m3 = 1.225;    // constant model: ISA sea level (ISO 2533)
  double ground_altitude_msl_m = 0.0;  // launch site above mean sea level (both models' baro)
  double sea_level_gravity_m_s2 = 9.80665;  // dynamic model g0: standard gravity (ISO 80000-3)
};

// The air a vehicle's thrust map and max thrust are taken to describe (ISA sea level): rotor
// thrust and drag scale with density / this.
inline constexpr double reference_air_density_kg_m3 = 1.225;

struct AirState {
  double temperature_K;
  double pressure_Pa;
  double density_kg_m3;
};

// ISA troposphere (ISO 2533 / ICAO Doc 7488, 0-11 km): T = T0 - L H,
// p = p0 (T / T0)^(g0 / (R L)), rho = p / (R T). The altitude is taken as geopotential; below
// 5 km it differs from the geometric altitude by under 4 m, nothing at quadcopter heights.
AirState isa_troposphere(double altitude_msl_m);

// The inverse of the ISA pressure law: the altitude a standard altimeter shows for a pressure.
double isa_pressure_altitude_m(double pressure_Pa);

// Inverse-square gravity above a spherical Earth: g0 (R / (R + h))^2, R = 6 371 008.8 m
// (IUGG mean radius).
double gravity_at_altitude_m_s2(double sea_level_gravity_m_s2, double altitude_msl_m);

// What the dynamics use at a height above the ground reference (air density: rotor thrust and
// drag, relative to reference_air_density_kg_m3).
double gravity_m_s2(const EnvironmentConfig& env, double height_m);
double air_density_kg_m3(const EnvironmentConfig& env, double height_m);

// The static pressure the barometer sees. It follows the ISA in both models: the `constant`
// model freezes g and density for the dynamics, but a barometer without a pressure lapse would
// measure nothing.
double static_pressure_Pa(const EnvironmentConfig& env, double height_m);

}  // namespace gnc::sim
