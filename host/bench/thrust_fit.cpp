#include "bench/thrust_fit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "common/error.hpp"

namespace gnc::bench {

ThrustFit fit_thrust_profiles(const std::vector<Sample>& samples, double linear_top,
                              double idle_command) {
  ThrustFit fit;
  fit.linear_top = linear_top;
  for (int motor = 1; motor <= 4; ++motor) {
    MotorFit& m = fit.motors[std::size_t(motor - 1)];
    // Sums for the line grams = slope * command + intercept.
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, top_command = -1, top_sum = 0, top_n = 0;
    std::map<double, int> commands;
    for (const Sample& s : samples) {
      if (s.motor != motor) continue;
      if (s.command > top_command) top_command = s.command, top_sum = 0, top_n = 0;
      if (s.command == top_command) top_sum += s.thrust_g, ++top_n;
      if (s.command > linear_top) continue;
      ++commands[s.command];
      n += 1, sx += s.command, sy += s.thrust_g, sxx += s.command * s.command, sxy += s.command * s.thrust_g;
    }
    if (commands.size() < 2)
      throw Error(fmt::format("motor {}: {} distinct command(s) up to {:g} %: a line needs two; "
                              "measure the motor at more commands",
                              motor, commands.size(), 100 * linear_top));
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double intercept = (sy - slope * sx) / n;
    if (!(slope > 0))
      throw Error(fmt::format("motor {}: its thrust does not rise with the command (slope {:.4g} g "
                              "per 100 %); check the motor's column and wiring",
                              motor, slope));
    double residual2 = 0, total2 = 0;
    for (const Sample& s : samples) {
      if (s.motor != motor || s.command > linear_top) continue;
      const double r = s.thrust_g - (slope * s.command + intercept);
      residual2 += r * r;
      total2 += (s.thrust_g - sy / n) * (s.thrust_g - sy / n);
    }
    m.grams_per_command = slope;
    m.offset_g = -intercept;
    m.samples = int(n);
    m.rms_residual_g = std::sqrt(residual2 / n);
    m.r_squared = total2 > 0 ? 1 - residual2 / total2 : 1;
    m.max_measured_g = top_sum / top_n;
  }
  double weakest_g = INFINITY;
  for (int i = 0; i < 4; ++i) {
    const MotorFit& m = fit.motors[std::size_t(i)];
    fit.profile.offset_g[i] = float(m.offset_g);
    fit.profile.grams_per_command[i] = float(m.grams_per_command);
    const double top_g = m.grams_per_command * linear_top - m.offset_g;
    if (top_g < weakest_g) weakest_g = top_g, fit.weakest_motor = i + 1;
  }
  fit.profile.idle_command = float(idle_command);
  fit.profile.weakest_max_g = float(weakest_g);
  return fit;
}

std::string esc_toml(const ThrustFit& fit, const std::string& source) {
  std::string text = fmt::format(
      "# gnclab bench fit {}: command = (grams + offset_g) / grams_per_command, linear up to "
      "{:g} % command\n",
      source, 100 * fit.linear_top);
  for (int i = 0; i < 4; ++i) {
    const MotorFit& m = fit.motors[std::size_t(i)];
    text += fmt::format("#   M{}: {} samples, rms residual {:.2f} g, R^2 {:.5f}, {:.1f} g at its highest command\n",
                        i + 1, m.samples, m.rms_residual_g, m.r_squared, m.max_measured_g);
  }
  const auto four = [](const float* v) {
    return fmt::format("[{:.6g}, {:.6g}, {:.6g}, {:.6g}]", v[0], v[1], v[2], v[3]);
  };
  text += fmt::format(
      "[vehicle.esc]\noffset_g = {}\ngrams_per_command = {}\nidle_command = {:g}\n"
      "weakest_max_g = {:.6g}  # M{} at {:g} %\n",
      four(fit.profile.offset_g), four(fit.profile.grams_per_command), fit.profile.idle_command,
      fit.profile.weakest_max_g, fit.weakest_motor, 100 * fit.linear_top);
  return text;
}

}  // namespace gnc::bench
