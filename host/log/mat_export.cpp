#include "log/mat_export.hpp"

#include <cstring>
#include <fmt/format.h>
#include <matio.h>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace gnc::ulog {

namespace {

struct MatType {
  matio_classes class_type;
  matio_types data_type;
  std::size_t size;
};

// A ULog base type's MATLAB class; char fields (strings) are left out.
bool mat_type(const std::string& type, MatType& out) {
  static const std::pair<const char*, MatType> types[] = {
      {"double", {MAT_C_DOUBLE, MAT_T_DOUBLE, 8}}, {"float", {MAT_C_SINGLE, MAT_T_SINGLE, 4}},
      {"int8_t", {MAT_C_INT8, MAT_T_INT8, 1}},     {"uint8_t", {MAT_C_UINT8, MAT_T_UINT8, 1}},
      {"bool", {MAT_C_UINT8, MAT_T_UINT8, 1}},     {"int16_t", {MAT_C_INT16, MAT_T_INT16, 2}},
      {"uint16_t", {MAT_C_UINT16, MAT_T_UINT16, 2}}, {"int32_t", {MAT_C_INT32, MAT_T_INT32, 4}},
      {"uint32_t", {MAT_C_UINT32, MAT_T_UINT32, 4}}, {"int64_t", {MAT_C_INT64, MAT_T_INT64, 8}},
      {"uint64_t", {MAT_C_UINT64, MAT_T_UINT64, 8}}};
  for (const auto& [name, t] : types)
    if (type == name) {
      out = t;
      return true;
    }
  return false;
}

struct MatFile {
  mat_t* mat;
  ~MatFile() { Mat_Close(mat); }
};
struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

}  // namespace

void export_mat(const Log& log, const std::filesystem::path& file) {
  // 116 bytes of header text at most; no date, so the same log gives the same file.
  MatFile out{Mat_CreateVer(file.c_str(), "MATLAB 5.0 MAT-file, written by gnclab log export", MAT_FT_MAT5)};
  if (!out.mat) throw Error(fmt::format("cannot write '{}'; check the folder", file.string()));
  for (const Topic& t : log.topics) {
    std::vector<const Field*> fields;
    std::vector<MatType> types;
    for (const Field& f : t.fields) {
      MatType type;
      if (!mat_type(f.type, type)) continue;
      fields.push_back(&f);
      types.push_back(type);
    }
    std::vector<const char*> names;
    for (const Field* f : fields) names.push_back(f->name.c_str());
    const std::string name = t.multi_id ? fmt::format("{}_{}", t.name, t.multi_id) : t.name;
    std::size_t one[2] = {1, 1};
    std::unique_ptr<matvar_t, VarDeleter> topic(
        Mat_VarCreateStruct(name.c_str(), 2, one, names.data(), unsigned(names.size())));
    if (!topic) throw Error(fmt::format("'{}': cannot make the struct '{}'", file.string(), name));
    const std::size_t n = t.count();
    std::vector<char> column;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      column.resize(n * types[i].size);
      for (std::size_t k = 0; k < n; ++k)  // the records' field, gathered into one column
        std::memcpy(column.data() + k * types[i].size, t.data.data() + k * t.record_size + fields[i]->offset,
                    types[i].size);
      std::size_t dims[2] = {n, 1};
      matvar_t* values = Mat_VarCreate(nullptr, types[i].class_type, types[i].data_type, 2, dims, column.data(), 0);
      if (!values) throw Error(fmt::format("'{}': cannot make the field '{}.{}'", file.string(), name, names[i]));
      Mat_VarSetStructFieldByName(topic.get(), names[i], 0, values);  // the struct owns it now
    }
    if (Mat_VarWrite(out.mat, topic.get(), MAT_COMPRESSION_NONE) != 0)
      throw Error(fmt::format("writing '{}' failed (the struct '{}')", file.string(), name));
  }
}

}  // namespace gnc::ulog
