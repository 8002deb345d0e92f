#pragma once
// A DutLink without a transport, for driving the rig loop cycle by cycle: it records every frame
// sent with the fake clock's time, delivers scripted frames with scripted receive times, and its
// state and statistics are whatever the test sets. Test-only: it allocates (vectors).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "fake_clock.hpp"
#include "hil/link/dut_link.hpp"

namespace hil::test {

class FakeDutLink final : public link::DutLink {
 public:
  struct Sent {
    int64_t time_ns;  // the fake clock when send() was called
    link::Frame frame;
  };

  explicit FakeDutLink(const FakeClock& clock) : clock_(clock) {}

  // The frame arrives at rx_time_ns: the first receive() at or after that time delivers it, with
  // rx_time_ns as its receive time (like a kernel timestamp taken before the read).
  void deliver_at(int64_t rx_time_ns, const link::Frame& frame) {
    const auto later = [](int64_t t, const Scripted& s) { return t < s.rx_time_ns; };
    scripted_.insert(std::upper_bound(scripted_.begin(), scripted_.end(), rx_time_ns, later),
                     Scripted{rx_time_ns, frame});
  }
  void set_state(link::LinkState state) noexcept { state_ = state; }
  link::LinkStats& mutable_stats() noexcept { return stats_; }

  const std::vector<Sent>& sent() const noexcept { return sent_; }
  std::size_t pending() const noexcept { return scripted_.size(); }
  template <class F>
  std::vector<std::pair<int64_t, F>> sent_of_type() const {
    std::vector<std::pair<int64_t, F>> out;
    for (const auto& s : sent_) {
      if (const auto* f = std::get_if<F>(&s.frame)) out.emplace_back(s.time_ns, *f);
    }
    return out;
  }

  bool send(const link::Frame& frame) noexcept override {
    sent_.push_back(Sent{clock_.now_ns(), frame});
    ++stats_.frames_sent;
    return true;
  }
  // Raw bytes (the rig's fault injection) are recorded apart from the frames.
  bool send_bytes(std::span<const uint8_t> bytes) noexcept override {
    raw_.emplace_back(bytes.begin(), bytes.end());
    return true;
  }
  const std::vector<std::vector<uint8_t>>& raw() const noexcept { return raw_; }
  std::size_t receive(link::FrameHandler& handler) noexcept override {
    std::size_t n = 0;
    while (n < scripted_.size() && scripted_[n].rx_time_ns <= clock_.now_ns()) {
      handler.on_frame(scripted_[n].frame, scripted_[n].rx_time_ns);
      ++n;
    }
    scripted_.erase(scripted_.begin(), scripted_.begin() + static_cast<std::ptrdiff_t>(n));
    stats_.frames_received += n;
    return n;
  }
  link::LinkState state() const noexcept override { return state_; }
  const link::LinkStats& stats() const noexcept override { return stats_; }
  std::string_view name() const noexcept override { return "fake"; }

 private:
  struct Scripted {
    int64_t rx_time_ns;
    link::Frame frame;
  };
  const FakeClock& clock_;
  std::vector<Scripted> scripted_;  // by rx time; equal times keep their scripting order
  std::vector<Sent> sent_;
  std::vector<std::vector<uint8_t>> raw_;
  link::LinkState state_ = link::LinkState::kUp;
  link::LinkStats stats_{};
};

}  // namespace hil::test
