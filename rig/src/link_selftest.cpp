#include "hil/rig/link_selftest.hpp"

#include <poll.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "hil/rt/clock.hpp"
#include "hil/rt/exit_codes.hpp"

namespace hil::rig {
namespace {

// The first frames decide whether anything is looped back at all.
constexpr int kNoEchoAfterFrames = 10;

// A full-size sensor frame whose counts cover every byte value (COBS zeros included), so that a
// changed bit anywhere shows as a bad CRC or a changed frame.
link::SensorFrame test_frame(uint32_t seq, int64_t now_ns) {
  link::SensorFrame f;
  f.seq = seq;
  f.rig_time_ns = now_ns;
  f.channel_count = static_cast<uint8_t>(link::kMaxChannels);
  uint64_t z = seq * 0x9E3779B97F4A7C15ull;
  for (auto& c : f.counts) {
    z += 0x9E3779B97F4A7C15ull;
    uint64_t x = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    c = static_cast<int32_t>(static_cast<uint32_t>(x >> 32));
  }
  return f;
}

// What came back, by sequence number (the selftest is not real-time code: a map is fine).
class EchoCollector final : public link::FrameHandler {
 public:
  void on_frame(const link::Frame& frame, int64_t rx_time_ns) noexcept override {
    const auto* s = std::get_if<link::SensorFrame>(&frame);
    if (s == nullptr) {
      ++foreign;  // a heartbeat or actuator frame: a DUT is talking, not a loopback
      return;
    }
    received.insert_or_assign(s->seq, std::make_pair(*s, rx_time_ns));
  }
  std::map<uint32_t, std::pair<link::SensorFrame, int64_t>> received;
  uint64_t foreign = 0;
};

// Receives until `done()`, the deadline or a stop request; waits in poll(2) up to 1 ms at a time.
template <class Done>
void receive_until(link::OpenLink& l, EchoCollector& echoes, rt::StopSignals& stop,
                   int64_t deadline_ns, Done done) {
  while (true) {
    l.link->receive(echoes);
    if (done() || rt::monotonic_ns() >= deadline_ns || stop.requested()) return;
    pollfd p{l.fd(), POLLIN, 0};
    (void)::poll(&p, l.fd() >= 0 ? 1 : 0, 1);
  }
}

std::optional<int> ftdi_latency_timer_ms(const std::string& device, bool* pty) {
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(device, ec);
  if (ec) return std::nullopt;
  *pty = real.string().starts_with("/dev/pts/");
  std::ifstream in("/sys/bus/usb-serial/devices/" + real.filename().string() + "/latency_timer");
  int ms = 0;
  if (in >> ms) return ms;
  return std::nullopt;
}

void ping_pong(const SelftestOptions& o, link::OpenLink& l, rt::StopSignals& stop,
               SelftestResult& r) {
  EchoCollector echoes;
  const auto timeout_ns = static_cast<int64_t>(o.timeout_ms * 1e6);
  for (int i = 0; i < o.count && !r.interrupted; ++i) {
    const auto seq = static_cast<uint32_t>(i);
    const link::SensorFrame sent = test_frame(seq, rt::monotonic_ns());
    ++r.sent;
    if (l.link->send(sent)) {
      receive_until(l, echoes, stop, sent.rig_time_ns + timeout_ns,
                    [&] { return echoes.received.contains(seq); });
    }
    const auto it = echoes.received.find(seq);
    if (it == echoes.received.end()) {
      ++r.lost;
    } else if (!(it->second.first == sent)) {
      ++r.changed;
    } else {
      ++r.echoed;
      r.round_trip.record(it->second.second - sent.rig_time_ns);
    }
    if (r.echoed + r.changed == 0 && r.sent >= std::min(o.count, kNoEchoAfterFrames)) {
      r.no_echo = true;
      break;
    }
    r.interrupted = stop.requested();
  }
  r.foreign += echoes.foreign;
  const link::LinkStats& st = l.link->stats();
  r.frame_bytes = st.frames_sent > 0 ? static_cast<int>(st.bytes_sent / st.frames_sent) : 0;
}

// Frames back to back: the line's throughput, 10 bits per byte (8N1) of what came back.
void burst(const SelftestOptions& o, link::OpenLink& l, rt::StopSignals& stop, SelftestResult& r) {
  EchoCollector echoes;
  const auto first_seq = static_cast<uint32_t>(o.count);
  const uint64_t bytes_before = l.link->stats().bytes_received;
  const int64_t start_ns = rt::monotonic_ns();
  // Each frame's own timeout, at least 2 s, covers the whole burst at the configured baud.
  const int64_t deadline_ns =
      start_ns + std::max<int64_t>(2'000'000'000, static_cast<int64_t>(o.timeout_ms * 1e6) *
                                                      static_cast<int64_t>(o.burst));
  for (int i = 0; i < o.burst && rt::monotonic_ns() < deadline_ns && !stop.requested(); ++i) {
    const link::SensorFrame f = test_frame(first_seq + static_cast<uint32_t>(i), start_ns);
    while (!l.link->send(f) && rt::monotonic_ns() < deadline_ns && !stop.requested()) {
      // The TX ring is full: take in echoes while the line drains it.
      receive_until(l, echoes, stop, rt::monotonic_ns() + 1'000'000, [] { return false; });
    }
    ++r.burst_frames;
  }
  const auto last_seq = first_seq + static_cast<uint32_t>(r.burst_frames) - 1;
  receive_until(l, echoes, stop, deadline_ns, [&] { return echoes.received.contains(last_seq); });
  for (const auto& [seq, echo] : echoes.received)
    r.burst_echoed += seq >= first_seq && seq <= last_seq ? 1 : 0;
  int64_t end_ns = start_ns;
  for (const auto& [seq, echo] : echoes.received) end_ns = std::max(end_ns, echo.second);
  const double seconds = static_cast<double>(end_ns - start_ns) * 1e-9;
  const auto bytes = static_cast<double>(l.link->stats().bytes_received - bytes_before);
  if (seconds > 0) r.burst_bits_per_s = bytes * 10 / seconds;
  r.foreign += echoes.foreign;
  r.interrupted = r.interrupted || stop.requested();
}

std::string ms(int64_t ns) {
  return fmt::format("{:.3f} ms", static_cast<double>(ns) * 1e-6);
}

}  // namespace

SelftestResult run_selftest(const SelftestOptions& o, rt::StopSignals& stop) {
  if (o.link.kind != link::LinkKind::kSerial) {
    throw std::invalid_argument(
        "selftest --link: serial only (a CAN interface needs a second node to echo: see "
        "docs/bring-up.md)");
  }
  SelftestResult r;
  r.device = o.link.device;
  r.baud = o.link.baud;
  r.latency_timer_ms = ftdi_latency_timer_ms(o.link.device, &r.pty);
  link::OpenLink l = link::make_link(o.link);
  ping_pong(o, l, stop, r);
  if (!r.no_echo && !r.interrupted && o.burst > 0) burst(o, l, stop, r);
  r.decode_errors = l.link->stats().decode.errors();
  return r;
}

int selftest_exit_code(const SelftestResult& r) {
  if (r.interrupted) return rt::kExitInterrupted;
  if (r.no_echo) return rt::kExitPeerMissing;
  const bool clean =
      r.lost == 0 && r.changed == 0 && r.decode_errors == 0 && r.burst_echoed == r.burst_frames;
  return clean ? rt::kExitOk : rt::kExitFailed;
}

std::string selftest_to_text(const SelftestResult& r) {
  std::string s = fmt::format("hil-rig selftest: {} at {} baud\n", r.device, r.baud);
  s += fmt::format(
      "  echo          : {} of {} frames back unchanged (lost {}, changed {}, decode errors {}, "
      "other frames {})\n",
      r.echoed, r.sent, r.lost, r.changed, r.decode_errors, r.foreign);
  if (r.round_trip.count() > 0) {
    s += fmt::format("  round trip    : p50 {}, p99 {}, max {} over {} frames of {} bytes\n",
                     ms(r.round_trip.percentile_ns(0.5)), ms(r.round_trip.percentile_ns(0.99)),
                     ms(r.round_trip.max_ns()), r.round_trip.count(), r.frame_bytes);
  }
  if (r.burst_frames > 0) {
    s += fmt::format("  burst         : {} of {} frames back, {:.0f} kbit/s", r.burst_echoed,
                     r.burst_frames, r.burst_bits_per_s / 1e3);
    s += r.pty ? " (a pty: no UART, no baud to check)\n"
               : fmt::format(" = {:.0f} % of {} baud\n", 100 * r.burst_bits_per_s / r.baud, r.baud);
  }
  if (r.latency_timer_ms) {
    s += fmt::format("  latency_timer : {} ms{}\n", *r.latency_timer_ms,
                     *r.latency_timer_ms > 1
                         ? " - every read may wait this long: set it to 1 (docs/bring-up.md)"
                         : "");
  }
  if (r.foreign > 0)
    s += "  note          : frames that were not echoes came in: a DUT, not a loopback plug?\n";
  const int code = selftest_exit_code(r);
  s += fmt::format("  verdict       : {} (exit {})\n",
                   code == rt::kExitOk            ? "PASS"
                   : code == rt::kExitPeerMissing ? "NO ECHO: is TX wired to RX?"
                   : code == rt::kExitInterrupted ? "INTERRUPTED"
                                                  : "FAIL",
                   code);
  return s;
}

nlohmann::json selftest_to_json(const SelftestResult& r) {
  nlohmann::json j = {{"device", r.device},
                      {"baud", r.baud},
                      {"sent", r.sent},
                      {"echoed", r.echoed},
                      {"lost", r.lost},
                      {"changed", r.changed},
                      {"decode_errors", r.decode_errors},
                      {"other_frames", r.foreign},
                      {"burst_frames", r.burst_frames},
                      {"burst_echoed", r.burst_echoed},
                      {"burst_bits_per_s", r.burst_bits_per_s},
                      {"pty", r.pty},
                      {"exit_code", selftest_exit_code(r)}};
  if (r.round_trip.count() > 0) {
    j["round_trip_ns"] = {{"p50", r.round_trip.percentile_ns(0.5)},
                          {"p99", r.round_trip.percentile_ns(0.99)},
                          {"max", r.round_trip.max_ns()},
                          {"count", r.round_trip.count()}};
  }
  j["latency_timer_ms"] = r.latency_timer_ms ? nlohmann::json(*r.latency_timer_ms) : nullptr;
  return j;
}

}  // namespace hil::rig
