#include "log/ulog_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fmt/format.h>
#include <map>

#include "common/error.hpp"
#include "common/text_file.hpp"

namespace gnc::ulog {

namespace {

constexpr unsigned char magic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};

std::size_t base_size(std::string_view type) {
  static const std::pair<std::string_view, std::size_t> sizes[] = {
      {"int8_t", 1}, {"uint8_t", 1}, {"int16_t", 2}, {"uint16_t", 2}, {"int32_t", 4}, {"uint32_t", 4},
      {"int64_t", 8}, {"uint64_t", 8}, {"float", 4}, {"double", 8}, {"bool", 1}, {"char", 1}};
  for (const auto& [name, size] : sizes)
    if (name == type) return size;
  return 0;
}

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double numeric(std::string_view type, const char* p) {
  if (type == "double") return load<double>(p);
  if (type == "float") return load<float>(p);
  if (type == "uint8_t" || type == "bool" || type == "char") return load<uint8_t>(p);
  if (type == "int8_t") return load<int8_t>(p);
  if (type == "uint16_t") return load<uint16_t>(p);
  if (type == "int16_t") return load<int16_t>(p);
  if (type == "uint32_t") return load<uint32_t>(p);
  if (type == "int32_t") return load<int32_t>(p);
  if (type == "uint64_t") return double(load<uint64_t>(p));
  if (type == "int64_t") return double(load<int64_t>(p));
  return 0;
}

// A format as written: "name:type field;type[N] field;..."
struct RawField {
  std::string type, name;
  std::size_t count = 0;  // 0: scalar
};
struct RawFormat {
  std::string name;
  std::vector<RawField> fields;
};

class Parser {
 public:
  Parser(std::string_view bytes, std::string_view name) : b_(bytes), name_(name) {}

  Log run() {
    log_.file_size = b_.size();
    header();
    bool in_data = false;
    std::size_t at = 16;
    bool first = true;
    while (at < b_.size()) {
      if (b_.size() - at < 3) {
        if (!in_data) fail(at, "the file ends inside a message header, in its definitions");
        truncated(at);
        break;
      }
      const uint16_t size = load<uint16_t>(b_.data() + at);
      const char type = b_[at + 2];
      if (at + 3 + size > b_.size()) {
        if (!in_data && data_section_type(type)) {  // cut in the first message of the data
          resolve_formats(at);
          in_data = true;
        }
        if (!in_data)
          fail(at, fmt::format("the '{}' message's size ({} bytes) runs past the end of the file ({} bytes), "
                               "in its definitions",
                               printable(type), size, b_.size()));
        truncated(at);
        break;
      }
      const std::string_view body = b_.substr(at + 3, size);
      if (first && type != 'B') fail(at, "the flag bits message ('B') must follow the header");
      if (data_section_type(type)) {
        if (!in_data) resolve_formats(at);
        in_data = true;
      }
      message(at, type, body, in_data);
      first = false;
      at += 3 + size;
    }
    if (!in_data) fail(at, "the file ends in its definitions, before any data; the run that wrote it "
                           "stopped before it started logging");
    for (const auto& [type, count] : skipped_)
      log_.warnings.push_back(fmt::format("{}: skipped {} message(s) of unknown type '{}' (first at byte {})",
                                          name_, count.first, printable(type), count.second));
    return std::move(log_);
  }

 private:
  static bool data_section_type(char type) {
    return type == 'A' || type == 'D' || type == 'L' || type == 'C' || type == 'R' || type == 'O' || type == 'S';
  }
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw Error(fmt::format("{}: byte {}: {}", name_, at, what));
  }
  static std::string printable(char c) {
    return c >= 32 && c < 127 ? std::string(1, c) : fmt::format("\\x{:02x}", uint8_t(c));
  }
  void truncated(std::size_t at) {
    log_.truncated_at = at;
    log_.warnings.push_back(fmt::format("{}: byte {}: the file ends inside a message (cut short, or its "
                                        "run was stopped): read up to the last complete message",
                                        name_, at));
  }

  void header() {
    if (b_.size() < 16 || std::memcmp(b_.data(), magic, 7) != 0)
      fail(0, b_.size() < 16 && b_.size() >= 7 && std::memcmp(b_.data(), magic, 7) == 0
                  ? "the file ends inside its 16-byte ULog header"
                  : "not a ULog file (it does not start with the ULog magic bytes 'ULog' 01 12 35)");
    if (uint8_t(b_[7]) != 1)
      fail(7, fmt::format("ULog version {}; this reader knows version 1", uint8_t(b_[7])));
  }

  void flags(std::size_t at, std::string_view body) {
    if (body.size() < 40) fail(at, fmt::format("the flag bits message holds {} bytes, not 40", body.size()));
    for (int i = 0; i < 8; ++i) {
      const uint8_t incompatible = uint8_t(body[8 + i]);
      if (i == 0 && (incompatible & 1))
        fail(at + 3 + 8, "the log has appended data (incompatible flag DATA_APPENDED), which this reader "
                         "does not read");
      if (incompatible)
        fail(at + 3 + 8 + i, fmt::format("unknown incompatible flag bits 0x{:02x} in byte {} of "
                                         "incompat_flags: this reader cannot read the file safely",
                                         incompatible, i));
    }
  }

  void format(std::size_t at, std::string_view body) {
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos || colon == 0) fail(at, "a format without 'name:'");
    RawFormat f{std::string(body.substr(0, colon)), {}};
    std::string_view rest = body.substr(colon + 1);
    while (!rest.empty()) {
      const std::size_t semi = rest.find(';');
      std::string_view item = rest.substr(0, semi);
      rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
      if (item.empty()) continue;
      const std::size_t space = item.find(' ');
      if (space == std::string_view::npos) fail(at, fmt::format("format '{}': field '{}' has no type", f.name, item));
      RawField field{std::string(item.substr(0, space)), std::string(item.substr(space + 1)), 0};
      if (const std::size_t bracket = field.type.find('['); bracket != std::string::npos) {
        const char* first = field.type.data() + bracket + 1;
        const char* last = field.type.data() + field.type.size() - 1;
        if (std::from_chars(first, last, field.count).ptr != last || *last != ']' || field.count == 0)
          fail(at, fmt::format("format '{}': bad array type '{}'", f.name, field.type));
        field.type.resize(bracket);
      }
      f.fields.push_back(std::move(field));
    }
    raw_formats_[f.name] = std::move(f);
  }

  // The flattened fields of `format` from byte `offset`; returns its size.
  std::size_t flatten(std::size_t at, const std::string& format, const std::string& prefix, std::size_t offset,
                      std::vector<Field>& out, int depth) {
    if (depth > 8) fail(at, fmt::format("format '{}' nests more than 8 levels (or itself)", format));
    const auto found = raw_formats_.find(format);
    if (found == raw_formats_.end()) fail(at, fmt::format("no format '{}' is defined", format));
    const std::size_t start = offset;
    for (const RawField& f : found->second.fields) {
      const std::size_t n = std::max<std::size_t>(f.count, 1);
      const bool padding = f.name.starts_with("_padding");
      for (std::size_t i = 0; i < n; ++i) {
        const std::string name =
            prefix + (f.count && f.type != "char" ? fmt::format("{}_{}", f.name, i) : f.name);
        if (const std::size_t size = base_size(f.type)) {
          if (f.type == "char" && f.count) {  // a string field: its bytes, as one field
            if (!padding && i == 0) out.push_back({"char", name, offset});
            offset += size;
            continue;
          }
          if (!padding) out.push_back({f.type, name, offset});
          offset += size;
        } else {
          offset += flatten(at, f.type, name + "_", offset, out, depth + 1);
        }
      }
    }
    return offset - start;
  }

  void resolve_formats(std::size_t at) {
    for (const auto& [name, raw] : raw_formats_) {
      std::vector<Field> fields;
      const std::size_t size = flatten(at, name, "", 0, fields, 0);
      formats_[name] = {fields, size};
    }
  }

  void key_value(std::size_t at, std::string_view body, std::string& type, std::string& name,
                 std::string& value, const char* what) {
    if (body.empty()) fail(at, fmt::format("an empty {} message", what));
    const std::size_t key_size = uint8_t(body[0]);
    if (1 + key_size > body.size()) fail(at, fmt::format("the {} key runs past its message", what));
    const std::string_view key = body.substr(1, key_size);
    const std::size_t space = key.find(' ');
    if (space == std::string_view::npos) fail(at, fmt::format("the {} key '{}' has no type", what, key));
    type = key.substr(0, space);
    name = key.substr(space + 1);
    value = body.substr(1 + key_size);
  }

  void message(std::size_t at, char type, std::string_view body, bool in_data) {
    switch (type) {
      case 'B': flags(at, body); return;
      case 'F':
        if (in_data) fail(at, "a format after the data section began");
        format(at, body);
        return;
      case 'I':
      case 'M': {
        InfoEntry e;
        if (type == 'M') {
          if (body.empty()) fail(at, "an empty multi-info message");
          body.remove_prefix(1);  // is_continued: kept as separate entries
        }
        key_value(at, body, e.type, e.name, e.value, "info");
        log_.info.push_back(std::move(e));
        return;
      }
      case 'P':
      case 'Q': {
        std::string t, n, v;
        if (type == 'Q') {
          if (body.empty()) fail(at, "an empty default-parameter message");
          body.remove_prefix(1);
        }
        key_value(at, body, t, n, v, "parameter");
        if ((t != "int32_t" && t != "float") || v.size() != 4)
          fail(at, fmt::format("parameter '{}' of type '{}' with {} bytes (int32_t or float, 4 bytes)", n, t, v.size()));
        if (type == 'Q') return;  // defaults: not the values flown
        const double value = t == "float" ? double(load<float>(v.data())) : double(load<int32_t>(v.data()));
        auto same = std::find_if(log_.parameters.begin(), log_.parameters.end(),
                                 [&](const Parameter& p) { return p.name == n; });
        if (same != log_.parameters.end()) same->value = value;  // a change during the run: the last
        else log_.parameters.push_back({n, value, t == "int32_t"});
        return;
      }
      case 'A': {
        if (body.size() < 4) fail(at, "a subscription ('A') shorter than 4 bytes");
        const uint8_t multi_id = uint8_t(body[0]);
        const uint16_t msg_id = load<uint16_t>(body.data() + 1);
        const std::string format_name(body.substr(3));
        const auto found = formats_.find(format_name);
        if (found == formats_.end())
          fail(at, fmt::format("a subscription to '{}', which no format defines", format_name));
        if (topic_of_.count(msg_id)) fail(at, fmt::format("msg_id {} subscribed twice", msg_id));
        Topic t{format_name, multi_id, found->second.first, found->second.second, {}};
        topic_of_[msg_id] = log_.topics.size();
        log_.topics.push_back(std::move(t));
        return;
      }
      case 'D': {
        if (body.size() < 2) fail(at, "a data message shorter than its msg_id");
        const uint16_t msg_id = load<uint16_t>(body.data());
        const auto found = topic_of_.find(msg_id);
        if (found == topic_of_.end()) fail(at, fmt::format("data for msg_id {}, never subscribed", msg_id));
        Topic& t = log_.topics[found->second];
        const std::string_view payload = body.substr(2);
        if (payload.size() < t.record_size)
          fail(at, fmt::format("a '{}' record of {} bytes; its format has {}", t.name, payload.size(), t.record_size));
        t.data.append(payload.data(), t.record_size);
        return;
      }
      case 'L':
      case 'C': {
        const std::size_t head = type == 'L' ? 9 : 11;
        if (body.size() < head) fail(at, "a logged message shorter than its level and timestamp");
        log_.messages.push_back({body[0], load<uint64_t>(body.data() + head - 8),
                                 std::string(body.substr(head))});
        return;
      }
      case 'R':
      case 'S':
      case 'O': return;  // unsubscription, sync, dropout: nothing to keep
      default: {
        auto& count = skipped_[type];
        if (count.first++ == 0) count.second = at;
      }
    }
  }

  std::string_view b_;
  std::string name_;
  Log log_;
  std::map<std::string, RawFormat> raw_formats_;
  std::map<std::string, std::pair<std::vector<Field>, std::size_t>> formats_;
  std::map<uint16_t, std::size_t> topic_of_;
  std::map<char, std::pair<uint64_t, std::size_t>> skipped_;
};

}  // namespace

const Field* Topic::field(std::string_view name) const {
  for (const Field& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

double Topic::value(std::size_t record, const Field& f) const {
  return numeric(f.type, data.data() + record * record_size + f.offset);
}

uint64_t Topic::timestamp(std::size_t record) const {
  return load<uint64_t>(data.data() + record * record_size);
}

std::string InfoEntry::text() const {
  if (type.starts_with("char")) return value;
  std::string base = type.substr(0, type.find('['));
  const std::size_t size = base_size(base);
  if (!size) return fmt::format("({} bytes of {})", value.size(), type);
  std::string out;
  for (std::size_t at = 0; at + size <= value.size(); at += size) {
    if (!out.empty()) out += ", ";
    if (base == "uint64_t") out += fmt::format("{}", load<uint64_t>(value.data() + at));
    else if (base == "int64_t") out += fmt::format("{}", load<int64_t>(value.data() + at));
    else if (base == "float") out += fmt::format("{}", load<float>(value.data() + at));
    else out += fmt::format("{}", numeric(base, value.data() + at));
  }
  return out;
}

const Topic* Log::topic(std::string_view name, uint8_t multi_id) const {
  for (const Topic& t : topics)
    if (t.name == name && t.multi_id == multi_id) return &t;
  return nullptr;
}

const InfoEntry* Log::find_info(std::string_view name) const {
  for (const InfoEntry& e : info)
    if (e.name == name) return &e;
  return nullptr;
}

Log parse(std::string_view bytes, std::string_view name) { return Parser(bytes, name).run(); }

Log read(const std::filesystem::path& file) {
  const std::optional<std::string> bytes = read_text_file(file);
  if (!bytes) throw Error(fmt::format("cannot read the log '{}': it is missing or unreadable", file.string()));
  return parse(*bytes, file.string());
}

}  // namespace gnc::ulog
