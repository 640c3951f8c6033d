#include "plugins/manifest.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <openssl/evp.h>

#include "common/error.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"

namespace gnc::plugins {

namespace fs = std::filesystem;

namespace {

class Sha256 {
 public:
  Sha256() : context_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!context_ || EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr) != 1)
      throw Error("cannot start a SHA-256 digest (OpenSSL)");
  }
  void add(const void* data, std::size_t size) { EVP_DigestUpdate(context_.get(), data, size); }
  void add(std::string_view text) { add(text.data(), text.size()); }
  void add_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot read it: {}", file.string(), std::strerror(errno)));
    std::array<char, 1 << 16> buffer;
    while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0) add(buffer.data(), std::size_t(in.gcount()));
    if (in.bad()) throw Error(fmt::format("{}: read error", file.string()));
  }
  std::string hex() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    EVP_DigestFinal_ex(context_.get(), digest, &size);
    std::string out;
    for (unsigned int i = 0; i < size; ++i) out += fmt::format("{:02x}", digest[i]);
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context_;
};

constexpr const char* layout_names[] = {"state",      "command",     "sensors", "context",   "vehicle",
                                        "param_spec", "param_value", "host",    "descriptor"};

uint32_t* layout_fields(gnc_abi_layout& l, std::size_t i) {
  uint32_t* fields[] = {&l.state,      &l.command,     &l.sensors, &l.context,   &l.vehicle,
                        &l.param_spec, &l.param_value, &l.host,    &l.descriptor};
  return fields[i];
}

const char* kind_id(gnc_kind kind) {
  switch (kind) {
    case GNC_KIND_GUIDANCE: return "guidance";
    case GNC_KIND_ESTIMATOR: return "estimator";
    case GNC_KIND_CONTROLLER: return "controller";
    default: return "unknown";
  }
}

}  // namespace

const ManifestTarget* Manifest::target(std::string_view name) const {
  for (const ManifestTarget& t : targets)
    if (t.target == name) return &t;
  return nullptr;
}

fs::path manifest_path(const fs::path& library) {
  return library.parent_path() / (library.stem().string() + ".manifest.json");
}

std::string to_json(const Manifest& m) {
  json::Json layout = json::Json::object();
  gnc_abi_layout l = m.layout;
  for (std::size_t i = 0; i < std::size(layout_names); ++i) layout[layout_names[i]] = *layout_fields(l, i);
  json::Json plugins = json::Json::array();
  for (const ManifestPlugin& p : m.plugins)
    plugins.push_back({{"id", p.id}, {"kind", kind_id(p.kind)}, {"name", p.name}, {"version", p.version},
                       {"description", p.description}});
  json::Json targets = json::Json::array();
  for (const ManifestTarget& t : m.targets) {
    json::Json target = {{"target", t.target}, {"file", t.file}, {"sha256", t.sha256}};
    if (t.target != "host") {
      target["sources_sha256"] = t.sources_sha256;
      target["compiler"] = t.compiler;
      target["plugin_symbols"] = t.plugin_symbols;
    }
    targets.push_back(std::move(target));
  }
  return json::dump({{"schema_version", manifest_schema_version},
                     {"gnclab_version", m.gnclab_version},
                     {"abi", {{"major", m.abi_major}, {"minor", m.abi_minor}, {"layout", std::move(layout)}}},
                     {"plugins", std::move(plugins)},
                     {"sources_sha256", m.sources_sha256},
                     {"targets", std::move(targets)}});
}

Manifest read_manifest(const fs::path& file) {
  const std::string origin = file.string();
  const std::optional<std::string> content = read_text_file(file);
  if (!content) throw Error(fmt::format("{}: cannot read it", origin));
  json::Json doc;
  try {
    doc = json::parse(*content);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", origin, e.what()));
  }
  auto fail = [&](const std::string& where, const std::string& what) -> Error {
    return Error(fmt::format("{}: {}: {}", origin, where, what));
  };
  auto member = [&](const json::Json& object, const char* key, const std::string& where) -> const json::Json& {
    if (!object.is_object() || !object.contains(key)) throw fail(where + key, "missing");
    return object.at(key);
  };
  auto text = [&](const json::Json& object, const char* key, const std::string& where) {
    const json::Json& v = member(object, key, where);
    if (!v.is_string()) throw fail(where + key, "expected a string");
    return v.get<std::string>();
  };
  auto count = [&](const json::Json& object, const char* key, const std::string& where) {
    const json::Json& v = member(object, key, where);
    if (!v.is_number_unsigned() || v.get<uint64_t>() > UINT32_MAX) throw fail(where + key, "expected an unsigned integer");
    return v.get<uint32_t>();
  };
  if (!doc.is_object()) throw fail("(document)", "expected an object");
  if (const uint32_t version = count(doc, "schema_version", ""); version != manifest_schema_version)
    throw fail("schema_version", fmt::format("{} is not {}, the one this gnclab reads; run `gnclab plugins index` "
                                             "to write it anew", version, manifest_schema_version));
  Manifest m;
  m.gnclab_version = text(doc, "gnclab_version", "");
  const json::Json& abi = member(doc, "abi", "");
  m.abi_major = count(abi, "major", "abi.");
  m.abi_minor = count(abi, "minor", "abi.");
  const json::Json& layout = member(abi, "layout", "abi.");
  for (std::size_t i = 0; i < std::size(layout_names); ++i)
    *layout_fields(m.layout, i) = count(layout, layout_names[i], "abi.layout.");
  const json::Json& plugins = member(doc, "plugins", "");
  if (!plugins.is_array()) throw fail("plugins", "expected an array");
  for (std::size_t i = 0; i < plugins.size(); ++i) {
    const std::string where = fmt::format("plugins[{}].", i);
    ManifestPlugin p{text(plugins[i], "id", where), 0, text(plugins[i], "name", where),
                     text(plugins[i], "version", where), text(plugins[i], "description", where)};
    const std::string kind = text(plugins[i], "kind", where);
    for (gnc_kind k : {GNC_KIND_GUIDANCE, GNC_KIND_ESTIMATOR, GNC_KIND_CONTROLLER})
      if (kind == kind_id(k)) p.kind = k;
    if (!p.kind) throw fail(where + "kind", fmt::format("'{}' is not guidance, estimator or controller", kind));
    m.plugins.push_back(std::move(p));
  }
  m.sources_sha256 = text(doc, "sources_sha256", "");
  const json::Json& targets = member(doc, "targets", "");
  if (!targets.is_array()) throw fail("targets", "expected an array");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string where = fmt::format("targets[{}].", i);
    ManifestTarget t{text(targets[i], "target", where), text(targets[i], "file", where),
                     text(targets[i], "sha256", where), "", "", 0};
    if (t.target != "host") {
      t.sources_sha256 = text(targets[i], "sources_sha256", where);
      t.compiler = text(targets[i], "compiler", where);
      // (Optional: archives recorded before plugin symbols existed have none.)
      if (targets[i].contains("plugin_symbols")) t.plugin_symbols = count(targets[i], "plugin_symbols", where);
      if (t.plugin_symbols != 0 && t.plugin_symbols != m.plugins.size())
        throw fail(where + "plugin_symbols", fmt::format("{} is neither 0 nor the number of plugins ({})",
                                                          t.plugin_symbols, m.plugins.size()));
    }
    m.targets.push_back(std::move(t));
  }
  return m;
}

std::string file_sha256(const fs::path& file) {
  Sha256 h;
  h.add_file(file);
  return h.hex();
}

std::string sources_sha256(const std::vector<fs::path>& sources, const std::string& flags) {
  Sha256 h;
  for (const fs::path& source : sources) {
    h.add(source.filename().string());
    h.add("\0", 1);
    h.add_file(source);
  }
  h.add(flags);
  return h.hex();
}

}  // namespace gnc::plugins
