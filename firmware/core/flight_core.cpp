#include "core/flight_core.hpp"

#include <cmath>
#include <cstring>

namespace gnc::flight {

namespace {

bool finite(const float* values, int count) {
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

bool finite(const gnc_state& s) {
  static_assert(sizeof(gnc_state) == GNC_STATE_COUNT * sizeof(float));
  return finite(s.pos_I_m, 3) && finite(s.euler_rad, 3) && finite(s.vel_I_m_s, 3) &&
         finite(s.omega_B_rad_s, 3);
}

bool finite(const gnc_command& c) {
  if (c.mode == GNC_COMMAND_MOTORS) return finite(c.motor_thrust_N, 4);
  return std::isfinite(c.thrust_N) && finite(c.moment_B_N_m, 3);
}

bool failed(gnc_status status) { return GNC_STATUS_FAILED(status); }

// Copies into `estimate` the fields of `written` that `writes_state` (GNC_STATE_BIT set) names.
void keep_declared(const gnc_state& written, uint32_t writes_state, gnc_state& estimate) {
  float from[GNC_STATE_COUNT], to[GNC_STATE_COUNT];
  std::memcpy(from, &written, sizeof from);
  std::memcpy(to, &estimate, sizeof to);
  for (int i = 0; i < GNC_STATE_COUNT; ++i)
    if (writes_state & GNC_STATE_BIT(i)) to[i] = from[i];
  std::memcpy(&estimate, to, sizeof to);
}

}  // namespace

FlightCore::FlightCore(const gnc_vehicle& vehicle, const FlightConfig& config,
                       const FlightSlots& slots)
    : mixer_(vehicle),
      config_(config),
      slots_(slots),
      calibration_(vehicle.gravity_m_s2),
      supervisor_(config.supervisor),
      mode_(config.calibration_s > 0 ? Mode::calibrating : Mode::flying) {
  if (!slots_.trace) slots_.trace = &own_trace_;
}

int32_t FlightCore::index_of(const PluginSlot& slot) const {
  if (&slot == slots_.guidance) return 0;
  if (&slot >= slots_.navigation && &slot < slots_.navigation + slots_.navigation_count)
    return int32_t(1 + (&slot - slots_.navigation));
  return int32_t(slots_.navigation_count) + (&slot == slots_.controller ? 1 : 2);
}

gnc_context FlightCore::context_for(PluginSlot& slot, float flight_time_s) const {
  gnc_context context{sizeof(gnc_context), flight_tick_, flight_time_s,
                      slot.stepped ? flight_time_s - slot.last_time_s : 1.0f / config_.rate_hz};
  slot.stepped = true;
  slot.last_time_s = flight_time_s;
  return context;
}

TickResult FlightCore::step(const TickInput& in, TickOutput& out) {
  out.saturated = false;
  for (float& m : out.motor_thrust_N) m = 0.0f;
  out.command = gnc_command{};
  if (mode_ == Mode::calibrating) {
    if (in.time_s < config_.calibration_s) {
      calibration_.accumulate(*in.sensors);  // motors off, vehicle at rest
      out.mode = mode_;
      out.estimate = estimate_;
      return {};
    }
    calibration_.finish();
    mode_ = Mode::flying;
  }
  gnc_sensors sensors;
  calibration_.apply(*in.sensors, sensors);
  const TickResult result = fly(in, sensors, out);
  ++flight_tick_;
  return result;
}

TickResult FlightCore::fly(const TickInput& in, const gnc_sensors& sensors, TickOutput& out) {
  const float flight_time_s = in.time_s - flight_start_s();
  for (uint32_t i = 0; i < slots_.navigation_count; ++i) {
    PluginSlot& slot = slots_.navigation[i];
    const gnc_context context = context_for(slot, flight_time_s);
    // The estimator writes into its own copy; only the fields it declared reach the estimate,
    // so one declaring phi cannot overwrite another's z.
    gnc_state own = estimate_;
    slots_.trace->enter(int32_t(1 + i), CallTrace::step);
    const gnc_status status = slot.descriptor->estimator_step(slot.instance, &context, &sensors, &own);
    slots_.trace->leave();
    if (failed(status)) return {Fault::plugin_failed, &slot};
    keep_declared(own, slot.descriptor->writes_state, estimate_);
    if (!finite(estimate_)) return {Fault::non_finite, &slot};
  }
  out.estimate = estimate_;
  const gnc_state& feedback = config_.feedback_truth ? *in.truth : estimate_;

  // The supervisor decides on what the controller sees, before this tick's command.
  if (config_.stop_at_s >= 0 && in.time_s >= config_.stop_at_s) mode_ = Mode::shutdown;
  const Mode before = mode_;
  missed_ticks_ = in.sample_missed ? missed_ticks_ + 1 : 0;
  mode_ = supervisor_.next(mode_, feedback, missed_ticks_);
  if (mode_ == Mode::recovery && before != Mode::recovery)
    hold_reference_ = Supervisor::hold_reference(feedback);
  out.mode = mode_;
  if (mode_ == Mode::shutdown) return {};  // motors stay at 0

  if (mode_ == Mode::recovery) {
    out.reference = hold_reference_;
  } else {
    PluginSlot& guidance = *slots_.guidance;
    const gnc_context context = context_for(guidance, flight_time_s);
    out.reference = gnc_state{};
    slots_.trace->enter(0, CallTrace::step);
    const gnc_status status =
        guidance.descriptor->guidance_step(guidance.instance, &context, &feedback, &out.reference);
    slots_.trace->leave();
    if (failed(status)) return {Fault::plugin_failed, &guidance};
    if (!finite(out.reference)) return {Fault::non_finite, &guidance};
  }

  PluginSlot& controller = mode_ == Mode::recovery && slots_.recovery_controller
                               ? *slots_.recovery_controller
                               : *slots_.controller;
  if (previous_controller_ && previous_controller_ != &controller) {
    // Taking over: its integrators and previous errors are from before the other one flew.
    slots_.trace->enter(index_of(controller), CallTrace::reset);
    controller.descriptor->reset(controller.instance);
    slots_.trace->leave();
    controller.stepped = false;
  }
  previous_controller_ = &controller;
  const gnc_context context = context_for(controller, flight_time_s);
  slots_.trace->enter(index_of(controller), CallTrace::step);
  const gnc_status status = controller.descriptor->controller_step(
      controller.instance, &context, &feedback, &out.reference, &out.command);
  slots_.trace->leave();
  if (failed(status)) return {Fault::plugin_failed, &controller};
  if (!finite(out.command)) return {Fault::non_finite, &controller};

  if (out.command.mode == GNC_COMMAND_MOTORS) {
    for (int i = 0; i < 4; ++i) out.motor_thrust_N[i] = out.command.motor_thrust_N[i];
  } else {
    const float wrench[4] = {out.command.thrust_N, out.command.moment_B_N_m[0],
                             out.command.moment_B_N_m[1], out.command.moment_B_N_m[2]};
    mixer_.motors_from_wrench(wrench, out.motor_thrust_N);
  }
  out.saturated = config_.saturation && mixer_.saturate(out.motor_thrust_N);
  return {};
}

}  // namespace gnc::flight
