// The one JSON rule every gnclab file follows (common/json.hpp): numbers in shortest
// round-trip form, NaN/Inf and "never" as names, nesting bounded, errors with line and column.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "common/error.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "run/metrics.hpp"
#include "scratch.hpp"

using gnc::json::Json;
namespace json = gnc::json;

namespace {

std::string error_of(std::string_view text) {
  try {
    json::parse(text);
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return "";
}

std::string shortest(double x) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
}

}  // namespace

TEST_CASE("json: doubles are written in their shortest round-trip form and read back exactly") {
  std::mt19937_64 bits(7);
  std::uniform_real_distribution<double> metric(-100, 100);
  for (int i = 0; i < 200000; ++i) {
    double x;
    if (i % 2) {
      x = metric(bits);  // values like the metrics'
    } else {
      const uint64_t b = bits();
      std::memcpy(&x, &b, sizeof x);  // any bit pattern: subnormals, huge and tiny exponents
      if (!std::isfinite(x)) continue;
    }
    const std::string text = json::dump(Json(x), json::Layout::compact);
    REQUIRE(text == shortest(x));
    REQUIRE(json::to_number(json::parse(text)) == x);
    // Written, read and written again: the same bytes (what --resume and merge rely on).
    REQUIRE(json::dump(json::parse(text), json::Layout::compact) == text);
  }
  // nlohmann's own writer (Grisu2) is one digit longer for some doubles; this one is not.
  CHECK(json::dump(Json(-25.72348768711778), json::Layout::compact) == "-25.72348768711778");
  CHECK(json::dump(Json(100.0), json::Layout::compact) == "100");
  CHECK(json::dump(Json(1e-6), json::Layout::compact) == "1e-06");
}

TEST_CASE("json: NaN and infinities are the names Python and JavaScript read back") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(json::number(std::nan("")) == "NaN");
  CHECK(json::number(inf) == "Infinity");
  CHECK(json::number(-inf) == "-Infinity");
  CHECK(json::number(0.5) == 0.5);
  CHECK(std::isnan(*json::to_number("NaN")));
  CHECK(*json::to_number("Infinity") == inf);
  CHECK(*json::to_number("-Infinity") == -inf);
  CHECK(!json::to_number("never"));
  CHECK(!json::to_number(nullptr));
  // A non-finite double put into a document directly is still written as valid JSON.
  CHECK(json::dump(Json{{"x", std::nan("")}}, json::Layout::compact) == R"({"x":"NaN"})");
}

TEST_CASE("json: metrics carry 'never' for an event that did not happen, and read back as written") {
  const std::vector<gnc::run::Figure> figures = {{"x_settling_time", -1, "s"},
                                                 {"shutdown", 12.5, "s"},
                                                 {"position_rms_error", std::nan(""), "m"}};
  const Json metrics = gnc::run::figures_json(figures);
  CHECK(metrics["x_settling_time"]["value"] == "never");
  CHECK(metrics["shutdown"]["value"] == 12.5);
  CHECK(metrics["position_rms_error"]["value"] == "NaN");
  const auto back = gnc::run::figures_from_json(json::parse(json::dump(metrics)));
  REQUIRE(back);
  REQUIRE(back->size() == 3);
  CHECK((*back)[0].value == -1);
  CHECK(gnc::run::never_happened((*back)[0]));
  CHECK((*back)[1].value == 12.5);
  CHECK(std::isnan((*back)[2].value));
  // "never" is a value only events and settling times can have.
  CHECK(!gnc::run::figures_from_json(json::parse(R"({"max_roll": {"value": "never", "unit": "deg"}})")));
  CHECK(!gnc::run::figures_from_json(json::parse(R"({"max_roll": {"value": null, "unit": "deg"}})")));
}

TEST_CASE("json: the pretty layout is two-space indented, one member per line, in insertion order") {
  const Json doc = {{"schema_version", 1}, {"b", Json::array({1, 2})}, {"a", Json::object()}, {"s", "x<y"}};
  CHECK(json::dump(doc) == "{\n  \"schema_version\": 1,\n  \"b\": [\n    1,\n    2\n  ],\n  \"a\": {},\n  \"s\": \"x<y\"\n}\n");
  CHECK(json::script_safe(json::dump(doc, json::Layout::compact)) ==
        R"({"schema_version":1,"b":[1,2],"a":{},"s":"x\u003cy"})");
  CHECK(json::parse(json::script_safe(R"(["</script><!--"])"))[0] == "</script><!--");
}

TEST_CASE("json: what JSON does not allow is refused with line and column") {
  // nlohmann names the column where the offending token ends.
  CHECK(error_of("{\n  \"seed\": 1\n  \"status\": 2\n}") ==
        "line 3, column 10: syntax error while parsing object - unexpected string literal; expected '}'");
  CHECK(error_of("[nan]").starts_with("line 1, column 3: syntax error while parsing value - invalid literal"));
  CHECK(error_of("[0001]").starts_with("line 1, column 3: syntax error"));
  CHECK(error_of("").starts_with("line 1, column 1: "));
  CHECK(error_of("{\"a\": 1} x").starts_with("line 1, column 10: syntax error"));
}

TEST_CASE("json: nesting deeper than the limit is refused before parsing, naming where") {
  // 50,000 levels once crashed gnclab report (a recursive reader); now a clear error.
  const std::string deep = std::string(50000, '[') + std::string(50000, ']');
  CHECK(error_of(deep) == "line 1, column 65: nested deeper than 64 levels; gnclab's files nest a few "
                          "levels, so this is not one of them");
  const std::string at_limit = std::string(64, '[') + std::string(64, ']');
  CHECK(error_of(at_limit).empty());
  // Brackets inside strings are text, not nesting.
  CHECK(error_of("[\"" + std::string(100, '[') + "\\\"\"]").empty());
}

TEST_CASE("text files: written whole under a temporary name, never through a planted symlink") {
  namespace fs = std::filesystem;
  const fs::path dir = gnc::test::scratch_file("write_text_file");
  fs::create_directories(dir);
  const fs::path target = dir / "victim.txt", link = dir / "metrics.json";
  gnc::write_text_file(target, "keep me\n");
  fs::create_symlink(target, link);
  gnc::write_text_file(link, "{}\n");
  CHECK(gnc::read_text_file(target) == "keep me\n");  // the symlink was replaced, not followed
  CHECK(!fs::is_symlink(link));
  CHECK(gnc::read_text_file(link) == "{}\n");
  for (const auto& entry : fs::directory_iterator(dir))  // no temporary file left behind
    CHECK(entry.path().filename().string().find(".partial-") == std::string::npos);
  // A folder that does not exist: the error names the file.
  try {
    gnc::write_text_file(dir / "no_such_folder" / "x.json", "{}");
    FAIL("no error");
  } catch (const gnc::Error& e) {
    CHECK(std::string(e.what()).find("cannot write '" + (dir / "no_such_folder" / "x.json").string() + "'") == 0);
  }
}
