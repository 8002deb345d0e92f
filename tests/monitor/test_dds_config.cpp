#include "hil/monitor/dds_config.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hil/monitor/telemetry_publisher.hpp"

namespace hil::monitor {
namespace {

std::string uri() {
  const char* v = std::getenv("CYCLONEDDS_URI");
  return v ? v : "";
}

std::string error_of(const std::string& path) {
  try {
    use_dds_config(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DdsConfig, MissingFileThrowsNamingIt) {
  setenv("CYCLONEDDS_URI", "unchanged", 1);
  const std::string path = "/nonexistent/dir/missing-dds.xml";
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_EQ(uri(), "unchanged");
}

TEST(DdsConfig, DirectoryIsRejected) {
  const std::string msg = error_of("/tmp");
  EXPECT_NE(msg.find("'/tmp' is not a regular file"), std::string::npos) << msg;
}

TEST(DdsConfig, EmptyNameIsRejected) {
  EXPECT_NE(error_of(""), "");
}

TEST(DdsConfig, SetsFileUriWithAbsolutePath) {
  use_dds_config(HIL_DDS_LOOPBACK_CONFIG);
  EXPECT_EQ(uri(), std::string("file://") + HIL_DDS_LOOPBACK_CONFIG);
}

TEST(DdsConfig, RelativePathBecomesAbsolute) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hil-dds-config-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "c.xml") << "<CycloneDDS/>\n";
  const std::filesystem::path old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  use_dds_config("./c.xml");
  std::filesystem::current_path(old);
  EXPECT_EQ(uri(), "file://" + (dir / "c.xml").string());
  std::filesystem::remove_all(dir);
}

TEST(DdsConfig, PublisherHelperIsTheSame) {
  const std::string path = "/nonexistent/other.xml";
  try {
    TelemetryPublisher::use_dds_config(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::monitor
