#include "hil/rig/can_report.hpp"

#include <fmt/format.h>

namespace hil::rig {

nlohmann::json can_report_json(const RigOptions& o, const link::CanStats& c,
                               const link::CanFrameLog* log) {
  return {{"iface", o.link.can_iface},
          {"id_base", o.link.can_id_base},
          {"fd", o.link.can_fd},
          {"bitrate", o.can_bitrate},
          {"messages_sent", c.messages_sent},
          {"messages_received", c.messages_received},
          {"enobufs", c.enobufs},
          {"tx_retries", c.tx_retries},
          {"tx_queue_full", c.tx_queue_full},
          {"kernel_rx_drops", c.kernel_rx_drops},
          {"timestamp_fallbacks", c.timestamp_fallbacks},
          {"implausible_seq", c.implausible_seq},
          {"error_frames", c.error_frames},
          {"bus_off", c.bus_off},
          {"error_passive", c.error_passive},
          {"error_warning", c.error_warning},
          {"back_to_error_active", c.back_to_error_active},
          {"arbitration_lost", c.arbitration_lost},
          {"controller_problems", c.controller_problems},
          {"rx_overflow", c.rx_overflow},
          {"tx_overflow", c.tx_overflow},
          {"protocol_violations", c.protocol_violations},
          {"ack_errors", c.ack_errors},
          {"transceiver_errors", c.transceiver_errors},
          {"tx_timeouts", c.tx_timeouts},
          {"bus_errors", c.bus_errors},
          {"restarts", c.restarts},
          {"netdown", c.netdown},
          {"rebinds", c.rebinds},
          {"log_drops", c.log_drops},
          {"log_written", log != nullptr ? log->written() : 0},
          {"log_queue_drops", log != nullptr ? log->drops() : 0},
          {"decode",
           {{"messages_in", c.decode.messages_in},
            {"frames_ok", c.decode.frames_ok},
            {"unknown_id", c.decode.unknown_id},
            {"length_errors", c.decode.length_errors},
            {"version_errors", c.decode.version_errors},
            {"value_errors", c.decode.value_errors},
            {"incomplete", c.decode.incomplete}}}};
}

std::string can_report_text(const nlohmann::json& c) {
  const auto u = [&](const char* key) { return c.at(key).get<uint64_t>(); };
  const auto d = [&](const char* key) { return c.at("decode").at(key).get<uint64_t>(); };
  return fmt::format(
      "CAN {}: {} messages sent, {} received, {} error frames (bus-off {}, error-passive {}, "
      "arbitration lost {}, ACK {}), unknown IDs {}, length {}, value {}, implausible seq {}, "
      "incomplete {}, ENOBUFS {}\n",
      c.at("iface").get<std::string>(), u("messages_sent"), u("messages_received"),
      u("error_frames"), u("bus_off"), u("error_passive"), u("arbitration_lost"), u("ack_errors"),
      d("unknown_id"), d("length_errors"), d("value_errors"), u("implausible_seq"), d("incomplete"),
      u("enobufs"));
}

}  // namespace hil::rig
