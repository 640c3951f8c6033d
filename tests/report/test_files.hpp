// Scratch files for the report tests: a fresh folder per test and small gnclab-like logs.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace gnc::report::test {

// A fresh folder in the build tree (each test case has its own name: ctest may run them at once).
inline std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(GNCLAB_REPORT_SCRATCH_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The columns gnclab run writes (host/run/simulation.cpp log_columns) with one debug signal.
inline std::vector<std::string> log_columns() {
  std::vector<std::string> c = {"t_s", "tick"};
  const char* state[] = {"x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad",
                         "vx_m_s", "vy_m_s", "vz_m_s", "p_rad_s", "q_rad_s", "r_rad_s"};
  for (const char* prefix : {"", "est_", "ref_"})
    for (const char* s : state) c.push_back(std::string(prefix) + s);
  for (const char* s : {"cmd_thrust_N", "cmd_tau_phi_N_m", "cmd_tau_theta_N_m", "cmd_tau_psi_N_m",
                        "motor1_cmd_N", "motor2_cmd_N", "motor3_cmd_N", "motor4_cmd_N", "motor1_N",
                        "motor2_N", "motor3_N", "motor4_N", "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2",
                        "gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s", "mag_x_uT", "mag_y_uT", "mag_z_uT",
                        "baro_alt_m", "range_m", "flow_x_m_s", "flow_y_m_s", "flow_valid", "saturated",
                        "on_ground", "guidance.waypoint_index"})
    c.push_back(s);
  return c;
}

// A log of `rows` ticks at 100 Hz; value(column, t) gives each number.
inline void write_log(const std::filesystem::path& file, int rows,
                      const std::function<double(const std::string&, double)>& value) {
  const std::vector<std::string> columns = log_columns();
  std::ofstream out(file);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n';
  for (int r = 0; r < rows; ++r) {
    const double t = r * 0.01;
    for (std::size_t i = 0; i < columns.size(); ++i)
      out << (i ? "," : "") << (i == 0 ? t : i == 1 ? r : value(columns[i], t));
    out << '\n';
  }
}

}  // namespace gnc::report::test
