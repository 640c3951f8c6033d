// gnclab log export --mat: the .mat file read back with libmatio holds every topic of the log as
// a struct, every field a column of its own type with every record's value.
#include <cstring>
#include <doctest/doctest.h>
#include <matio.h>
#include <string>

#include "common/text_file.hpp"
#include "log/mat_export.hpp"
#include "log/ulog_reader.hpp"
#include "run/simulation.hpp"
#include "run/ulog_recorder.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using gnc::test::scratch_file;

namespace {

gnc::ulog::Log flown_log(const std::string& relative, const std::string& name) {
  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  const gnc::scenario::Scenario sc =
      gnc::scenario::load_scenario(fs::path(GNCLAB_SOURCE_DIR) / "scenarios" / relative, registry);
  const fs::path file = scratch_file(name);
  {
    gnc::run::UlogRecorder ulog(file, 1);
    gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog});
  }
  return gnc::ulog::read(file);
}

matio_classes class_of(const std::string& type) {
  if (type == "double") return MAT_C_DOUBLE;
  if (type == "float") return MAT_C_SINGLE;
  if (type == "uint8_t") return MAT_C_UINT8;
  if (type == "uint16_t") return MAT_C_UINT16;
  if (type == "uint32_t") return MAT_C_UINT32;
  if (type == "uint64_t") return MAT_C_UINT64;
  return MAT_C_EMPTY;
}

}  // namespace

TEST_CASE("the .mat export holds each topic as a struct of typed columns, every value as logged") {
  const gnc::ulog::Log log = flown_log("fidelity/stage4.toml", "mat.ulg");
  const fs::path file = scratch_file("log.mat");
  gnc::ulog::export_mat(log, file);
  mat_t* mat = Mat_Open(file.c_str(), MAT_ACC_RDONLY);
  REQUIRE(mat);
  std::size_t values = 0;
  for (const gnc::ulog::Topic& t : log.topics) {
    CAPTURE(t.name);
    matvar_t* topic = Mat_VarRead(mat, t.name.c_str());
    REQUIRE(topic);
    CHECK(topic->class_type == MAT_C_STRUCT);
    CHECK(Mat_VarGetNumberOfFields(topic) == t.fields.size());  // no strings in gnclab's topics
    for (const gnc::ulog::Field& f : t.fields) {
      CAPTURE(f.name);
      matvar_t* column = Mat_VarGetStructFieldByName(topic, f.name.c_str(), 0);
      REQUIRE(column);
      CHECK(column->class_type == class_of(f.type));
      REQUIRE(column->rank == 2);
      REQUIRE(column->dims[0] == t.count());
      REQUIRE(column->dims[1] == 1);
      const std::size_t size = std::size_t(Mat_SizeOfClass(column->class_type));
      for (std::size_t k = 0; k < t.count(); ++k, ++values)  // the very bytes of each record's field
        REQUIRE(std::memcmp(static_cast<const char*>(column->data) + k * size,
                            t.data.data() + k * t.record_size + f.offset, size) == 0);
    }
    Mat_VarFree(topic);
  }
  Mat_Close(mat);
  CHECK(values > 100000);  // 30 s of stage 4: tens of thousands of records
  // No date in the header: the same log, the same file.
  const std::string first = *gnc::read_text_file(file);
  gnc::ulog::export_mat(log, file);
  CHECK(*gnc::read_text_file(file) == first);
}
