#pragma once
// One way to open a DUT link from options, shared by hil-rig and hil-fw: a pty the rig creates, a
// serial device (a USB-UART, or the pty slave a rig hands to its DUT) or a SocketCAN interface.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "hil/link/can_codec.hpp"
#include "hil/link/can_frame_log.hpp"
#include "hil/link/can_link.hpp"
#include "hil/link/dut_link.hpp"
#include "hil/link/framed_link.hpp"

namespace hil::link {

enum class LinkKind : uint8_t { kPty, kSerial, kCan };

// The option value spellings ("pty", "serial", "can"), in LinkKind order.
std::span<const std::string_view> link_kind_names() noexcept;
std::string_view to_string(LinkKind kind) noexcept;

struct LinkOptions {
  LinkKind kind = LinkKind::kPty;
  std::string device;  // kSerial: the tty path
  int baud = 921600;   // 1 kHz sensor frames need ~280 kbaud (docs/protocol.md)
  // kCan (docs/can.md)
  std::string can_iface = "vcan0";
  uint32_t can_id_base = kCanIdBaseDefault;
  bool can_fd = false;
  bool can_bitrate_switch = false;
  std::string can_log;  // candump -l format file of every message sent and received; "" = none
};

// An open link and its concrete transport (exactly one of serial/can is set).
struct OpenLink {
  std::unique_ptr<CanFrameLog> can_log;  // declared first: outlives the link that writes to it
  std::unique_ptr<DutLink> link;
  FramedLink* serial = nullptr;
  CanLink* can = nullptr;
  // The fd to poll for input; a serial device's fd changes when it is reopened after a hang-up.
  int fd() const noexcept;
};

// Throws std::runtime_error naming the device or interface and the errno text.
OpenLink make_link(const LinkOptions& options);

}  // namespace hil::link
