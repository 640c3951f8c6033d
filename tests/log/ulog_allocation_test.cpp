// The hot loop stays allocation-free with the ULog log on: what the recorder allocates does not
// grow with the flight's length (it is all at begin() and end()). Counted by replacing the
// global operator new in this test program.
#include <atomic>
#include <cstdlib>
#include <doctest/doctest.h>
#include <new>

#include "run/simulation.hpp"
#include "run/ulog_recorder.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Allocations of one flight of `duration_s`, with or without the ULog log.
long allocations_of_flight(double duration_s, bool with_log) {
  static gnc::plugins::Registry registry = [] {
    gnc::plugins::Registry r;
    r.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    return r;
  }();
  gnc::scenario::Scenario sc = gnc::scenario::load_scenario(
      std::filesystem::path(GNCLAB_SOURCE_DIR) / "scenarios/representative/sim3_full_lqr_waypoints.toml", registry);
  sc.simulation.duration_s = duration_s;
  gnc::run::UlogRecorder ulog(gnc::test::scratch_file("allocations.ulg"), 1);
  const long before = allocations.load();
  gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, with_log ? &ulog : nullptr});
  return allocations.load() - before;
}

}  // namespace

TEST_CASE("recording log.ulg allocates nothing per tick: the log's allocations do not grow with the flight") {
  const long log_10s = allocations_of_flight(10, true) - allocations_of_flight(10, false);
  const long log_60s = allocations_of_flight(60, true) - allocations_of_flight(60, false);
  CHECK(log_10s > 0);  // the definitions, the info entries: counted, so the counter works
  CHECK(log_60s == log_10s);  // 1190 more flight ticks, 6 times the records: no more allocations
}
