#include "hil/link/can_link.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hil/link/can_frame_log.hpp"
#include "hil/link/frame_visit.hpp"

namespace hil::link {
namespace {

int64_t clock_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::runtime_error can_error(const std::string& iface, const std::string& what, int err) {
  return std::runtime_error("CAN interface '" + iface + "': " + what + ": " + std::strerror(err));
}

bool fill_ifreq(ifreq& ifr, const std::string& iface) noexcept {
  std::memset(&ifr, 0, sizeof ifr);
  if (iface.empty() || iface.size() >= sizeof ifr.ifr_name) return false;
  std::memcpy(ifr.ifr_name, iface.data(), iface.size());
  return true;
}

bool link_gone(int err) noexcept {
  return err == ENETDOWN || err == ENODEV || err == ENXIO;
}

}  // namespace

CanLink::CanLink(const CanLinkConfig& config)
    : config_(config),
      mapping_{config.id_base, config.fd ? CanFormat::kFd : CanFormat::kClassic},
      decoder_(config.id_base) {
  if (!valid_can_id_base(config.id_base)) {
    throw std::runtime_error(
        "--can-id-base " + std::to_string(config.id_base) +
        ": must be a multiple of 32 in 0x000..0x7E0 (32 standard IDs from it)");
  }
  ifreq ifr{};
  if (!fill_ifreq(ifr, config.iface)) {
    throw std::runtime_error("CAN interface name '" + config.iface + "': empty or longer than " +
                             std::to_string(IFNAMSIZ - 1) + " characters");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    throw can_error(config.iface,
                    "cannot open a CAN_RAW socket (no SocketCAN in this kernel? modprobe can-raw)",
                    errno);
  }
  try {
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0)
      throw can_error(config.iface, "no such interface", errno);
    ifindex_ = ifr.ifr_ifindex;
    if (::ioctl(fd_, SIOCGIFMTU, &ifr) < 0)
      throw can_error(config.iface, "cannot read the MTU", errno);
    if (config.fd && ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      throw std::runtime_error(
          "CAN interface '" + config.iface + "': --can-fd needs a CAN FD interface (MTU " +
          std::to_string(CANFD_MTU) + "), it has MTU " + std::to_string(ifr.ifr_mtu) +
          " (vcan: ip link set " + config.iface + " mtu 72; hardware: ... type can fd on)");
    }
    const int on = 1;
    // Always accept FD frames so the decoder sees whatever a peer sends; what we send is set above.
    if (ifr.ifr_mtu == static_cast<int>(CANFD_MTU) &&
        ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
      throw can_error(config.iface, "CAN_RAW_FD_FRAMES", errno);
    }
    can_filter filter{};
    filter.can_id = config.id_base;
    filter.can_mask = (CAN_SFF_MASK & ~(kCanIdBlockSize - 1)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) < 0) {
      throw can_error(config.iface, "CAN_RAW_FILTER", errno);
    }
    const can_err_mask_t err_mask = CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
      throw can_error(config.iface, "CAN_RAW_ERR_FILTER", errno);
    }
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) {
      throw can_error(config.iface, "SO_TIMESTAMPNS", errno);
    }
    if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0) {
      throw can_error(config.iface, "SO_RXQ_OVFL", errno);
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex_;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
      throw can_error(config.iface, "bind", errno);
    }
    if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 &&
        (ifr.ifr_flags & (IFF_UP | IFF_RUNNING)) != (IFF_UP | IFF_RUNNING)) {
      state_ = LinkState::kDown;  // not up yet: recovery checks bring it up
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

CanLink::~CanLink() {
  if (fd_ >= 0) ::close(fd_);
}

void CanLink::log(const CanMessage& m, uint32_t raw_id, int64_t realtime_ns, bool tx) noexcept {
  if (config_.log == nullptr) return;
  CanLogRecord r;
  r.realtime_ns = realtime_ns;
  r.can_id = raw_id;
  r.len = m.len;
  r.fd = m.fd;
  r.fd_flags = (m.fd && config_.bitrate_switch && tx) ? CANFD_BRS : 0;
  r.tx = tx;
  r.data = m.data;
  if (!config_.log->push(r)) ++can_stats_.log_drops;
}

void CanLink::drop_tx_queue() noexcept {
  for (; tx_tail_ != tx_head_; ++tx_tail_) {
    if (tx_[tx_tail_ % kTxRingMessages].frame_end) ++stats_.tx_dropped;
  }
  head_refused_ = false;
}

void CanLink::go_down() noexcept {
  if (state_ == LinkState::kDown) return;
  state_ = LinkState::kDown;
  ++stats_.hangups;
  drop_tx_queue();
}

void CanLink::go_up() noexcept {
  if (state_ == LinkState::kUp) return;
  state_ = LinkState::kUp;
  ++stats_.reconnects;
}

void CanLink::flush() noexcept {
  while (state_ == LinkState::kUp && tx_tail_ != tx_head_) {
    TxEntry& e = tx_[tx_tail_ % kTxRingMessages];
    canfd_frame f{};
    f.can_id = e.message.id;
    f.len = e.message.len;
    f.flags = (e.message.fd && config_.bitrate_switch) ? CANFD_BRS : 0;
    std::memcpy(f.data, e.message.data.data(), e.message.len);
    const std::size_t size = e.message.fd ? CANFD_MTU : CAN_MTU;
    if (head_refused_) ++can_stats_.tx_retries;
    ++stats_.write_calls;
    const ssize_t n = ::write(fd_, &f, size);
    if (n == static_cast<ssize_t>(size)) {
      ++can_stats_.messages_sent;
      stats_.bytes_sent += e.message.len;
      if (e.frame_end) ++stats_.frames_sent;
      log(e.message, e.message.id, clock_ns(CLOCK_REALTIME), true);
      ++tx_tail_;
      head_refused_ = false;
      continue;
    }
    const int err = n < 0 ? errno : EIO;
    if (err == ENOBUFS || err == EAGAIN) {
      ++can_stats_.enobufs;
      head_refused_ = true;
      return;  // stays queued; retried by the next call, never waited for
    }
    if (link_gone(err)) {
      ++can_stats_.netdown;
      go_down();
      return;
    }
    // Anything else (EINVAL, EMSGSIZE): this message cannot be sent; drop its frame's rest.
    ++stats_.io_errors;
    ++stats_.tx_dropped;
    while (tx_tail_ != tx_head_ && !tx_[tx_tail_ % kTxRingMessages].frame_end) ++tx_tail_;
    if (tx_tail_ != tx_head_) ++tx_tail_;
    head_refused_ = false;
  }
}

bool CanLink::send(const Frame& f) noexcept {
  if (state_ == LinkState::kDown) {
    ++stats_.tx_dropped;
    return false;
  }
  std::array<CanMessage, kMaxCanMessagesPerFrame> msgs;
  const std::size_t n = encode_can(f, mapping_, msgs);
  if (n == 0) {
    ++stats_.tx_invalid;
    return false;
  }
  if (kTxRingMessages - tx_pending() < n) {
    ++can_stats_.tx_queue_full;
    ++stats_.tx_dropped;
    flush();
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    tx_[tx_head_ % kTxRingMessages] = TxEntry{msgs[i], i + 1 == n};
    ++tx_head_;
  }
  visit_frame(f, Overloaded{
                     [this](const SensorFrame& s) {
                       sent_sensor_ = true;
                       last_sensor_seq_ = s.seq;
                     },
                     [](const ActuatorFrame&) {},
                     [](const Heartbeat&) {},
                 });
  flush();
  return true;
}

bool CanLink::plausible(const Frame& f) noexcept {
  // Only an actuator frame answers a sensor frame we sent; it must answer a recent one.
  const bool ok = visit_frame(f, Overloaded{
                                     [](const SensorFrame&) { return true; },
                                     [this](const ActuatorFrame& a) {
                                       return !sent_sensor_ ||
                                              last_sensor_seq_ - a.sensor_seq < kSensorSeqWindow;
                                     },
                                     [](const Heartbeat&) { return true; },
                                 });
  if (!ok) ++can_stats_.implausible_seq;
  return ok;
}

void CanLink::handle_error_frame(uint32_t can_id, const uint8_t* data) noexcept {
  ++can_stats_.error_frames;
  if ((can_id & CAN_ERR_TX_TIMEOUT) != 0) ++can_stats_.tx_timeouts;
  if ((can_id & CAN_ERR_LOSTARB) != 0) ++can_stats_.arbitration_lost;
  if ((can_id & CAN_ERR_CRTL) != 0) {
    ++can_stats_.controller_problems;
    const uint8_t c = data[1];
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) ++can_stats_.error_passive;
    if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) ++can_stats_.error_warning;
    if ((c & CAN_ERR_CRTL_RX_OVERFLOW) != 0) ++can_stats_.rx_overflow;
    if ((c & CAN_ERR_CRTL_TX_OVERFLOW) != 0) ++can_stats_.tx_overflow;
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0) ++can_stats_.back_to_error_active;
  }
  if ((can_id & CAN_ERR_PROT) != 0) ++can_stats_.protocol_violations;
  if ((can_id & CAN_ERR_TRX) != 0) ++can_stats_.transceiver_errors;
  if ((can_id & CAN_ERR_ACK) != 0) ++can_stats_.ack_errors;
  if ((can_id & CAN_ERR_BUSERROR) != 0) ++can_stats_.bus_errors;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    ++can_stats_.bus_off;
    go_down();
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0) {
    ++can_stats_.restarts;
    go_up();
  }
}

void CanLink::check_recovery(int64_t now_ns) noexcept {
  if (now_ns - last_recovery_check_ns_ < kRecoveryCheckInterval_ns) return;
  last_recovery_check_ns_ = now_ns;
  ifreq ifr{};
  if (!fill_ifreq(ifr, config_.iface)) return;
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return;  // interface gone for now
  if (ifr.ifr_ifindex != ifindex_) {
    // Re-created (e.g. a USB adapter plugged in again): bind to the new instance.
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) return;
    ifindex_ = ifr.ifr_ifindex;
    ++can_stats_.rebinds;
  }
  if (!fill_ifreq(ifr, config_.iface) || ::ioctl(fd_, SIOCGIFFLAGS, &ifr) < 0) return;
  if ((ifr.ifr_flags & (IFF_UP | IFF_RUNNING)) == (IFF_UP | IFF_RUNNING)) go_up();
}

std::size_t CanLink::receive(FrameHandler& handler) noexcept {
  const int64_t mono_now = clock_ns(CLOCK_MONOTONIC);
  const int64_t real_now = clock_ns(CLOCK_REALTIME);
  const int64_t real_minus_mono = real_now - mono_now;
  if (state_ == LinkState::kDown) check_recovery(mono_now);
  if (state_ == LinkState::kUp) flush();

  constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t));
  std::array<canfd_frame, kRxBatch> frames;
  std::array<iovec, kRxBatch> iov;
  std::array<mmsghdr, kRxBatch> msgs;
  alignas(cmsghdr) std::array<std::array<uint8_t, kControlBytes>, kRxBatch> control;

  std::size_t delivered = 0;
  for (int batch = 0; batch < kMaxRxBatchesPerReceive; ++batch) {
    for (std::size_t i = 0; i < kRxBatch; ++i) {
      iov[i] = iovec{&frames[i], sizeof(canfd_frame)};
      msgs[i] = mmsghdr{};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = control[i].data();
      msgs[i].msg_hdr.msg_controllen = kControlBytes;
    }
    ++stats_.read_calls;
    const int got = ::recvmmsg(fd_, msgs.data(), kRxBatch, MSG_DONTWAIT, nullptr);
    if (got < 0) {
      const int err = errno;
      if (link_gone(err)) {
        ++can_stats_.netdown;
        go_down();
      } else if (err != EAGAIN && err != EWOULDBLOCK && err != EINTR) {
        ++stats_.io_errors;
      }
      break;
    }
    for (int i = 0; i < got; ++i) {
      const canfd_frame& f = frames[static_cast<std::size_t>(i)];
      msghdr& h = msgs[static_cast<std::size_t>(i)].msg_hdr;
      const auto bytes = msgs[static_cast<std::size_t>(i)].msg_len;
      int64_t real_ns = -1;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          real_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          uint32_t dropped = 0;
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          can_stats_.kernel_rx_drops = dropped;  // cumulative count kept by the socket
        }
      }
      int64_t rx_mono = real_ns >= 0 ? real_ns - real_minus_mono : mono_now;
      if (real_ns < 0 || rx_mono > mono_now + 1'000'000 || rx_mono < mono_now - 1'000'000'000) {
        ++can_stats_.timestamp_fallbacks;
        rx_mono = mono_now;
      }
      if (real_ns < 0) real_ns = real_now;
      if ((f.can_id & CAN_ERR_FLAG) != 0) {
        handle_error_frame(f.can_id, f.data);
        if (config_.log != nullptr) {
          CanMessage m;
          m.len = f.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : f.len;
          std::memcpy(m.data.data(), f.data, m.len);
          log(m, f.can_id, real_ns, false);
        }
        continue;
      }
      CanMessage m;
      m.id = f.can_id & CAN_SFF_MASK;
      m.fd = bytes == CANFD_MTU;
      m.len = f.len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : f.len;
      std::memcpy(m.data.data(), f.data, m.len);
      ++can_stats_.messages_received;
      stats_.bytes_received += m.len;
      log(m, f.can_id, real_ns, false);
      if (state_ == LinkState::kDown) go_up();  // data flows again
      Frame frame;
      if (decoder_.feed(m, frame) && plausible(frame)) {
        ++delivered;
        handler.on_frame(frame, rx_mono);
      }
    }
    if (static_cast<std::size_t>(got) < kRxBatch) break;
  }
  stats_.frames_received += delivered;
  const CanDecodeStats& d = decoder_.stats();
  can_stats_.decode = d;
  stats_.decode.frames_ok = d.frames_ok - can_stats_.implausible_seq;
  stats_.decode.unknown_type = d.unknown_id;
  stats_.decode.length_errors = d.length_errors + d.incomplete;
  stats_.decode.version_errors = d.version_errors;
  stats_.decode.value_errors = d.value_errors + can_stats_.implausible_seq;
  stats_.decode.bytes_in = stats_.bytes_received;
  return delivered;
}

}  // namespace hil::link
