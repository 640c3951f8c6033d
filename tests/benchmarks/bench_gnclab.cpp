// gnclab benchmark: prints the real-time factor of whole runs and the cost of a plugin call
// through the C ABI against the same code called directly. Figures, not assertions.
//   bench_gnclab [--repeat N] [--only TEXT]   (--only: the runs whose label contains TEXT,
//                                              e.g. under perf record)
// Besides whole runs it times Sim 3's log rows written again without the simulation: the
// ceiling of any logged run's real-time factor on this machine; and the raw physics rate, RK4
// steps per second of the nonlinear model alone (no sensors, no flight computer), for the
// Euler-angle step (the thesis's, the only one before quaternion attitude) beside the quaternion
// step, each with the input held and with motor lag and drag inside the step.
#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#define GNC_PLUGIN_STATIC
// The very source gnc_controllers.so is built from, compiled in here to be called directly.
#include "controllers/pid_cascaded.cpp"

#include "run/plugin_instance.hpp"
#include "run/simulation.hpp"
#include "run/ulog_recorder.hpp"
#include "sim/actuators.hpp"
#include "sim/dynamics.hpp"
#include "sim/vehicle.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

gnc::scenario::Scenario load(const std::string& relative, gnc::plugins::Registry& registry) {
  return gnc::scenario::load_scenario(fs::path(GNCLAB_SOURCE_DIR) / "scenarios" / relative, registry);
}

struct RunFigures {
  double wall_s;
  uint32_t ticks;
  uint64_t log_bytes;
};

enum class Log { none, csv, ulog };

fs::path bench_log_file(Log log) {
  return fs::temp_directory_path() / (log == Log::ulog ? "gnclab_bench_log.ulg" : "gnclab_bench_log.csv");
}

// One timed run. The log's file is opened before the clock starts, and written, closed (and for
// ULog renamed from its partial name) within the timed run, as gnclab run does. The previous
// run's log is removed first, as gnclab run clears its folder: renaming over an existing file
// costs ext4 the old file's release and an early flush of the new one (3 to 4 ms here, a
// tenth of Sim 3's flight), which gnclab run never pays.
RunFigures time_one(const gnc::scenario::Scenario& sc, Log log) {
  const fs::path log_file = bench_log_file(log);
  fs::remove(log_file);
  std::optional<gnc::run::CsvLog> csv;
  std::optional<gnc::run::UlogRecorder> ulog;
  if (log == Log::csv) csv.emplace(log_file);
  if (log == Log::ulog) ulog.emplace(log_file, sc.output.log_decimation);
  const auto start = Clock::now();
  const gnc::run::RunResult r =
      gnc::run::simulate(sc, gnc::run::RunLogs{csv ? &*csv : nullptr, ulog ? &*ulog : nullptr});
  const double wall_s = seconds_since(start);
  csv.reset();
  return {wall_s, r.ticks, log == Log::none ? 0 : uint64_t(fs::file_size(log_file))};
}

RunFigures time_run(const gnc::scenario::Scenario& sc, Log log, int repeat) {
  std::vector<double> walls;
  RunFigures f{};
  for (int i = 0; i < repeat; ++i) {
    f = time_one(sc, log);
    walls.push_back(f.wall_s);
  }
  fs::remove(bench_log_file(log));
  return {median(walls), f.ticks, f.log_bytes};
}

// No log, ULog and CSV, one run of each in turn, `repeat` rounds: the three see the same drift
// in the machine's speed (these shared machines change by tens of percent within seconds).
std::array<RunFigures, 3> time_interleaved(const gnc::scenario::Scenario& sc, int repeat) {
  std::array<std::vector<double>, 3> walls;
  std::array<RunFigures, 3> f{};
  for (int i = 0; i < repeat; ++i)
    for (Log log : {Log::none, Log::ulog, Log::csv}) {
      f[int(log)] = time_one(sc, log);
      walls[int(log)].push_back(f[int(log)].wall_s);
    }
  for (Log log : {Log::ulog, Log::csv}) fs::remove(bench_log_file(log));
  for (int k = 0; k < 3; ++k) f[k].wall_s = median(walls[k]);
  return f;
}

// A run's log rows kept in memory, to be written again on their own.
struct RecordedRows final : gnc::run::LogSink {
  std::vector<gnc::run::Column> columns;
  std::vector<double> values;  // row-major
  void begin(const std::vector<gnc::run::Column>& c) override { columns = c; }
  void row(const double* v) override { values.insert(values.end(), v, v + columns.size()); }
  void end() override {}
};

// The CSV log alone: a run's rows formatted and written again, without the simulation. Its time
// bounds the real-time factor any simulator could reach with the log on.
double time_log_alone(const gnc::scenario::Scenario& sc, int repeat) {
  RecordedRows rows;
  gnc::run::simulate(sc, &rows);
  const fs::path log_file = fs::temp_directory_path() / "gnclab_bench_log_alone.csv";
  std::vector<double> walls;
  for (int i = 0; i < repeat; ++i) {
    gnc::run::CsvLog log(log_file);
    const auto start = Clock::now();
    log.begin(rows.columns);
    for (std::size_t k = 0; k < rows.values.size(); k += rows.columns.size()) log.row(&rows.values[k]);
    log.end();
    walls.push_back(seconds_since(start));
  }
  fs::remove(log_file);
  return median(walls);
}

// RK4 steps per second of the thesis quad's nonlinear model: hover thrust, no net moment and a
// slow torque-free tumble (every term live, the attitude bounded over the million steps),
// 1 kHz steps, nothing but the integrator.
double physics_steps_per_s(gnc::sim::Attitude attitude, bool lag_and_drag, int repeat) {
  using namespace gnc::sim;
  const Vehicle quad = thesis_quad();
  constexpr long steps = 1'000'000;
  constexpr double dt_s = 1e-3;
  std::vector<double> walls;
  double sink = 0;
  for (int r = 0; r < repeat; ++r) {
    Integrator integrator(Model::nonlinear, attitude);
    State x = State::Zero();
    x.segment<3>(P) << 0.1, -0.05, 0.2;
    StepInput in{Wrench{quad.hover_thrust_N(), Eigen::Vector3d::Zero()}};
    if (lag_and_drag) {
      in.rotors_vary = true;
      in.middle = Wrench{quad.hover_thrust_N() + 1e-3, Eigen::Vector3d(1e-7, -1e-7, 0)};
      in.end = Wrench{quad.hover_thrust_N() + 2e-3, Eigen::Vector3d(2e-7, -2e-7, 0)};
      in.drag_coeff_N_s_m = 0.1;
    }
    const auto start = Clock::now();
    for (long k = 0; k < steps; ++k) {
      if (lag_and_drag) in.start.external_force_I_N = -0.1 * x.segment<3>(VX);
      x = integrator.step(quad, x, in, dt_s);
    }
    walls.push_back(seconds_since(start));
    sink += x[Z];
  }
  if (!std::isfinite(sink)) fmt::print("(sink {})\n", sink);
  return double(steps) / median(walls);
}

// ns per controller step, through the loaded library's descriptor vs the class called directly.
struct CallFigures {
  double abi_ns, direct_ns;
};

// A plain, direct C++ call of the same code (kept out of line, as a call into any other
// translation unit would be), so the comparison isolates what the ABI adds: the indirect call
// through the descriptor and the adapter around the class.
[[gnu::noinline]] void direct_step(PidCascaded& p, const gnc_context& c, const gnc_state& x,
                                   const gnc_state& r, gnc_command& u) {
  p.step(c, x, r, u);
}

CallFigures time_controller_calls(const gnc::scenario::Scenario& sc) {
  const gnc_vehicle vehicle = gnc::sim::to_abi(sc.vehicle, sc.flight.rate_hz);
  gnc::run::SignalTable signals;
  gnc::run::MissionProgress mission;
  gnc::run::PluginInstance loaded(sc.controller, vehicle, signals, mission);  // from gnc_controllers.so

  std::vector<gnc_param_value> values;
  for (const auto& p : sc.controller.params)
    values.push_back({p.number, p.string.c_str(), p.array.empty() ? nullptr : p.array.data(), p.rows, p.cols});
  const gnc_host host{sizeof(gnc_host), nullptr, [](void*, gnc_log_level, const char*) {},
                      [](void*, const char*, const char*) { return int32_t(-1); },
                      [](void*, int32_t, float) {}, GNC_ABI_MINOR,
                               [](void*, uint32_t, uint32_t, int32_t) {}};
  char error[256];
  PidCascaded direct;
  const gnc::Init init{gnc::Params{PidCascaded::params, std::size(PidCascaded::params), values.data()},
                       vehicle, gnc::Host{&host}, error, sizeof error};
  if (direct.init(init) != GNC_OK) throw std::runtime_error(error);

  // Varied inputs, so neither path can be folded away.
  constexpr int distinct = 1024;
  std::vector<gnc_state> states(distinct);
  for (int i = 0; i < distinct; ++i) {
    states[i] = gnc_state{};
    states[i].pos_I_m[0] = 0.3f * std::sin(0.1f * float(i));
    states[i].pos_I_m[2] = -1.0f + 0.05f * std::cos(0.07f * float(i));
    states[i].euler_rad[1] = 0.02f * std::sin(0.13f * float(i));
  }
  gnc_state reference{};
  reference.pos_I_m[2] = -1.0f;
  constexpr int calls = 2'000'000;
  const float dt = 1.0f / float(sc.flight.rate_hz);
  float sink = 0;

  const gnc_plugin_descriptor& d = *loaded.slot().descriptor;
  void* instance = loaded.slot().instance;
  auto start = Clock::now();
  for (int i = 0; i < calls; ++i) {
    const gnc_context c{sizeof(gnc_context), uint32_t(i), float(i) * dt, dt};
    gnc_command u{};
    d.controller_step(instance, &c, &states[i % distinct], &reference, &u);
    sink += u.thrust_N;
  }
  const double abi_ns = seconds_since(start) * 1e9 / calls;

  start = Clock::now();
  for (int i = 0; i < calls; ++i) {
    const gnc_context c{sizeof(gnc_context), uint32_t(i), float(i) * dt, dt};
    gnc_command u{};
    direct_step(direct, c, states[i % distinct], reference, u);
    sink += u.thrust_N;
  }
  const double direct_ns = seconds_since(start) * 1e9 / calls;
  if (!std::isfinite(sink)) fmt::print("(sink {})\n", sink);
  return {abi_ns, direct_ns};
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 7;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--repeat") repeat = std::max(1, std::stoi(argv[i + 1]));
    else if (flag == "--only") only = argv[i + 1];
  }

  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);

  fmt::print("gnclab benchmark (median of {} runs, one core)\n\n", repeat);
  fmt::print("{:<56} {:>10} {:>12} {:>16}\n", "scenario", "wall ms", "x real time", "log MB/sim min");
  double demo_wall_s = 0;
  uint32_t demo_ticks = 0;
  // log_decimation 0: the scenario's own (every tick, as shipped).
  const struct { const char* file; Log log; uint64_t log_decimation; const char* label; } runs[] = {
      {"demo/hover_waypoints.toml", Log::csv, 0, "hover-and-waypoints demo, 60 s, CSV log on"},
      {"demo/hover_waypoints.toml", Log::ulog, 0, "hover-and-waypoints demo, 60 s, ULog log on"},
      {"demo/hover_waypoints.toml", Log::none, 0, "hover-and-waypoints demo, 60 s, no log"},
      {"fidelity/stage4.toml", Log::csv, 0, "noisy sensors, 3 estimators, estimate feedback, CSV log"},
      {"fidelity/stage4.toml", Log::ulog, 0, "noisy sensors, 3 estimators, estimate feedback, ULog"},
      {"fidelity/stage4.toml", Log::none, 0, "noisy sensors, 3 estimators, estimate feedback, no log"},
      {"representative/sim3_full_lqr_waypoints.toml", Log::ulog, 0, "Sim 3: full LQR, noisy, 2 KFs, ULog log on"},
      {"representative/sim3_full_lqr_waypoints.toml", Log::csv, 0, "Sim 3: full LQR, noisy, 2 KFs, CSV log on"},
      {"representative/sim3_full_lqr_waypoints.toml", Log::csv, 2, "Sim 3, CSV, log_decimation = 2 (59.5 Hz log)"},
      {"representative/sim3_full_lqr_waypoints.toml", Log::csv, 10, "Sim 3, CSV, log_decimation = 10 (11.9 Hz log)"},
      {"representative/sim3_full_lqr_waypoints.toml", Log::none, 0, "Sim 3: full LQR, noisy, 2 KFs, no log"},
  };
  for (const auto& r : runs) {
    if (std::string_view(r.label).find(only) == std::string_view::npos) continue;
    gnc::scenario::Scenario sc = load(r.file, registry);
    if (r.log_decimation) sc.output.log_decimation = r.log_decimation;
    const RunFigures f = time_run(sc, r.log, repeat);
    if (&r == &runs[0]) demo_wall_s = f.wall_s, demo_ticks = f.ticks;
    const std::string size =
        r.log == Log::none ? "" : fmt::format("{:.2f}", f.log_bytes / 1e6 / (sc.simulation.duration_s / 60));
    fmt::print("{:<56} {:>10.2f} {:>12.0f} {:>16}\n", r.label, f.wall_s * 1e3, sc.simulation.duration_s / f.wall_s, size);
  }
  if (constexpr std::string_view label = "Sim 3, the log's cost"; label.find(only) != std::string_view::npos) {
    const gnc::scenario::Scenario sim3 = load("representative/sim3_full_lqr_waypoints.toml", registry);
    const std::array<RunFigures, 3> f = time_interleaved(sim3, repeat);
    const RunFigures &none = f[int(Log::none)], &ulog = f[int(Log::ulog)], &csv = f[int(Log::csv)];
    const double sim3_duration_s = sim3.simulation.duration_s, minutes = sim3_duration_s / 60;
    fmt::print("\n{} (interleaved runs):      x real time  wall vs no log  MB per sim minute\n", label);
    fmt::print("  no log                                   {:>10.0f}  {:>13}  {:>17}\n", sim3_duration_s / none.wall_s, "", "");
    fmt::print("  ULog (log.ulg, the default)              {:>10.0f}  {:>+12.1f} %  {:>17.2f}\n", sim3_duration_s / ulog.wall_s,
               100 * (ulog.wall_s / none.wall_s - 1), ulog.log_bytes / 1e6 / minutes);
    fmt::print("  CSV (log.csv)                            {:>10.0f}  {:>+12.1f} %  {:>17.2f}\n", sim3_duration_s / csv.wall_s,
               100 * (csv.wall_s / none.wall_s - 1), csv.log_bytes / 1e6 / minutes);
  }
  if (constexpr std::string_view label = "the CSV log alone: Sim 3's rows written again";
      label.find(only) != std::string_view::npos) {
    const gnc::scenario::Scenario sim3 = load("representative/sim3_full_lqr_waypoints.toml", registry);
    const double log_s = time_log_alone(sim3, repeat);
    fmt::print("{:<56} {:>10.2f} {:>12.0f}  (the ceiling with the log on)\n", label, log_s * 1e3,
               sim3.simulation.duration_s / log_s);
  }

  if (constexpr std::string_view label = "raw physics"; label.find(only) != std::string_view::npos) {
    using gnc::sim::Attitude;
    fmt::print("\nraw physics: RK4 steps/s, nonlinear model, no sensors     steps/s\n");
    const struct { Attitude attitude; bool lag_and_drag; const char* label; } physics[] = {
        {Attitude::euler, false, "Euler angles, input held (before)"},
        {Attitude::quaternion, false, "quaternion, input held (after)"},
        {Attitude::euler, true, "Euler angles, motor lag + drag in the step"},
        {Attitude::quaternion, true, "quaternion, motor lag + drag in the step"},
    };
    for (const auto& p : physics)
      fmt::print("  {:<54} {:>12.3g}\n", p.label, physics_steps_per_s(p.attitude, p.lag_and_drag, repeat));
  }

  if (!only.empty()) return 0;
  const gnc::scenario::Scenario demo = load("demo/hover_waypoints.toml", registry);
  const CallFigures calls = time_controller_calls(demo);
  // Every tick makes one call per plugin (guidance, navigation chain, controller).
  const double calls_per_run = double(demo_ticks) * double(2 + demo.navigation.size());
  const double overhead_ns = std::max(0.0, calls.abi_ns - calls.direct_ns);
  fmt::print("\nplugin step (gnclab.pid_cascaded)          ns per call\n");
  fmt::print("  through the C ABI (loaded .so)           {:>8.2f}\n", calls.abi_ns);
  fmt::print("  same source, direct (out-of-line) call   {:>8.2f}\n", calls.direct_ns);
  fmt::print("  ABI overhead per call                    {:>8.2f}\n", overhead_ns);
  fmt::print("  ABI overhead share of the demo run time  {:>8.4f} %  ({:.0f} plugin calls per run)\n",
             100.0 * overhead_ns * calls_per_run / (demo_wall_s * 1e9), calls_per_run);
  return 0;
}
