#include "app/firmware.hpp"

#include <cstdio>

namespace gnc::firmware {

namespace {

flight::FlightSlots slots_of(const StaticImage& image, Registry& registry,
                             flight::PluginSlot& controller) {
  // Plugin order (static_image.hpp): guidance, navigation..., controller, [recovery].
  const uint32_t n = image.navigation_count;
  return {&registry.slot(0), &registry.slot(1), n, &controller,
          image.has_recovery_controller ? &registry.slot(n + 2) : nullptr};
}

}  // namespace

Firmware::Firmware(Hal& hal, const StaticImage& image)
    : hal_(hal),
      image_(image),
      registry_(&Firmware::on_message, this),
      active_index_(uint8_t(image.navigation_count + 1)),
      core_(image.vehicle, image.flight, slots_of(image, registry_, active_controller_)),
      machine_(core_, image.flight.calibration_s) {}

template <class Message>
void Firmware::send(const Message& message) {
  const std::size_t size = link::encode(message, wire_, sizeof wire_);
  if (size) hal_.link_write(wire_, size);
}

void Firmware::on_message(void* context, uint8_t plugin, gnc_log_level level, const char* text) {
  link::Text message;
  message.level = level;
  message.plugin = plugin;
  std::size_t i = 0;
  for (; text[i] && i + 1 < sizeof message.text; ++i) message.text[i] = text[i];
  message.text[i] = '\0';
  static_cast<Firmware*>(context)->send(message);
}

uint32_t Firmware::identity_items() const { return 1 + image_.plugin_count + registry_.signal_count(); }

void Firmware::send_identity_item(uint32_t index) {
  if (index == 0) {
    link::Hello hello;
    hello.board = uint8_t(hal_.board());
    hello.state = machine_.state();
    hello.image_id = image_.image_id;
    hello.estimated_fields = registry_.estimated_fields();
    hello.plugin_count = uint8_t(image_.plugin_count);
    hello.signal_count = uint8_t(registry_.signal_count());
    hello.active_controller = active_index_;
    hello.rate_hz = image_.flight.rate_hz;
    std::size_t i = 0;
    for (; image_.scenario_name[i] && i + 1 < sizeof hello.scenario; ++i)
      hello.scenario[i] = image_.scenario_name[i];
    return send(hello);
  }
  if (index <= image_.plugin_count) {
    const uint32_t p = index - 1;
    link::PluginInfo info;
    info.index = uint8_t(p);
    info.role = image_.plugins[p].role;
    std::snprintf(info.slot, sizeof info.slot, "%s", image_.plugins[p].slot);
    std::snprintf(info.id, sizeof info.id, "%s", image_.plugins[p].id);
    return send(info);
  }
  const uint32_t s = index - 1 - image_.plugin_count;
  link::SignalInfo info;
  info.index = uint8_t(s);
  std::snprintf(info.name, sizeof info.name, "%s", registry_.signal_name(s));
  std::snprintf(info.unit, sizeof info.unit, "%s", registry_.signal_unit(s));
  send(info);
}

void Firmware::send_hello() {
  for (uint32_t i = 0; i < identity_items(); ++i) send_identity_item(i);
}

bool Firmware::boot() {
  hal_.led(true);
  const float stop[4] = {flight::esc_pulse_off_us, flight::esc_pulse_off_us,
                         flight::esc_pulse_off_us, flight::esc_pulse_off_us};
  hal_.write_motors(stop);
  if (!registry_.init(image_)) return false;
  if (!core_.mixer().ok()) {
    on_message(this, link::no_plugin, GNC_LOG_ERROR,
               "the vehicle's arm lengths and yaw coefficient give a singular mixer");
    return false;
  }
  booted_ = true;
  active_controller_ = registry_.slot(active_index_);
  send_hello();
  hal_.led(false);
  return true;
}

void Firmware::run() {
  uint8_t bytes[64];
  while (const std::size_t n = hal_.link_read(bytes, sizeof bytes))
    for (std::size_t i = 0; i < n; ++i)
      if (reader_.push(bytes[i])) handle(reader_.frame());
}

void Firmware::acknowledge(link::Type type, uint8_t status) {
  send(link::Ack{type, status});
}

void Firmware::handle(const link::Frame& frame) {
  if (!booted_) {
    // The reason went out as a text frame at boot; refuse everything after it.
    acknowledge(frame.type, link::ack_status::not_now);
    return;
  }
  const flight::FirmwareState state = machine_.state();
  const bool before_flight = state == flight::FirmwareState::boot ||
                             state == flight::FirmwareState::calibrating ||
                             state == flight::FirmwareState::waiting_for_start;
  switch (frame.type) {
    case link::Type::sensors:
      if (link::decode(frame, sensor_frame_) && flyable(sensor_frame_)) fly(sensor_frame_, false);
      else missed_sample();
      return;
    case link::Type::start: {
      link::Start m;
      if (!link::decode(frame, m)) return;
      machine_.start();
      return acknowledge(frame.type, link::ack_status::accepted);
    }
    case link::Type::stop: {
      link::Stop m;
      if (!link::decode(frame, m)) return;
      machine_.stop();
      return acknowledge(frame.type, link::ack_status::accepted);
    }
    case link::Type::select_controller: {
      link::SelectController m;
      if (!link::decode(frame, m)) return;
      const bool controller = m.index < image_.plugin_count &&
                              (image_.plugins[m.index].role == link::Role::controller ||
                               image_.plugins[m.index].role == link::Role::recovery_controller);
      if (!controller) return acknowledge(frame.type, link::ack_status::unknown_controller);
      // Swapping in flight would hand the new controller a stale dt and no bumpless transfer.
      if (!before_flight) return acknowledge(frame.type, link::ack_status::not_now);
      active_index_ = m.index;
      active_controller_ = registry_.slot(m.index);
      return acknowledge(frame.type, link::ack_status::accepted);
    }
    case link::Type::configure_telemetry: {
      link::ConfigureTelemetry m;
      if (!link::decode(frame, m)) return;
      telemetry_every_ = m.every_ticks;
      telemetry_mask_ = m.signal_mask;
      return acknowledge(frame.type, link::ack_status::accepted);
    }
    case link::Type::identify: {
      link::Identify m;
      if (!link::decode(frame, m)) return;
      acknowledge(frame.type, link::ack_status::accepted);
      // (The hello's state and active controller are the current ones.)
      if (before_flight) return send_hello();
      identify_pending_ = true;  // one item after each tick's frames
      identify_next_ = 0;
      return;
    }
    default:
      return;  // not a request for the board: ignored
  }
}

bool Firmware::flyable(const link::SensorFrame& frame) {
  const float after_s = have_sample_ ? held_.time_s : 0.0f;
  if (have_sample_ ? !(frame.time_s > after_s) : frame.time_s < 0.0f) return false;
  if (frame.time_s - after_s > max_sample_gap_s) return false;
  // Calibration does not need the truth: the host may leave it out to save link time.
  if (image_.flight.feedback_truth && !frame.has_truth &&
      frame.time_s >= image_.flight.calibration_s) {
    on_message(this, link::no_plugin, GNC_LOG_ERROR,
               "this image flies on truth feedback: sensor frames must carry the truth");
    return false;
  }
  return true;
}

void Firmware::missed_sample() {
  const flight::FirmwareState state = machine_.state();
  const bool before_flight = state == flight::FirmwareState::boot ||
                             state == flight::FirmwareState::calibrating ||
                             state == flight::FirmwareState::waiting_for_start;
  const uint32_t tick = have_sample_ ? held_.tick + 1 : 0;
  if (before_flight || (image_.flight.feedback_truth && !held_.has_truth)) {
    // Nothing steps: the motors stay off and calibration waits for real samples.
    flight::TickOutput& out = out_;
    out.command = gnc_command{};
    out.saturated = false;
    for (float& m : out.motor_thrust_N) m = 0.0f;
    const flight::EscOutput esc = flight::esc_output(image_.esc, out.motor_thrust_N, false);
    hal_.write_motors(esc.pulse_us);
    held_.tick = tick;
    return send_motors(tick, {}, esc, 0, held_.time_s);
  }
  // Sample and hold, as the simulator's sensors between their updates, but stale.
  held_.tick = tick;
  held_.time_s += 1.0f / image_.flight.rate_hz;
  gnc_sensors& s = held_.sensors;
  s.accel_B_m_s2.fresh = s.accel_B_m_s2.valid = 0;
  s.gyro_B_rad_s.fresh = s.gyro_B_rad_s.valid = 0;
  s.mag_B_uT.fresh = s.mag_B_uT.valid = 0;
  s.baro_alt_m.fresh = s.baro_alt_m.valid = 0;
  s.range_m.fresh = s.range_m.valid = 0;
  s.flow_B_m_s.fresh = s.flow_B_m_s.valid = 0;
  fly(held_, true);
}

void Firmware::fly(const link::SensorFrame& frame, bool sample_missed) {
  if (&frame != &held_) held_ = frame;
  have_sample_ = true;
  const flight::TickInput in{frame.tick, frame.time_s, &frame.sensors,
                             frame.has_truth ? &frame.truth : nullptr, sample_missed};
  flight::TickOutput& out = out_;
  // The flight step's cost: the state machine and core, then the ESC outputs (not the link).
  const uint32_t started = hal_.instructions();
  const flight::TickResult result = machine_.step(in, out);
  const bool armed = out.mode == flight::Mode::flying || out.mode == flight::Mode::recovery;
  const flight::EscOutput esc = flight::esc_output(image_.esc, out.motor_thrust_N,
                                                   armed && result.fault == flight::Fault::none);
  hal_.write_motors(esc.pulse_us);
  const uint32_t cost = hal_.instructions() - started;
  send_motors(frame.tick, result, esc, cost, frame.time_s);
}

void Firmware::send_motors(uint32_t tick, const flight::TickResult& result,
                           const flight::EscOutput& esc, uint32_t cost, float time_s) {
  const flight::TickOutput& out = out_;
  link::MotorFrame& m = motor_frame_;
  m.tick = tick;
  m.mode = out.mode;
  m.state = machine_.state();
  m.fault = result.fault;
  m.fault_plugin = link::no_plugin;
  for (uint32_t i = 0; result.slot && i < registry_.plugin_count(); ++i)
    if (registry_.slot(i).instance == result.slot->instance) m.fault_plugin = uint8_t(i);
  m.saturated = out.saturated;
  m.estimate = out.estimate;
  m.reference = out.reference;
  m.command = out.command;
  for (int i = 0; i < 4; ++i) {
    m.motor_thrust_N[i] = out.motor_thrust_N[i];
    m.pulse_us[i] = uint16_t(esc.pulse_us[i] + 0.5f);
  }
  m.step_instructions = cost;
  m.signal_count = uint8_t(registry_.signal_count());
  for (uint32_t s = 0; s < registry_.signal_count(); ++s) m.signals[s] = registry_.signal_values()[s];
  send(m);
  if (telemetry_every_ && ++ticks_ % telemetry_every_ == 0) send_telemetry(m, time_s);
  if (identify_pending_) {
    send_identity_item(identify_next_++);
    identify_pending_ = identify_next_ < identity_items();
  }
}

void Firmware::send_telemetry(const link::MotorFrame& frame, float time_s) {
  link::Telemetry& t = telemetry_;
  t.tick = frame.tick;
  t.time_s = time_s;
  t.state = frame.state;
  t.mode = frame.mode;
  t.saturated = frame.saturated;
  t.estimate = frame.estimate;
  t.reference = frame.reference;
  t.wrench[0] = frame.command.thrust_N;
  for (int i = 0; i < 3; ++i) t.wrench[i + 1] = frame.command.moment_B_N_m[i];
  for (int i = 0; i < 4; ++i) {
    t.motor_thrust_N[i] = frame.motor_thrust_N[i];
    t.pulse_us[i] = frame.pulse_us[i];
  }
  t.signal_mask = 0;
  uint32_t k = 0;
  for (uint32_t s = 0; s < frame.signal_count; ++s)
    if (telemetry_mask_ >> s & 1) {
      t.signal_mask |= uint64_t(1) << s;
      t.signals[k++] = frame.signals[s];
    }
  send(t);
}

}  // namespace gnc::firmware
