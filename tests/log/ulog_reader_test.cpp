// The ULog writer and reader on their own: what one writes the other reads back, and what a
// reader must do with bad or cut input (PX4's "ULog File Format": unknown message types are
// skipped, a truncated tail is read up to its last complete message).
#include <algorithm>
#include <cstring>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/text_file.hpp"
#include "log/topics.hpp"
#include "log/ulog_reader.hpp"
#include "log/ulog_writer.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using gnc::test::scratch_file;

namespace {

// A small log: one topic of 3 records, an info, two parameters, a logged message.
std::string small_log(const std::string& name) {
  const fs::path file = scratch_file(name + ".ulg");
  {
    gnc::ulog::Writer w(file);
    using gnc::ulog::TopicOf;
    using gnc::ulog::BarometerRecord;
    w.format(gnc::ulog::format_string(TopicOf<BarometerRecord>::name, TopicOf<BarometerRecord>::fields));
    w.info("sys_name", std::string_view("gnclab"));
    w.info("seed", uint64_t(42));
    w.parameter("controller/gain", 1.5f);
    w.parameter("controller/steps", int32_t(7));
    const uint16_t id = w.subscribe("barometer");
    for (int i = 0; i < 3; ++i) {
      const double t = i / 50.0;  // 50 Hz
      w.data(id, BarometerRecord{gnc::ulog::timestamp_us(t), t, float(i) * 0.5f, uint8_t(i != 1), {}});
    }
    w.logged(gnc::ulog::Level::warning, 20000, "guidance 'x': close to the ground");
    w.finish();
  }
  return *gnc::read_text_file(file);
}

std::string error_of(const std::string& bytes) {
  try {
    gnc::ulog::parse(bytes, "bad.ulg");
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Where the data section starts in small_log(): the first 'A' message.
std::size_t first_subscription(const std::string& bytes) {
  std::size_t at = 16;
  while (bytes[at + 2] != 'A') at += 3 + uint8_t(bytes[at]) + 256 * uint8_t(bytes[at + 1]);
  return at;
}

}  // namespace

TEST_CASE("what the ULog writer writes, the reader reads back: formats, info, parameters, data, messages") {
  const gnc::ulog::Log log = gnc::ulog::parse(small_log("roundtrip"), "roundtrip.ulg");
  CHECK(log.warnings.empty());
  CHECK_FALSE(log.truncated_at);
  REQUIRE(log.topics.size() == 1);
  const gnc::ulog::Topic& baro = log.topics[0];
  CHECK(baro.name == "barometer");
  CHECK(baro.record_size == sizeof(gnc::ulog::BarometerRecord));
  REQUIRE(baro.count() == 3);
  REQUIRE(baro.fields.size() == 4);  // timestamp, t_s, alt_m, valid: the padding is dropped
  CHECK(baro.timestamp(2) == 40000);
  CHECK(baro.value(1, *baro.field("t_s")) == 1 / 50.0);
  CHECK(baro.value(2, *baro.field("alt_m")) == 1.0);
  CHECK(baro.value(1, *baro.field("valid")) == 0);
  REQUIRE(log.find_info("sys_name"));
  CHECK(log.find_info("sys_name")->text() == "gnclab");
  CHECK(log.find_info("seed")->text() == "42");
  REQUIRE(log.parameters.size() == 2);
  CHECK(log.parameters[0].name == "controller/gain");
  CHECK(log.parameters[0].value == 1.5);
  CHECK(log.parameters[1].is_int);
  CHECK(log.parameters[1].value == 7);
  REQUIRE(log.messages.size() == 1);
  CHECK(log.messages[0].level == '4');
  CHECK(log.messages[0].timestamp_us == 20000);
  CHECK(log.messages[0].text == "guidance 'x': close to the ground");
}

TEST_CASE("the writer leaves only a .partial file until finish(), then renames it") {
  const fs::path file = scratch_file("partial.ulg");
  {
    gnc::ulog::Writer w(file);
    w.format("a:uint64_t timestamp;");
    CHECK(fs::exists(file.string() + ".partial"));
    CHECK_FALSE(fs::exists(file));
  }  // destroyed without finish(): a run that stopped
  CHECK(fs::exists(file.string() + ".partial"));
  CHECK_FALSE(fs::exists(file));
  gnc::ulog::Writer w(file);
  w.subscribe("a");
  w.finish();
  CHECK(fs::exists(file));
  CHECK_FALSE(fs::exists(file.string() + ".partial"));
}

TEST_CASE("a file that is not ULog is refused at byte 0") {
  CHECK(error_of("t_s,tick,x_m\n0,0,0\n") ==
        "bad.ulg: byte 0: not a ULog file (it does not start with the ULog magic bytes 'ULog' 01 12 35)");
  CHECK(error_of("") .find("byte 0: not a ULog file") != std::string::npos);
}

TEST_CASE("unknown incompatible flag bits are refused, naming their byte") {
  std::string bytes = small_log("incompat");
  bytes[16 + 3 + 8 + 2] = char(0x04);  // incompat_flags[2]: no flag defined there
  CHECK(error_of(bytes) == "bad.ulg: byte 29: unknown incompatible flag bits 0x04 in byte 2 of incompat_flags: "
                           "this reader cannot read the file safely");
  bytes = small_log("appended");
  bytes[16 + 3 + 8] = char(0x01);  // DATA_APPENDED
  CHECK(error_of(bytes).find("byte 27: the log has appended data") != std::string::npos);
}

TEST_CASE("unknown compatible flag bits are accepted") {
  std::string bytes = small_log("compat");
  bytes[16 + 3] = char(0xff);
  CHECK(gnc::ulog::parse(bytes, "compat.ulg").topics.at(0).count() == 3);
}

TEST_CASE("a message whose size runs past the end of the file in the definitions is an error at its offset") {
  std::string bytes = small_log("past_end");
  const std::size_t format_at = 16 + 3 + 40;  // the first message after the flag bits
  bytes.resize(format_at + 10);                // its header says more than is left
  const std::size_t format_size =
      gnc::ulog::format_string("barometer", gnc::ulog::TopicOf<gnc::ulog::BarometerRecord>::fields).size();
  CHECK(error_of(bytes) == fmt::format("bad.ulg: byte {}: the 'F' message's size ({} bytes) runs past the end of "
                                       "the file ({} bytes), in its definitions",
                                       format_at, format_size, format_at + 10));
}

TEST_CASE("a file that ends in its definitions is an error naming where") {
  const std::string bytes = small_log("defs");
  const std::size_t data_at = first_subscription(bytes);
  CHECK(error_of(bytes.substr(0, data_at)) ==
        fmt::format("bad.ulg: byte {}: the file ends in its definitions, before any data; the run that wrote it "
                    "stopped before it started logging",
                    data_at));
  CHECK(error_of(bytes.substr(0, data_at + 2)).find(fmt::format("byte {}: the file ends inside a message header", data_at)) !=
        std::string::npos);
  CHECK(error_of(bytes.substr(0, 16 + 2)).find("byte 16: the file ends inside a message header") != std::string::npos);
  CHECK(error_of(bytes.substr(0, 10)).find("byte 0: the file ends inside its 16-byte ULog header") != std::string::npos);
}

TEST_CASE("a log cut anywhere in its data section reads up to its last complete message, with a warning") {
  const std::string bytes = small_log("cut");
  const std::size_t data_at = first_subscription(bytes);
  std::size_t complete = 0;  // records seen at the previous cut
  // From where the first subscription's header says it is one: a cut within those 3 bytes
  // cannot be told from a cut in the definitions (below).
  std::vector<std::size_t> boundaries;  // where each message of the data section ends
  for (std::size_t at = data_at; at < bytes.size(); at += 3 + uint8_t(bytes[at]) + 256 * uint8_t(bytes[at + 1]))
    boundaries.push_back(at);
  for (std::size_t cut = data_at + 3; cut < bytes.size(); ++cut) {
    const gnc::ulog::Log log = gnc::ulog::parse(bytes.substr(0, cut), "cut.ulg");
    if (std::find(boundaries.begin(), boundaries.end(), cut) != boundaries.end()) {
      CHECK_FALSE(log.truncated_at);  // cut between two messages: a whole (shorter) log
      CHECK(log.warnings.empty());
      continue;
    }
    REQUIRE(log.truncated_at);
    REQUIRE(*log.truncated_at < cut);
    REQUIRE(log.warnings.size() == 1);
    CHECK(log.warnings[0].find(fmt::format("cut.ulg: byte {}: the file ends inside a message", *log.truncated_at)) == 0);
    const std::size_t records = log.topics.empty() ? 0 : log.topics[0].count();
    CHECK(records >= complete);  // never fewer records for more bytes
    complete = records;
  }
  CHECK(complete == 3);
}

TEST_CASE("unknown message types are skipped with one warning per type") {
  std::string bytes = small_log("unknown");
  const std::size_t data_at = first_subscription(bytes);
  const std::string unknown = std::string("\x02\x00", 2) + "Zab";  // type 'Z', 2 bytes
  bytes.insert(data_at, unknown + unknown);
  const gnc::ulog::Log log = gnc::ulog::parse(bytes, "unknown.ulg");
  CHECK(log.topics.at(0).count() == 3);
  REQUIRE(log.warnings.size() == 1);
  CHECK(log.warnings[0] == fmt::format("unknown.ulg: skipped 2 message(s) of unknown type 'Z' (first at byte {})", data_at));
}

TEST_CASE("data for a msg_id never subscribed is an error at its offset") {
  std::string bytes = small_log("orphan");
  const std::string orphan = std::string("\x02\x00", 2) + "D" + std::string("\x09\x00", 2);
  bytes += orphan;
  CHECK(error_of(bytes) == fmt::format("bad.ulg: byte {}: data for msg_id 9, never subscribed", bytes.size() - 5));
}

TEST_CASE("nested types and arrays of another writer's log are flattened to identifier names") {
  std::string bytes = small_log("nested").substr(0, 16 + 3 + 40);
  auto message = [&](char type, const std::string& body) {
    bytes += char(body.size() & 0xff);
    bytes += char(body.size() >> 8);
    bytes += type;
    bytes += body;
  };
  message('F', "inner:float[2] v;uint8_t[3] _padding0;");
  message('F', "outer:uint64_t timestamp;inner[2] esc;");
  message('A', std::string("\x00\x00\x00", 3) + "outer");
  std::string record(8 + 2 * 11, '\0');
  const float v = 2.5f;
  std::memcpy(record.data() + 8 + 11 + 4, &v, 4);  // esc[1].v[1]
  message('D', std::string("\x00\x00", 2) + record);
  const gnc::ulog::Log log = gnc::ulog::parse(bytes, "nested.ulg");
  const gnc::ulog::Topic& t = log.topics.at(0);
  CHECK(t.record_size == 30);
  REQUIRE(t.field("esc_1_v_1"));
  CHECK(t.value(0, *t.field("esc_1_v_1")) == 2.5);
  CHECK(t.fields.size() == 5);  // timestamp and 4 floats; padding dropped
}
