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
  explicit HostFlightComputer(const scenario::Scenario& sc)
      : vehicle_(sim::to_abi(sc.known_vehicle(), sc.flight.rate_hz)) {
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
                                    sc.recovery_controller ? &instances_.back()->slot() : nullptr};
    core_ = std::make_unique<flight::FlightCore>(vehicle_, flight_config(sc), slots);
    if (!core_->mixer().ok())
      throw Error(fmt::format("{}: [vehicle]: the arm lengths and yaw coefficient give a "
                              "singular mixer; give every arm a length > 0 and yaw_coeff_m > 0",
                              sc.file.string()));
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    now_s_ = in.time_s;
    return core_->step(in, out);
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
    instances_.push_back(std::make_unique<PluginInstance>(choice, vehicle_, signals_, mission_));
    instances_.back()->set_clock(&now_s_);
  }

  gnc_vehicle vehicle_;
  float now_s_ = 0;  // the tick being stepped: the time plugin messages are said at
  SignalTable signals_;
  MissionProgress mission_;
  std::vector<std::unique_ptr<PluginInstance>> instances_;  // guidance, navigation..., controller(s)
  std::vector<flight::PluginSlot> navigation_;              // contiguous, as the core steps them
  uint32_t estimated_fields_ = 0;
  std::unique_ptr<flight::FlightCore> core_;
};

}  // namespace

std::unique_ptr<FlightComputer> make_host_flight_computer(const scenario::Scenario& scenario) {
  return std::make_unique<HostFlightComputer>(scenario);
}

}  // namespace gnc::run
