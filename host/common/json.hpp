// JSON for every file gnclab writes and reads (metrics.json, summary.json, plugins --json, the
// report's data): documents are nlohmann::ordered_json values (keys keep their order), parsed
// by nlohmann with a nesting limit and written by one writer with a stated number format.
//
// The rules, the same for every writer and reader (CHANGELOG.md, host/compare/README.md):
// - Numbers: integers as integers; other doubles in their shortest round-trip form
//   (std::to_chars: the fewest digits that read back as the same double), so a file written,
//   read and written again is byte-identical.
// - Values JSON cannot hold are strings: NaN "NaN", +inf "Infinity", -inf "-Infinity" (the
//   spellings Python's float() and JavaScript's Number() read back); an event that did not
//   happen is "never" (run::figure_json).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace gnc::json {

using Json = nlohmann::ordered_json;

// Deeper nesting is refused before parsing: gnclab's own files nest 4 levels.
constexpr int max_depth = 64;

// `value` as JSON under the rule above: a number, or "NaN" / "Infinity" / "-Infinity".
Json number(double value);
// A number, or one of the three names above; nullopt for anything else.
std::optional<double> to_number(const Json& value);

enum class Layout { pretty, compact };
// The document as text. pretty: two-space indent, one member per line, newline at the end.
// compact: no spaces.
std::string dump(const Json& document, Layout layout = Layout::pretty);

// JSON text made safe inside an HTML <script> element: every '<' (only ever inside strings) as
// \u003c, which reads back as the same character, so "</script>" or "<!--" in a name cannot
// end or change the element.
std::string script_safe(std::string_view json_text);

// A JSON string literal, quotes included (invalid UTF-8 replaced by U+FFFD).
std::string quote(std::string_view text);

// Parses a whole document (RFC 8259: no NaN, no leading zeros, no comments). Throws gnc::Error
// "line L, column C: <what is wrong>" for malformed text or nesting deeper than max_depth.
Json parse(std::string_view text);

}  // namespace gnc::json
