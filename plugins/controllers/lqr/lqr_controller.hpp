// The body of the LQR controller plugins: K designed once at init on the host in double
// (lib/lqr), flown in float as full-state feedback about hover:
//   u = [m g, 0, 0, 0] + K (reference - state), the error in the model's state order,
// the full model's horizontal position and velocity errors turned into the heading frame.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <utility>

#include "gnclab/plugin.hpp"
#include "lib/angle.hpp"
#include "lib/lqr/parameters.hpp"

namespace gnc::controllers {

template <lqr::Model model>
class LqrController {
 public:
  gnc_status init(const gnc::Init& in) {
    const lqr::LqrDesign design = lqr::design_from_params(model, in.params, in.vehicle);
    if (!design.error.empty()) return in.fail("%s", design.error.c_str());
    // A given gain may be unstable on purpose (a study of instability): the run may go on.
    if (!design.stabilising)
      in.host.warning(
          "k_matrix does not stabilise the linear hover model: a closed-loop "
          "eigenvalue is unstable or marginal");
    for (int input = 0; input < lqr::input_count; ++input)
      for (unsigned k = 0; k < states; ++k) gain_[k][input] = float(design.K(input, k));
    hover_thrust_N_ = in.vehicle.mass_kg * in.vehicle.gravity_m_s2;
    return GNC_OK;
  }

  void reset() {}

  gnc_status step(const gnc_context&, const gnc_state& state, const gnc_state& reference,
                  gnc_command& command) {
    float error[states];
    for (unsigned k = 0; k < states; ++k) {
      error[k] = field(reference, k) - field(state, k);
      // The short way round: 179 deg to -179 deg is -2 deg, not 358 deg.
      if (fields[k] == GNC_STATE_PSI) error[k] = lib::wrap_pi(error[k]);
    }
    if constexpr (model == lqr::Model::full) {
      // K is designed at psi = 0, where the heading axes are the inertial x and y. At any other
      // yaw the horizontal errors are rotated into the heading frame, Rz(psi)^T e, so that pitch
      // still answers an error ahead and roll one to the right (unrotated, at 90 deg of yaw
      // the loop would push sideways and spiral away).
      const float c = std::cos(state.euler_rad[2]), s = std::sin(state.euler_rad[2]);
      constexpr std::pair<unsigned, unsigned> horizontal[] = {
          {index(GNC_STATE_X), index(GNC_STATE_Y)}, {index(GNC_STATE_VX), index(GNC_STATE_VY)}};
      for (const auto& [ix, iy] : horizontal) {
        const float ex = error[ix], ey = error[iy];
        error[ix] = c * ex + s * ey;
        error[iy] = -s * ex + c * ey;
      }
    }
    // Each input sums its terms in state order; the four inputs run side by side.
    float u[lqr::input_count] = {};
    for (unsigned k = 0; k < states; ++k)
      for (int input = 0; input < lqr::input_count; ++input) u[input] += gain_[k][input] * error[k];
    command = {};
    command.mode = GNC_COMMAND_WRENCH;
    command.thrust_N = hover_thrust_N_ + u[0];
    command.moment_B_N_m[0] = u[1];
    command.moment_B_N_m[1] = u[2];
    command.moment_B_N_m[2] = u[3];
    return GNC_OK;
  }

 private:
  static constexpr std::span<const int> fields = lqr::state_fields(model);
  static constexpr unsigned states = unsigned(fields.size());

  // Where a GNC_STATE_* field sits in the model's state order.
  static constexpr unsigned index(int state_field) {
    unsigned k = 0;
    while (fields[k] != state_field) ++k;
    return k;
  }

  // Where model state k sits in gnc_state: a member array and a component, worked out at
  // compile time (never indexing past the end of a member array).
  struct Place {
    float (gnc_state::*group)[3];
    unsigned component;
  };
  static constexpr std::array<Place, states> places = [] {
    constexpr float (gnc_state::*groups[])[3] = {&gnc_state::pos_I_m, &gnc_state::euler_rad,
                                                 &gnc_state::vel_I_m_s, &gnc_state::omega_B_rad_s};
    std::array<Place, states> p{};
    for (unsigned k = 0; k < states; ++k) p[k] = {groups[fields[k] / 3], unsigned(fields[k] % 3)};
    return p;
  }();
  static float field(const gnc_state& s, unsigned k) {
    return (s.*places[k].group)[places[k].component];
  }

  float gain_[states][lqr::input_count] = {};  // K transposed: row k holds the inputs' gains
  float hover_thrust_N_ = 0.0f;
};

}  // namespace gnc::controllers
