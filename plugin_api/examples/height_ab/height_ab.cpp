// A complete estimator plugin: height and climb rate from the barometer with a fixed-gain
// alpha-beta observer (the steady-state Kalman filter of a constant-velocity model), written
// with Eigen as a board-sized filter would be: fixed-size, single precision, no allocation.
#include <Eigen/Core>
#include <gnclab/plugin.hpp>

class HeightAlphaBeta {
 public:
  static constexpr gnc::Info info{"example.height_ab", gnc::Kind::estimator, "Height alpha-beta",
                                  "1.0.0", "z and vz from the barometer, fixed-gain alpha-beta observer"};
  static constexpr gnc_param_spec params[] = {
      gnc::real("alpha", 0.05, "", 0.0, 1.0, "Share of the height residual taken into z each sample"),
      gnc::real("beta", 0.002, "", 0.0, 1.0, "Share of the residual, per sample period, into vz"),
  };
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_Z) | GNC_STATE_BIT(GNC_STATE_VZ);

  gnc_status init(const gnc::Init& in) {
    alpha_ = float(in.params.real("alpha"));
    beta_ = float(in.params.real("beta"));
    reset();
    return GNC_OK;
  }

  void reset() {
    x_.setZero();
    started_ = false;
  }

  gnc_status step(const gnc_context& context, const gnc_sensors& sensors, gnc_state& estimate) {
    const float dt_s = context.dt_s;
    if (dt_s > 0.0f) {
      Eigen::Matrix2f transition;  // [z, vz]: constant climb rate over one tick
      transition << 1.0f, dt_s, 0.0f, 1.0f;
      x_ = transition * x_;
    }
    if (sensors.baro_alt_m.valid) {
      const float z_measured_m = -sensors.baro_alt_m.value;  // z is down
      if (!started_) {
        x_ << z_measured_m, 0.0f;
        started_ = true;
      }
      const float residual_m = z_measured_m - x_(0);
      const Eigen::Vector2f gain(alpha_, dt_s > 0.0f ? beta_ / dt_s : 0.0f);
      x_ += gain * residual_m;
    }
    estimate.pos_I_m[2] = x_(0);
    estimate.vel_I_m_s[2] = x_(1);
    return GNC_OK;
  }

 private:
  float alpha_ = 0.0f, beta_ = 0.0f;
  Eigen::Vector2f x_ = Eigen::Vector2f::Zero();
  bool started_ = false;
};

GNC_PLUGIN(HeightAlphaBeta)
