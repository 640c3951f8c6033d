// A ULog reader (PX4's "ULog File Format", version 1) for every gnclab tool that reads logs:
// `gnclab log`, the report, compare and the exports. It reads any ULog, not only gnclab's:
// nested types are flattened, unknown message types are skipped with a warning (as the spec
// asks of readers), and a file cut in its data section (a run killed mid-flight) is read up to
// its last complete message, with a warning naming the byte where it ends.
//
// Refused with gnc::Error naming the file and the byte offset: not a ULog (bad magic), a
// version other than 1, incompatible flag bits this reader does not know (or appended data),
// a file that ends inside its header or definitions, a malformed format, info or parameter,
// and data for a msg_id never subscribed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gnc::ulog {

// One scalar (or array element) of a record: its ULog base type, name and byte offset. Arrays
// are flattened to `name_0`, `name_1`, ... and nested types to `outer_inner`; `_padding` fields
// are dropped.
struct Field {
  std::string type;  // "double", "float", "uint8_t", "int32_t", "bool", "char", ...
  std::string name;
  std::size_t offset = 0;
};

struct Topic {
  std::string name;          // the format's name
  uint8_t multi_id = 0;      // instance, for a format subscribed more than once
  std::vector<Field> fields; // timestamp first when the format has one
  std::size_t record_size = 0;
  std::string data;          // `count()` records of record_size bytes each, in file order
  std::size_t count() const { return record_size ? data.size() / record_size : 0; }
  const Field* field(std::string_view name) const;  // nullptr when absent
  double value(std::size_t record, const Field& field) const;  // any numeric type, as double
  uint64_t timestamp(std::size_t record) const;                 // the first field, uint64
};

struct InfoEntry {
  std::string type, name;  // "char[6]", "sys_name"
  std::string value;       // the raw bytes
  std::string text() const;  // a string as is; numbers (and arrays, comma-separated) shortest
};

struct Parameter {
  std::string name;
  double value;  // an int32_t or a float, exactly
  bool is_int;
};

struct Message {
  char level;  // '0' emergency ... '3' error, '4' warning, '6' info, '7' debug
  uint64_t timestamp_us;
  std::string text;
};

struct Log {
  std::vector<Topic> topics;  // in subscription order
  std::vector<InfoEntry> info;
  std::vector<Parameter> parameters;
  std::vector<Message> messages;
  std::vector<std::string> warnings;  // skipped message types, a truncated tail
  uint64_t file_size = 0;
  std::optional<uint64_t> truncated_at;  // the byte where an incomplete last message starts

  const Topic* topic(std::string_view name, uint8_t multi_id = 0) const;
  const InfoEntry* find_info(std::string_view name) const;
};

// Throws gnc::Error ("<name>: byte <offset>: <what>; <what to do>").
Log parse(std::string_view bytes, std::string_view name);
Log read(const std::filesystem::path& file);

}  // namespace gnc::ulog
