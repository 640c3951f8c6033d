#include "scenario_files.hpp"

#include <doctest/doctest.h>
#include <fstream>

#include "common/error.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"
#include "test_plugins.hpp"

namespace gnc::test {

const std::filesystem::path& scenario_folder() { return scratch_folder(); }

std::filesystem::path write_scenario(std::string_view text, const std::string& name) {
  const std::filesystem::path file = scenario_folder() / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string case_file() { return (scenario_folder() / "case.toml").string(); }

std::string load_error(std::string_view text) {
  plugins::Registry registry = registry_with_test_plugins();
  try {
    scenario::load_scenario(write_scenario(text), registry);
  } catch (const Error& error) {
    return error.what();
  }
  FAIL("the scenario loaded, an error was expected");
  return {};
}

}  // namespace gnc::test
