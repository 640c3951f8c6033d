// Child-process isolation: whatever a task does, the parent gets a result for it.
#include <doctest/doctest.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <unistd.h>

#include "compare/isolated.hpp"

using namespace gnc::compare;

namespace {

std::map<std::size_t, ChildExit> run_all(std::size_t count, const std::function<std::string(std::size_t)>& task,
                                         Isolation limits, std::size_t* started = nullptr) {
  std::map<std::size_t, ChildExit> exits;
  const std::size_t n =
      run_isolated(count, task, limits, [&](std::size_t i, ChildExit&& e) { exits[i] = std::move(e); });
  if (started) *started = n;
  return exits;
}

}  // namespace

TEST_CASE("compare returns each child's output to the parent") {
  const auto exits = run_all(5, [](std::size_t i) { return std::string(100000 + i, 'x'); }, {2, 10, {}});
  REQUIRE(exits.size() == 5);
  for (const auto& [i, e] : exits) {
    CHECK(e.how == ChildExit::How::exited);
    CHECK(e.code == 0);
    CHECK(e.output.size() == 100000 + i);  // larger than a pipe's buffer
  }
}

TEST_CASE("compare reports a child's exception or exit or signal or hang as that child's own") {
  const auto exits = run_all(
      5,
      [](std::size_t i) -> std::string {
        if (i == 1) throw std::runtime_error("init failed: gain must be > 0");
        if (i == 2) std::_Exit(7);
        if (i == 3) std::raise(SIGSEGV);
        if (i == 4) {
          volatile bool forever = true;
          while (forever) {
          }
        }
        return "fine";
      },
      {3, 0.5, {}});
  CHECK(exits.at(0).output == "fine");
  CHECK(exits.at(1).code == 1);
  CHECK(exits.at(1).output == "init failed: gain must be > 0");
  CHECK(exits.at(2).code == 7);
  CHECK(exits.at(3).how == ChildExit::How::signalled);
  CHECK(exits.at(3).code == SIGSEGV);
  CHECK(exits.at(4).how == ChildExit::How::timed_out);
  CHECK(exits.at(4).wall_s >= 0.5);
  CHECK(exits.at(4).wall_s < 5);  // killed, not waited for
}

TEST_CASE("compare runs at most jobs children at once") {
  // Each child reports how many siblings' marker files exist while it runs.
  const std::string folder = "/tmp/gnclab_isolated_test_" + std::to_string(::getpid());
  std::system(("mkdir -p " + folder).c_str());
  const auto exits = run_all(
      6,
      [&](std::size_t i) {
        const std::string mine = folder + "/" + std::to_string(i);
        std::fclose(std::fopen(mine.c_str(), "w"));
        ::usleep(50000);
        int running = 0;
        for (int j = 0; j < 6; ++j)
          running += ::access((folder + "/" + std::to_string(j)).c_str(), F_OK) == 0;
        std::remove(mine.c_str());
        return std::to_string(running);
      },
      {2, 10, {}});
  std::system(("rm -rf " + folder).c_str());
  for (const auto& [i, e] : exits) CHECK(std::stoi(e.output) <= 2);
}

TEST_CASE("compare stops the running children when asked, and starts no more") {
  // Two children at a time that would run for a minute, but task 0, which ends at once. The
  // stop comes once task 2 is running (its marker file exists).
  const std::string marker = "/tmp/gnclab_isolated_stop_" + std::to_string(::getpid());
  std::size_t started = 0;
  const auto exits = run_all(
      6,
      [&](std::size_t i) -> std::string {
        if (i == 0) return "quick";
        std::signal(SIGTERM, SIG_DFL);  // as in gnclab (this test's framework catches SIGTERM)
        if (i == 2) std::fclose(std::fopen(marker.c_str(), "w"));
        ::sleep(60);
        return "slow";
      },
      {2, 120, [&] { return ::access(marker.c_str(), F_OK) == 0; }}, &started);
  std::remove(marker.c_str());
  CHECK(started == 3);
  REQUIRE(exits.size() == 3);
  CHECK(exits.at(0).how == ChildExit::How::exited);
  CHECK(exits.at(0).output == "quick");
  for (std::size_t i : {1, 2}) {
    CHECK(exits.at(i).how == ChildExit::How::stopped);
    CHECK(exits.at(i).wall_s < 5);  // stopped, not waited for
  }
}

TEST_CASE("compare describes a signal by name") {
  CHECK(signal_description(SIGSEGV) == "SIGSEGV (Segmentation fault)");
}
