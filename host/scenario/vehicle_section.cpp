#include "scenario/vehicle_section.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <fmt/format.h>

namespace gnc::scenario {
namespace {

// One number for all four motors, or one per motor in the order M1..M4.
std::array<double, 4> per_motor(const Section& section, std::string_view key, Range range,
                                std::array<double, 4> value) {
  const toml::node* node = section.find(key);
  if (!node) return value;
  const std::string path = section.key_path(key);
  if (node->is_array()) {
    const std::vector<double> values = section.reader().as_array(*node, path, 4, range);
    std::copy(values.begin(), values.end(), value.begin());
  } else {
    value.fill(section.reader().as_number(*node, path, range));
  }
  return value;
}

// The diagonal (principal axes) or the full matrix; either way it must be a physical inertia.
Eigen::Matrix3d inertia(const Section& section, const toml::node& node) {
  const Reader& reader = section.reader();
  const std::string key = section.key_path("inertia_kg_m2");
  const auto* array = node.as_array();
  const auto is_array = [](const toml::node& element) { return element.is_array(); };
  if (array && array->size() == 3 && std::none_of(array->begin(), array->end(), is_array)) {
    const std::vector<double> diagonal = reader.as_array(node, key, 3, positive);
    return Eigen::Vector3d(diagonal[0], diagonal[1], diagonal[2]).asDiagonal();
  }
  if (!array || !std::all_of(array->begin(), array->end(), is_array))
    reader.fail(node.source(), key,
                fmt::format("expected 3 numbers (the diagonal) or a 3x3 array of arrays, got {}",
                            describe(node)));
  const Matrix written = reader.as_matrix(node, key, 3, 3, any_number);
  const Eigen::Matrix3d matrix =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(written.values.data());
  // Relative tolerance: the products of inertia are often written with fewer digits.
  if (!matrix.isApprox(matrix.transpose(), 1e-9))
    reader.fail(node.source(), key,
                "expected a symmetric matrix (element [i][j] equal to [j][i]); check the "
                "products of inertia");
  if (Eigen::LLT<Eigen::Matrix3d>(matrix).info() != Eigen::Success)
    reader.fail(node.source(), key,
                "expected a positive definite matrix (no physical body has this inertia); "
                "check the signs and sizes of the products of inertia");
  return matrix;
}

// spin = ["ccw", "cw", "ccw", "cw"]: each motor's direction seen from above, M1..M4.
std::array<sim::Spin, 4> spins(const Section& section, const toml::node& node) {
  const std::string key = section.key_path("spin");
  const auto* array = node.as_array();
  if (!array || array->size() != 4)
    section.reader().fail(node.source(), key,
                          fmt::format("expected 4 directions seen from above, one per motor "
                                      "(e.g. [\"ccw\", \"cw\", \"ccw\", \"cw\"]), got {}",
                                      describe(node)));
  std::array<sim::Spin, 4> spin;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string element = fmt::format("{}[{}]", key, i);
    spin[i] = section.reader().as_choice(*array->get(i), element, {"cw", "ccw"}) == "cw"
                  ? sim::Spin::cw
                  : sim::Spin::ccw;
  }
  return spin;
}

const std::vector<std::string> keys = {
    "preset",      "mass_kg",      "inertia_kg_m2", "arm_x_m",      "arm_y_m",
    "yaw_coeff_m", "gravity_m_s2", "max_thrust_N",  "idle_thrust_N", "spin", "esc"};

}  // namespace

sim::Vehicle read_vehicle(const Section& section) {
  section.check_keys(keys, "unknown key");
  const std::optional<std::string> preset =
      section.choice("preset", {"thesis-quad", "rolling-spider"});
  sim::Vehicle vehicle;
  if (preset) {
    vehicle = *preset == "thesis-quad" ? sim::thesis_quad() : sim::rolling_spider();
  } else {
    vehicle.name = "custom";
    for (const char* key : {"mass_kg", "inertia_kg_m2", "arm_x_m", "arm_y_m", "max_thrust_N"})
      if (!section.find(key))
        section.missing(key, fmt::format("give {} or start from a preset (preset = "
                                         "\"thesis-quad\" or \"rolling-spider\")",
                                         key));
    // No default: a guessed direction would flip the sign of yaw for a real airframe.
    if (!section.find("spin"))
      section.missing("spin", "give each motor's spin seen from above, M1..M4, e.g. spin = "
                              "[\"ccw\", \"cw\", \"ccw\", \"cw\"] (the presets' spins, which "
                              "reproduce the thesis's yaw equation); check your props");
  }
  vehicle.mass_kg = section.number("mass_kg", positive).value_or(vehicle.mass_kg);
  if (const toml::node* node = section.find("inertia_kg_m2"))
    vehicle.inertia_kg_m2 = inertia(section, *node);
  vehicle.arm_x_m = per_motor(section, "arm_x_m", positive, vehicle.arm_x_m);
  vehicle.arm_y_m = per_motor(section, "arm_y_m", positive, vehicle.arm_y_m);
  vehicle.yaw_coeff_m = section.number("yaw_coeff_m", non_negative).value_or(vehicle.yaw_coeff_m);
  vehicle.gravity_m_s2 = section.number("gravity_m_s2", positive).value_or(vehicle.gravity_m_s2);
  vehicle.max_thrust_N = per_motor(section, "max_thrust_N", positive, vehicle.max_thrust_N);
  vehicle.idle_thrust_N =
      section.number("idle_thrust_N", non_negative).value_or(vehicle.idle_thrust_N);
  if (const toml::node* node = section.find("spin")) vehicle.spin = spins(section, *node);

  // Saturation clips each motor to [idle, max]: an empty interval cannot be flown.
  const double weakest_N = *std::min_element(vehicle.max_thrust_N.begin(),
                                             vehicle.max_thrust_N.end());
  if (vehicle.idle_thrust_N > weakest_N) {
    const toml::node* at = section.find("idle_thrust_N");
    if (!at) at = section.find("max_thrust_N");
    section.reader().fail(at ? at->source() : section.table().source(),
                          section.key_path("idle_thrust_N"),
                          fmt::format("idle thrust {} N is above the weakest motor's maximum "
                                      "{} N; lower idle_thrust_N or raise max_thrust_N",
                                      vehicle.idle_thrust_N, weakest_N));
  }
  return vehicle;
}

flight::EscProfile read_esc(const Section& section) {
  section.check_keys({"offset_g", "grams_per_command", "idle_command", "weakest_max_g"}, "unknown key");
  flight::EscProfile esc = flight::thesis_esc_profile;
  const auto four = [&](const char* key, Range range, float (&out)[4]) {
    std::array<double, 4> value;
    for (int i = 0; i < 4; ++i) value[i] = out[i];
    value = per_motor(section, key, range, value);
    for (int i = 0; i < 4; ++i) out[i] = float(value[i]);
  };
  four("offset_g", any_number, esc.offset_g);
  four("grams_per_command", positive, esc.grams_per_command);
  esc.idle_command = float(section.number("idle_command", Range{0, 1, false}).value_or(esc.idle_command));
  esc.weakest_max_g = float(section.number("weakest_max_g", positive).value_or(esc.weakest_max_g));
  return esc;
}

}  // namespace gnc::scenario
