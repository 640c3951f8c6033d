// A firmware image in the simulator's loop, as a run::FlightComputer: the SITL program or the
// Cortex-M4F image under QEMU (processor in the loop), driven in lockstep over the link. Each
// flight tick the simulator's sensor readings (and the truth, for truth feedback) go out as one
// sensor frame; the board's motor frame comes back with everything the log records. With
// telemetry asked for, the board also sends what a slow link would carry, recorded apart.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/board_link.hpp"
#include "firmware/image_build.hpp"
#include "firmware/telemetry_log.hpp"
#include "run/flight_computer.hpp"

namespace gnc::firmware {

// The cost of the board's flight steps (instructions under QEMU -icount), over flying ticks.
struct StepCost {
  uint64_t ticks = 0;
  double mean_instructions = 0;
  uint32_t max_instructions = 0;
};

struct BoardOptions {
  // The board's telemetry as it would reach a host that does not fly it in lockstep: one frame
  // every this many flight ticks (0: none), every debug signal, recorded into
  // <log_folder>/telemetry.ulg (telemetry_log.hpp). `telemetry_within_budget`: the decimation
  // the nano33ble's UART allows for the board's signals (link_budget.hpp) instead.
  uint32_t telemetry_every_ticks = 0;
  bool telemetry_within_budget = false;
};

// What the telemetry was: its decimation, the link budget it was chosen for (if any), and
// what arrived.
struct TelemetryReport {
  uint32_t every_ticks = 0;
  std::size_t frame_bytes = 0;         // at most, on the wire
  double budget_bytes_per_s = 0;       // the link's, when chosen within a budget; else 0
  TelemetryCounts counts;
  uint64_t rejected = 0;               // frames that did not decode (a NaN, a value off limits)
};

class BoardComputer : public run::FlightComputer {
 public:
  virtual const StepCost& step_cost() const = 0;
  // What the board reported about itself (e.g. the boot heap it used).
  virtual const std::vector<std::string>& notes() const = 0;
  // The telemetry recorded, once the flight is over (finishes telemetry.ulg); nullopt when
  // none was asked for.
  virtual std::optional<TelemetryReport> finish_telemetry() = 0;
};

// Starts `image` (built for `scenario`) and waits for it to boot. The board's stderr and
// QEMU's messages go to <log_folder>/board.log. Throws gnc::Error when it cannot start, does
// not boot (with the plugin's reason), or was built from another scenario.
std::unique_ptr<BoardComputer> start_board(const scenario::Scenario& scenario,
                                           const BuiltImage& image,
                                           const std::filesystem::path& log_folder,
                                           const BoardOptions& options = {});

}  // namespace gnc::firmware
