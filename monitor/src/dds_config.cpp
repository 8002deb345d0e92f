#include "hil/monitor/dds_config.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace hil::monitor {

void use_dds_config(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw std::runtime_error("DDS config file: empty file name");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    throw std::runtime_error("DDS config file '" + path + "' does not exist");
  }
  if (!fs::is_regular_file(status)) {
    throw std::runtime_error("DDS config file '" + path + "' is not a regular file");
  }
  // CYCLONEDDS_URI is a comma-separated list of files / inline XML.
  if (path.find(',') != std::string::npos) {
    throw std::runtime_error("DDS config file '" + path +
                             "': a ',' in the path cannot be expressed in CYCLONEDDS_URI");
  }
  const fs::path absolute = fs::absolute(path).lexically_normal();
  const std::string uri = "file://" + absolute.string();
  if (setenv("CYCLONEDDS_URI", uri.c_str(), 1) != 0) {
    throw std::system_error(errno, std::generic_category(), "setenv CYCLONEDDS_URI");
  }
}

}  // namespace hil::monitor
