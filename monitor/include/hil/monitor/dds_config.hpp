#pragma once
// Selecting the Cyclone DDS configuration file.
//
// Cyclone DDS reads its configuration from the CYCLONEDDS_URI environment variable when a process
// creates its first DDS entity. Nothing in hil_monitor sets it implicitly: either the caller
// exports CYCLONEDDS_URI (e.g. file:///abs/path/config/dds-loopback.xml) or the program calls
// use_dds_config() (hil-monitor: --dds-config FILE) before creating a publisher or subscriber.

#include <string>

namespace hil::monitor {

// Sets CYCLONEDDS_URI=file://<absolute path of path>, replacing any previous value. Call it before
// the process creates its first DDS participant: Cyclone ignores later changes while any DDS entity
// of the process exists. Throws std::runtime_error naming the file if it is not an existing
// regular file. Not thread-safe (setenv).
void use_dds_config(const std::string& path);

}  // namespace hil::monitor
