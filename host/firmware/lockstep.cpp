#include "firmware/lockstep.hpp"

#include <fmt/format.h>

#include "common/error.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;

namespace {

std::vector<const scenario::PluginChoice*> image_order(const scenario::Scenario& sc) {
  std::vector<const scenario::PluginChoice*> c = {&sc.guidance};
  for (const scenario::PluginChoice& n : sc.navigation) c.push_back(&n);
  c.push_back(&sc.controller);
  if (sc.recovery_controller) c.push_back(&*sc.recovery_controller);
  return c;
}

}  // namespace

Lockstep::Lockstep(const scenario::Scenario& sc, const BuiltImage& image, const fs::path& logs, LinkHandlers handlers)
    : scenario_(sc),
      feedback_truth_(sc.simulation.feedback == scenario::Feedback::truth),
      calibration_s_(run::flight_config(sc).calibration_s),
      choices_(image_order(sc)),
      link_(image, logs,
            {[this, on_text = std::move(handlers.on_text)](const link::Text& text) {
               if (text.level >= GNC_LOG_WARNING && text.plugin < last_message_.size())
                 last_message_[text.plugin] = text.text;
               if (on_text) on_text(text);
             },
             std::move(handlers.on_ack)}) {
  for (const scenario::PluginChoice* c : choices_) slots_.push_back({c->plugin->descriptor, nullptr, 0, false});
  last_message_.resize(slots_.size());
}

const BoardIdentity& Lockstep::boot(const BuiltImage& image) {
  identity_ = link_.boot(image, scenario_.file, slots_.size());
  signals_.names = identity_.signal_names;
  signals_.units = identity_.signal_units;
  signals_.values.assign(identity_.signal_names.size(), 0.0f);
  return identity_;
}

void Lockstep::send_sensors(const flight::TickInput& in) {
  link::SensorFrame frame;
  frame.tick = in.tick;
  frame.time_s = in.time_s;
  frame.sensors = *in.sensors;
  // The truth only once it can be used (from the end of calibration): a processor-in-the-loop
  // link spends most of its time on bytes from the host.
  frame.has_truth = feedback_truth_ && in.time_s >= calibration_s_;
  if (frame.has_truth) frame.truth = *in.truth;
  // What the board's decoder will say of the frame's bytes: a frame it would reject is never sent.
  uint8_t wire[link::max_wire];
  const std::size_t size = link::encode(frame, wire, sizeof wire);
  link::FrameReader reader;
  bool got = false;
  for (std::size_t i = 0; i < size; ++i) got = reader.push(wire[i]);
  link::SensorFrame decoded;
  if (!got || !link::decode(reader.frame(), decoded))
    throw Error(fmt::format("t = {:.4f} s: the simulated sensor readings or truth hold a NaN or a value beyond "
                            "what the link carries (firmware/core/link/messages.hpp limits); the board would "
                            "take the tick as a missed sample, so the run was stopped", in.time_s));
  link_.send_wire(wire, size);
}

void Lockstep::decode_motors(const link::Frame& frame, uint32_t tick) {
  if (!link::decode(frame, motors_))
    throw Error(fmt::format("the board's motor frame for tick {} was rejected: a NaN, an infinity or a value "
                            "beyond the link's limits (firmware/core/link/messages.hpp); the run was stopped", tick));
}

flight::TickResult Lockstep::apply_motors(uint32_t tick, flight::TickOutput& out) {
  const link::MotorFrame& m = motors_;
  out.mode = m.mode;
  out.estimate = m.estimate;
  out.reference = m.reference;
  out.command = m.command;
  for (int i = 0; i < 4; ++i) out.motor_thrust_N[i] = m.motor_thrust_N[i];
  out.saturated = m.saturated;
  for (std::size_t s = 0; s < signals_.values.size() && s < m.signal_count; ++s) signals_.values[s] = m.signals[s];
  if (m.fault == flight::Fault::none) return {};
  if (m.fault_plugin >= slots_.size())
    throw Error(fmt::format("the board reported a fault at tick {} without naming the plugin", tick));
  return {m.fault, &slots_[m.fault_plugin]};
}

std::string Lockstep::plugin_name(std::size_t index) const {
  return fmt::format("{} '{}'", choices_[index]->slot, slots_[index].descriptor->id);
}

std::string Lockstep::describe_fault(const flight::TickResult& fault) const {
  const std::size_t i = std::size_t(fault.slot - slots_.data());
  const std::string who = fmt::format("{} ({})", plugin_name(i), choices_[i]->source.str());
  if (fault.fault == flight::Fault::non_finite)
    return fmt::format("{} produced NaN or Inf on the board; the run was stopped", who);
  return fmt::format("{} failed on the board: {}", who, last_message_[i].empty() ? "it gave no reason" : last_message_[i]);
}

}  // namespace gnc::firmware
