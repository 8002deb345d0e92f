#include "hil/link/can_bus_load.hpp"

#include <array>

#include "hil/link/frame_codec.hpp"

namespace hil::link {
namespace {

// Worst case: one stuff bit after every 4 bits of the stuffed region (a stuff bit itself starts
// the next run of 5), i.e. floor((bits - 1) / 4) extra bits.
uint32_t worst_case_stuff_bits(uint32_t stuffed_region_bits) noexcept {
  return stuffed_region_bits == 0 ? 0 : (stuffed_region_bits - 1) / 4;
}

}  // namespace

CanFrameBits can_frame_bits_worst_case(std::size_t payload_len, bool fd) noexcept {
  const auto data = static_cast<uint32_t>(8 * payload_len);
  // Trailer after the CRC: delimiter 1, ACK slot 1, ACK delimiter 1, EOF 7, intermission 3.
  constexpr uint32_t kTrailer = 13;
  if (!fd) {
    // SOF 1, ID 11, RTR 1, IDE 1, r0 1, DLC 4, data, CRC 15: all subject to stuffing.
    const uint32_t region = 34 + data;
    return CanFrameBits{region + worst_case_stuff_bits(region) + kTrailer, 0};
  }
  // Arbitration phase: SOF 1, ID 11, RRS 1, IDE 1, FDF 1, res 1, BRS 1 (dynamic stuffing).
  constexpr uint32_t kArbitration = 17;
  // Data phase: ESI 1, DLC 4, data (dynamic stuffing), then the stuff count (4) and the CRC
  // (17 up to 16 bytes, 21 above) with a fixed stuff bit before every 4 bits, plus one.
  const uint32_t dynamic = 5 + data;
  const uint32_t crc = payload_len <= 16 ? 17 : 21;
  const uint32_t fixed_region = 4 + crc;
  const uint32_t fixed_stuff = (fixed_region + 3) / 4 + 1;
  // Dynamic stuffing spans the arbitration and data phases; charge it to the data phase except
  // the arbitration part's own share.
  const uint32_t arb_stuff = worst_case_stuff_bits(kArbitration);
  const uint32_t data_stuff = worst_case_stuff_bits(kArbitration + dynamic) - arb_stuff;
  return CanFrameBits{kArbitration + arb_stuff + kTrailer,
                      dynamic + data_stuff + fixed_region + fixed_stuff};
}

CanBusLoad estimate_can_bus_load(const CanTrafficConfig& cfg) {
  const bool fd = cfg.format == CanFormat::kFd;
  const double nominal = cfg.bitrate;
  const double data_rate = cfg.data_bitrate == 0 ? nominal : cfg.data_bitrate;
  // Payload lengths per message (classic: 8 bytes; FD: padded serial payload, "CAN mapping").
  const std::size_t sensor_len =
      fd ? can_fd_padded_len(kSensorPayloadFixedSize + 4 * cfg.sensor_channels) : 8;
  const std::size_t actuator_len =
      fd ? can_fd_padded_len(kActuatorPayloadFixedSize + 2 * cfg.actuator_channels) : 8;
  const std::size_t heartbeat_len = fd ? can_fd_padded_len(kHeartbeatPayloadSize) : 8;
  const double sensor_msgs = fd ? 1.0 : static_cast<double>(cfg.sensor_channels);
  const double actuator_msgs = fd ? 1.0 : static_cast<double>(cfg.actuator_channels);
  const double heartbeat_msgs = fd ? 1.0 : 2.0;  // classic: extension + main message

  CanBusLoad out;
  const auto add = [&](const char* name, double per_s, std::size_t len) {
    CanStreamLoad s;
    s.name = name;
    s.messages_per_s = per_s;
    s.bits = can_frame_bits_worst_case(len, fd);
    s.bus_time_per_s = per_s * (s.bits.nominal_bits / nominal + s.bits.data_bits / data_rate);
    out.load += s.bus_time_per_s;
    out.streams.push_back(s);
  };
  add("sensor (rig -> DUT)", cfg.sensor_rate_hz * sensor_msgs, sensor_len);
  add("actuator (DUT -> rig)", cfg.actuator_rate_hz * actuator_msgs, actuator_len);
  add("heartbeat rig", cfg.heartbeat_rate_hz * heartbeat_msgs, heartbeat_len);
  add("heartbeat DUT", cfg.heartbeat_rate_hz * heartbeat_msgs, heartbeat_len);
  return out;
}

}  // namespace hil::link
