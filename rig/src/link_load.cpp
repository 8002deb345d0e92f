#include "hil/rig/link_load.hpp"

#include <algorithm>
#include <array>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "hil/link/can_bus_load.hpp"
#include "hil/link/frame_codec.hpp"

namespace hil::rig {
namespace {

void log_can_load(const RigOptions& o, std::size_t sensor_channels, std::size_t actuator_channels) {
  link::CanTrafficConfig tc;
  tc.format = o.link.can_fd ? link::CanFormat::kFd : link::CanFormat::kClassic;
  tc.sensor_channels = std::min(sensor_channels, link::kMaxChannels);
  tc.sensor_rate_hz = o.sensor_rate_hz;
  tc.actuator_channels = std::min(actuator_channels, link::kMaxChannels);
  tc.actuator_rate_hz = o.can_dut_rate_hz;
  tc.bitrate = o.can_bitrate;
  tc.data_bitrate = o.can_data_bitrate;
  const auto load = link::estimate_can_bus_load(tc);
  for (const auto& st : load.streams) {
    spdlog::info(
        "CAN {}: {:.0f} msg/s x {} bits{} = {:.1f} % of the bus", st.name, st.messages_per_s,
        st.bits.nominal_bits,
        st.bits.data_bits > 0 ? fmt::format(" + {} data-phase bits", st.bits.data_bits) : "",
        st.bus_time_per_s * 100);
  }
  const std::string data_rate =
      o.link.can_fd
          ? fmt::format(", data {} bit/s", tc.data_bitrate ? tc.data_bitrate : o.can_bitrate)
          : "";
  if (load.load > 0.7) {
    spdlog::warn(
        "CAN bus load {:.1f} % at {} bit/s{} (worst-case stuffing): above 70 %, frames will "
        "queue and drop on a real bus",
        load.load * 100, o.can_bitrate, data_rate);
  } else {
    spdlog::info("CAN bus load {:.1f} % at {} bit/s{} (worst-case stuffing)", load.load * 100,
                 o.can_bitrate, data_rate);
  }
}

// A UART moves baud/10 bytes per second (8N1). A pty has no line rate, so this only matters on a
// real board, but say it either way.
void log_serial_load(const RigOptions& o, std::size_t sensor_channels) {
  link::SensorFrame probe;
  probe.channel_count = static_cast<uint8_t>(std::min(sensor_channels, link::kMaxChannels));
  std::array<uint8_t, link::kMaxEncodedFrameSize> buf{};
  const double bytes_per_s =
      o.sensor_rate_hz * static_cast<double>(link::encode_frame(probe, buf)) + 10.0 * 20.0;
  const double load = bytes_per_s / (o.link.baud / 10.0);
  if (load > 0.7) {
    spdlog::warn("link load {:.0f} % of {} baud for {:.0f} sensor frames/s{}", load * 100,
                 o.link.baud, o.sensor_rate_hz,
                 o.link.kind == link::LinkKind::kPty
                     ? " (a pty has no line rate: harmless here, not on a real UART)"
                     : "");
  } else {
    spdlog::info("link load {:.0f} % of {} baud", load * 100, o.link.baud);
  }
}

}  // namespace

void log_link_load(const RigOptions& o, std::size_t sensor_channels,
                   std::size_t actuator_channels) {
  if (o.link.kind == link::LinkKind::kCan) {
    log_can_load(o, sensor_channels, actuator_channels);
  } else {
    log_serial_load(o, sensor_channels);
  }
}

}  // namespace hil::rig
