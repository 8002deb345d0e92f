#pragma once
// The link options on a command line, spelled the same in hil-rig and hil-fw:
//   --link pty|serial|can  --device PATH  --baud N  --can-iface NAME  --can-id-base N  --can-fd
// Header-only (CLI11 is header-only too), so that the codec and transports do not depend on it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "hil/link/can_codec.hpp"
#include "hil/link/make_link.hpp"
#include "hil/link/serial_port.hpp"

namespace hil::link {

// `kinds` are the link kinds this program accepts (hil-fw cannot create a pty).
inline void add_link_options(CLI::App& app, LinkOptions& o, const std::vector<LinkKind>& kinds) {
  std::vector<std::string> names;
  for (const LinkKind k : kinds) names.emplace_back(to_string(k));
  std::string choices;
  for (const auto& n : names) choices += (choices.empty() ? "" : ", ") + n;
  app.add_option_function<std::string>(
         "--link",
         [&o](const std::string& name) {
           for (std::size_t i = 0; i < link_kind_names().size(); ++i) {
             if (link_kind_names()[i] == name) o.kind = static_cast<LinkKind>(i);
           }
         },
         "DUT link: " + choices + " [default: " + std::string(to_string(o.kind)) + "]")
      ->check(CLI::IsMember(names));
  app.add_option("--device", o.device, "--link serial: the tty (a USB-UART, or a pty slave)");
  app.add_option("--baud", o.baud, "--link serial/pty: baud rate")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            int baud = 0;
            if (CLI::detail::lexical_cast(text, baud) && SerialPort::is_supported_baud(baud)) {
              return "";
            }
            return "'" + text + "' is not a supported rate; allowed " +
                   SerialPort::supported_baud_rates_text();
          },
          "RATE"))
      ->capture_default_str();
  if (std::find(kinds.begin(), kinds.end(), LinkKind::kCan) == kinds.end()) return;
  app.add_option("--can-iface", o.can_iface, "--link can: SocketCAN interface")
      ->capture_default_str();
  static constexpr uint32_t kMaxBase = kCanSffMaxId + 1 - kCanIdBlockSize;
  app.add_option(
         "--can-id-base", o.can_id_base,
         fmt::format("--link can: first of the {} standard IDs (a multiple of {}, 0..{:#x})",
                     kCanIdBlockSize, kCanIdBlockSize, kMaxBase))
      ->check(
          [](const std::string& text) -> std::string {
            uint32_t base = 0;
            if (CLI::detail::lexical_cast(text, base) && valid_can_id_base(base)) return "";
            return fmt::format(
                "'{}' is not a CAN ID block base; allowed a multiple of {} in 0..{:#x}", text,
                kCanIdBlockSize, kMaxBase);
          },
          "BASE")
      ->capture_default_str();
  app.add_flag("--can-fd", o.can_fd, "--link can: send CAN FD frames (interface MTU 72)");
  app.add_option("--can-log", o.can_log,
                 "--link can: write every CAN message sent and received to this file "
                 "(candump -l format)");
}

}  // namespace hil::link
