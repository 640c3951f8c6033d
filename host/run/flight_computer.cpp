#include "run/flight_computer.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "sim/vehicle.hpp"

namespace gnc::run {

flight::FlightConfig flight_config(const scenario::Scenario& sc) {
  constexpr double rad_per_deg = std::numbers::pi / 180;
  const scenario::Supervisor& s = sc.flight.supervisor;
  flight::FlightConfig config{float(sc.flight.rate_hz),
          sc.actuators.saturation,
          sc.simulation.feedback == scenario::Feedback::truth,
          float(sc.flight.calibration_s),
          sc.flight.stop_at_s ? float(*sc.flight.stop_at_s) : -1.0f,
          {s.linear_range_restriction, float(s.recovery_deg * rad_per_deg),
           float(s.resume_deg * rad_per_deg), float(s.shutdown_deg * rad_per_deg),
           float(s.resume_rate_deg_s * rad_per_deg)}};
  return config;
}

namespace {

class HostFlightComputer final : public FlightComputer {
 public:
  HostFlightComputer(const scenario::Scenario& sc, FlightTrace* trace)
      : vehicle_(sim::to_abi(sc.known_vehicle(), sc.flight.rate_hz)), trace_(trace ? trace : &own_trace_) {
    add(sc.guidance);
    for (const scenario::PluginChoice& n : sc.navigation) add(n);
    add(sc.controller);
    if (sc.recovery_controller) add(*sc.recovery_controller);
    for (std::size_t i = 1; i <= sc.navigation.size(); ++i) {
      navigation_.push_back(instances_[i]->slot());
      estimated_fields_ |= instances_[i]->slot().descriptor->writes_state;
    }
    const flight::FlightSlots slots{&instances_.front()->slot(), navigation_.data(),
                                    uint32_t(navigation_.size()),
                                    &instances_[1 + sc.navigation.size()]->slot(),
                                    sc.recovery_controller ? &instances_.back()->slot() : nullptr,
                                    &trace_->call};
    core_ = std::make_unique<flight::FlightCore>(vehicle_, flight_config(sc), slots);
    if (!core_->mixer().ok())
      throw Error(fmt::format("{}: [vehicle]: the arm lengths and yaw coefficient give a "
                              "singular mixer; give every arm a length > 0 and yaw_coeff_m > 0",
                              sc.file.string()));
  }

  ~HostFlightComputer() override {
    core_.reset();
    // Last in, first out, each fini traced as its own call.
    while (!instances_.empty()) {
      trace_->call.enter(int32_t(instances_.size() - 1), flight::CallTrace::fini);
      instances_.pop_back();
      trace_->call.leave();
    }
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    now_s_ = in.time_s;
    trace_->time_s = in.time_s;
    trace_->ticks = in.tick + 1;
    try {
      return core_->step(in, out);
    } catch (...) {
      // The core is exception-free: what arrives here escaped the plugin the trace names.
      const int32_t index = trace_->call.plugin;
      trace_->call.leave();
      if (index < 0 || std::size_t(index) >= instances_.size()) throw;
      instances_[std::size_t(index)]->record_failure(describe_escaped_exception(std::current_exception()));
      return {flight::Fault::plugin_failed, &instances_[std::size_t(index)]->slot()};
    }
  }

  std::size_t message_count() const override {
    std::size_t n = 0;
    for (const auto& i : instances_) n += i->messages().size();
    return n;
  }
  std::vector<PluginMessage> messages() const override {
    std::vector<PluginMessage> out;
    for (const auto& i : instances_) {
      const std::string who = fmt::format("{} '{}'", i->choice().slot, i->slot().descriptor->id);
      for (const PluginInstance::Message& m : i->messages()) out.push_back({m.level, m.time_s, who, m.text});
    }
    return out;
  }

  std::string describe_fault(const flight::TickResult& fault) const override {
    const PluginInstance* culprit = nullptr;
    for (const auto& i : instances_)
      if (i->slot().instance == fault.slot->instance) culprit = i.get();
    const std::string who = culprit ? fmt::format("{} '{}' ({})", culprit->choice().slot,
                                                  fault.slot->descriptor->id,
                                                  culprit->choice().source.str())
                                    : std::string(fault.slot->descriptor->id);
    if (fault.fault == flight::Fault::non_finite)
      return fmt::format("{} produced NaN or Inf; the run was stopped", who);
    const std::string said = culprit && !culprit->last_problem().empty() ? culprit->last_problem()
                                                                         : "it gave no reason";
    return fmt::format("{} failed: {}", who, said);
  }

  const SignalTable& signals() const override { return signals_; }
  MissionProgress mission() const override { return mission_; }
  uint32_t estimated_fields() const override { return estimated_fields_; }
  std::vector<std::string> warnings() const override {
    constexpr const char* level_names[] = {"info", "warning", "error"};
    std::vector<std::string> out;
    for (const auto& i : instances_) {
      const std::string who = fmt::format("{} '{}'", i->choice().slot, i->slot().descriptor->id);
      for (const PluginInstance::Message& m : i->messages())
        out.push_back(fmt::format("{}: {}: {}", level_names[std::clamp(m.level, 0, 2)], who, m.text));
      if (i->dropped_messages())
        out.push_back(fmt::format("warning: {}: {} more messages not shown (the first {} are)", who,
                                  i->dropped_messages(), PluginInstance::max_kept_messages));
      if (i->foreign_signal_sets())
        out.push_back(fmt::format("warning: {}: set_signal with a handle it did not declare ({} first), {} "
                                  "times; ignored",
                                  who, i->first_foreign_handle(), i->foreign_signal_sets()));
    }
    return out;
  }

 private:
  void add(const scenario::PluginChoice& choice) {
    trace_->call.enter(int32_t(instances_.size()), flight::CallTrace::init);
    instances_.push_back(std::make_unique<PluginInstance>(choice, vehicle_, signals_, mission_));
    instances_.back()->set_clock(&now_s_);
    trace_->call.leave();  // not reached when init fails: the error names the plugin itself
  }

  gnc_vehicle vehicle_;
  float now_s_ = 0;  // the tick being stepped: the time plugin messages are said at
  FlightTrace own_trace_;
  FlightTrace* trace_;
  SignalTable signals_;
  MissionProgress mission_;
  std::vector<std::unique_ptr<PluginInstance>> instances_;  // guidance, navigation..., controller(s)
  std::vector<flight::PluginSlot> navigation_;              // contiguous, as the core steps them
  uint32_t estimated_fields_ = 0;
  std::unique_ptr<flight::FlightCore> core_;
};

}  // namespace

std::unique_ptr<FlightComputer> make_host_flight_computer(const scenario::Scenario& scenario,
                                                          FlightTrace* trace) {
  return std::make_unique<HostFlightComputer>(scenario, trace);
}

const scenario::PluginChoice* plugin_choice_at(const scenario::Scenario& sc, int32_t index) {
  if (index < 0) return nullptr;
  const std::size_t i = std::size_t(index), n = sc.navigation.size();
  if (i == 0) return &sc.guidance;
  if (i <= n) return &sc.navigation[i - 1];
  if (i == n + 1) return &sc.controller;
  if (i == n + 2 && sc.recovery_controller) return &*sc.recovery_controller;
  return nullptr;
}

}  // namespace gnc::run
