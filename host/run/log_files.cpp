#include "run/log_files.hpp"

namespace gnc::run {

RunLogFiles::RunLogFiles(const scenario::Scenario& sc, const std::filesystem::path& folder, bool enabled,
                         const std::string& variant) {
  const bool ulog = enabled && sc.output.log_format == scenario::LogFormat::ulog;
  const bool csv = enabled && sc.output.log_format == scenario::LogFormat::csv;
  std::error_code ec;
  if (!csv) std::filesystem::remove(folder / "log.csv", ec);
  if (!ulog) std::filesystem::remove(folder / "log.ulg", ec);
  std::filesystem::remove(folder / "log.ulg.partial", ec);
  if (csv) csv_ = std::make_unique<CsvLog>(folder / "log.csv");
  if (ulog) ulog_ = std::make_unique<UlogRecorder>(folder / "log.ulg", sc.output.log_decimation, variant);
}

}  // namespace gnc::run
