#pragma once
// How much of a CAN bus the protocol's traffic needs: frame bit lengths with worst-case bit
// stuffing, times the configured frame rates, over the bitrate. Setup code (prints a warning).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/link/can_codec.hpp"

namespace hil::link {

// Bits of one standard-ID (11-bit) data frame on the bus, worst-case stuffing, including the
// 3-bit intermission. CAN FD: `nominal_bits` run at the arbitration bitrate, `data_bits` at the
// data bitrate (with bit-rate switching; without it both phases run at the arbitration rate).
struct CanFrameBits {
  uint32_t nominal_bits = 0;
  uint32_t data_bits = 0;
};
CanFrameBits can_frame_bits_worst_case(std::size_t payload_len, bool fd) noexcept;

struct CanTrafficConfig {
  CanFormat format = CanFormat::kClassic;
  std::size_t sensor_channels = 2;
  double sensor_rate_hz = 1000.0;
  std::size_t actuator_channels = 1;
  double actuator_rate_hz = 200.0;  // the DUT's control rate (reference firmware: 200 Hz)
  double heartbeat_rate_hz = 10.0;  // each side
  uint32_t bitrate = 500000;        // arbitration (nominal) bitrate, bit/s
  uint32_t data_bitrate = 0;        // CAN FD data phase, bit/s (0 = same as bitrate, no BRS)
};

struct CanStreamLoad {
  std::string name;
  double messages_per_s = 0;
  CanFrameBits bits{};
  double bus_time_per_s = 0;  // fraction of the bus this stream occupies
};

struct CanBusLoad {
  std::vector<CanStreamLoad> streams;
  double load = 0;  // total fraction of bus time, 0..(>1 = does not fit)
};

CanBusLoad estimate_can_bus_load(const CanTrafficConfig& cfg);

}  // namespace hil::link
