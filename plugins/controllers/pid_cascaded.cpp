// gnclab.pid_cascaded: x/y position PIDs producing the roll/pitch references of the inner loop.
//
// Outer loop, in the yaw-aligned (heading) frame H. Linearised about hover, x_ddot_H = -g theta
// and y_ddot_H = g phi whatever the yaw, so rotating the inertial error by psi decouples the two
// axes. Each outer PID outputs a tilt toward its positive axis (rad per m): theta_ref = -u_x
// (+x needs nose down), phi_ref = +u_y. With the derivative on the measured velocity and the
// attitude loop taken as instantaneous, each axis closes as
//     x_ddot + g kd x_dot + g kp x = g kp x_ref:  w_n = sqrt(g kp), zeta = g kd / (2 w_n).
//
// Default outer gains for the thesis quad (0.588 kg, Sim 1 inner gains): the pitch loop alone
// has w_n ~ 3.9 rad/s with zeta ~ 0.3 (roll: 5.2 rad/s, 0.4), so the outer loop must stay near
// 1 rad/s. kp = 0.1 rad/m, kd = 0.12 rad s/m gives w_n ~ 1.0 rad/s, zeta ~ 0.6 ideally; with the
// real pitch loop (4th-order closed loop, 119 Hz) a 1 m step rises in ~2.2 s, overshoots ~11 %,
// settles within 5 % in ~4.9 s and tilts at most ~7 deg. More kd steals damping from the pitch
// mode (kp 0.15, kd 0.2 leaves it at zeta ~ 0.01); more kp without more kd overshoots.
//
// The Rolling Spider's gains (X 0.09/0/0.091, Y 0.1/0/0.0818) fit this formulation: w_n ~ 0.95
// rad/s and zeta ~ 0.45 (x) / 0.4 (y), well below its much faster attitude loop (w_n ~ 8 rad/s,
// zeta ~ 0.6): a 1 m step rises in ~2 s with 20-30 % overshoot and ~5 deg of tilt.
#include <cmath>

#include "controllers/inner_loop_params.hpp"

namespace {

namespace ctl = gnc::controllers;

constexpr double default_gains_x[] = {0.1, 0.0, 0.12};
constexpr double default_gains_y[] = {0.1, 0.0, 0.12};
constexpr const char* position_gain_unit = "rad/m, rad/(m s), rad s/m";

class PidCascaded {
 public:
  static constexpr gnc::Info info{"gnclab.pid_cascaded", gnc::Kind::controller, "Cascaded PID",
                                  "1.0.0",
                                  "x/y position PIDs feeding the height + attitude inner loop"};
  static constexpr gnc_param_spec params[] = {
      gnc::real_array("gains_x", default_gains_x, 3, position_gain_unit, 0.0, 10.0,
                      "forward PID [kp, ki, kd] in the yaw frame: pitch reference per m"),
      gnc::real_array("gains_y", default_gains_y, 3, position_gain_unit, 0.0, 10.0,
                      "right PID [kp, ki, kd] in the yaw frame: roll reference per m"),
      gnc::real("integral_limit_xy_rad", 0.05, "rad", 0.0, 0.7,
                "bound of the x and y integral terms"),
      gnc::real("max_tilt_rad", 0.26, "rad", 0.0, 0.7,
                "clamp of the roll and pitch references; the attitude loop overshoots it (default "
                "gains: a 5 deg step peaks at 7), so 0.26 can reach the 15 deg recovery"),
      ctl::gains_height,
      ctl::gains_roll,
      ctl::gains_pitch,
      ctl::gains_yaw,
      ctl::integral_limit_height,
      ctl::integral_limit_roll,
      ctl::integral_limit_pitch,
      ctl::integral_limit_yaw,
      ctl::derivative,
      ctl::tilt_compensation,
  };

  gnc_status init(const gnc::Init& in) {
    const gnc::Params& p = in.params;
    const gnc::lib::Derivative form = ctl::derivative_of(p);
    const float max_tilt_rad = float(p.real("max_tilt_rad"));
    const double integral_limit = p.real("integral_limit_xy_rad");
    gnc::lib::Pid::Config x = ctl::pid_config(p.array("gains_x"), integral_limit, form);
    gnc::lib::Pid::Config y = ctl::pid_config(p.array("gains_y"), integral_limit, form);
    x.output_min = y.output_min = -max_tilt_rad;
    x.output_max = y.output_max = max_tilt_rad;
    forward_ = gnc::lib::Pid(x);
    right_ = gnc::lib::Pid(y);
    return ctl::make_inner_loop(in, inner_);
  }

  void reset() {
    forward_.reset();
    right_.reset();
    inner_.reset();
  }

  gnc_status step(const gnc_context& context, const gnc_state& state, const gnc_state& reference,
                  gnc_command& command) {
    const float c = std::cos(state.euler_rad[2]);
    const float s = std::sin(state.euler_rad[2]);
    const float error_x = reference.pos_I_m[0] - state.pos_I_m[0];
    const float error_y = reference.pos_I_m[1] - state.pos_I_m[1];
    const float vx = state.vel_I_m_s[0], vy = state.vel_I_m_s[1];
    // Rz(psi) takes inertial components into the heading frame.
    const float tilt_forward = forward_.update(c * error_x + s * error_y, c * vx + s * vy,
                                               context.dt_s);
    const float tilt_right = right_.update(-s * error_x + c * error_y, -s * vx + c * vy,
                                           context.dt_s);
    inner_.update(state, {reference.pos_I_m[2], tilt_right, -tilt_forward, reference.euler_rad[2]},
                  context.dt_s, command);
    return GNC_OK;
  }

 private:
  gnc::lib::Pid forward_, right_;
  gnc::lib::InnerLoop inner_;
};

}  // namespace

GNC_PLUGIN(PidCascaded)
