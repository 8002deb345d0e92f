#include "hil/link/make_link.hpp"

#include <array>
#include <stdexcept>

#include "hil/link/serial_port.hpp"

namespace hil::link {
namespace {
constexpr std::array<std::string_view, 3> kKindNames = {"pty", "serial", "can"};
}  // namespace

std::span<const std::string_view> link_kind_names() noexcept {
  return kKindNames;
}

std::string_view to_string(LinkKind kind) noexcept {
  return kKindNames[static_cast<std::size_t>(kind)];
}

int OpenLink::fd() const noexcept {
  if (can != nullptr) return can->fd();
  return serial != nullptr ? serial->port().fd() : -1;
}

OpenLink make_link(const LinkOptions& o) {
  OpenLink out;
  switch (o.kind) {
    case LinkKind::kCan: {
      if (!o.can_log.empty()) out.can_log = std::make_unique<CanFrameLog>(o.can_log, o.can_iface);
      CanLinkConfig cc;
      cc.iface = o.can_iface;
      cc.id_base = o.can_id_base;
      cc.fd = o.can_fd;
      cc.bitrate_switch = o.can_fd && o.can_bitrate_switch;
      cc.log = out.can_log.get();
      auto c = std::make_unique<CanLink>(cc);
      out.can = c.get();
      out.link = std::move(c);
      break;
    }
    case LinkKind::kPty:
    case LinkKind::kSerial: {
      if (o.kind == LinkKind::kSerial && o.device.empty()) {
        throw std::runtime_error("--link serial needs --device PATH");
      }
      auto f = std::make_unique<FramedLink>(o.kind == LinkKind::kPty
                                                ? SerialPort::create_pty_master(o.baud)
                                                : SerialPort::open_device(o.device, o.baud));
      out.serial = f.get();
      out.link = std::move(f);
      break;
    }
  }
  return out;
}

}  // namespace hil::link
