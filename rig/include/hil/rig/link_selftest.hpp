#pragma once
// `hil-rig selftest`: the serial adapter checked before a campaign, with a loopback plug (TX wired
// to RX) instead of the board (docs/bring-up.md). Frames of the largest size the rig sends go out
// one at a time and must come back byte for byte: the echo round trip and its histogram, frames
// lost or changed on the way, a burst's throughput against the configured baud, and an FTDI
// adapter's latency_timer. Not real-time code: it runs before a campaign, on an idle link.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "hil/link/make_link.hpp"
#include "hil/rt/latency_histogram.hpp"
#include "hil/rt/stop_signals.hpp"

namespace hil::rig {

// A serial link unless told otherwise.
inline link::LinkOptions serial_link_options() {
  link::LinkOptions o;
  o.kind = link::LinkKind::kSerial;
  return o;
}

struct SelftestOptions {
  link::LinkOptions link = serial_link_options();
  int count = 1000;         // frames sent one at a time
  double timeout_ms = 100;  // each frame's wait for its echo
  int burst = 200;          // frames sent back to back for the throughput
  std::string report_json;  // "" = none
};

struct SelftestResult {
  std::string device;
  int baud = 0;
  int sent = 0, echoed = 0, lost = 0, changed = 0;
  uint64_t foreign = 0;  // frames that were not our echoes (a DUT answering, not a loopback)
  uint64_t decode_errors = 0;
  rt::LatencyHistogram round_trip;
  int frame_bytes = 0;  // one test frame on the wire (COBS, CRC, delimiters)
  int burst_frames = 0, burst_echoed = 0;
  double burst_bits_per_s = 0;          // 10 bits per byte (8N1) of the echoed burst over its time
  bool pty = false;                     // a pseudo-terminal: no UART, so no baud to check
  std::optional<int> latency_timer_ms;  // FTDI (usb-serial) adapters only
  bool interrupted = false;
  bool no_echo = false;  // not one of the first frames came back: no loopback on the line
};

// Runs the check. Throws std::runtime_error when the device cannot be opened.
SelftestResult run_selftest(const SelftestOptions& options, rt::StopSignals& stop);
std::string selftest_to_text(const SelftestResult& r);
nlohmann::json selftest_to_json(const SelftestResult& r);
// 0 every frame echoed unchanged, 1 one lost or changed, 5 no echo at all, 130 interrupted.
int selftest_exit_code(const SelftestResult& r);

}  // namespace hil::rig
