#pragma once
// Follows the DUT's heartbeat uptime (docs/protocol.md, section 5.3) to tell a restarted or
// replaced DUT from two DUTs on one link. RT-safe: no allocation, a few integer operations per
// heartbeat.
//
// A heartbeat belongs to an uptime sequence ("track") when its uptime is within kToleranceMs of
// what that track predicts (its last uptime plus the rig time since, so a DUT that was stopped
// for a while still matches). A heartbeat no track predicts starts a new track in place of the
// least recently heard one. Judged when it is clear:
//   - restarted: the new track's second heartbeat arrives and the old track was not heard since
//     the new one started (a restarted DUT's old uptime never goes on);
//   - second peer: a track is heard while another one was heard within kLiveMs (two uptime
//     sequences interleave: two DUTs). Once per episode: again only after one of them fell
//     silent for kLiveMs.
#include <array>
#include <cstdint>

namespace hil::rig {

class PeerUptimeTracker {
 public:
  static constexpr int64_t kToleranceMs = 250;
  static constexpr int64_t kLiveMs = 1000;

  struct Verdict {
    bool restarted = false;    // expected_ms: where the old sequence was, uptime_ms: the new one
    bool second_peer = false;  // expected_ms: the other sequence, uptime_ms: this one
    uint32_t expected_ms = 0, uptime_ms = 0;
  };

  Verdict on_heartbeat(uint32_t uptime_ms, int64_t rx_time_ns) noexcept {
    Verdict v;
    const int64_t now_ms = rx_time_ns / 1'000'000;
    Track* match = nullptr;
    for (auto& t : tracks_) {
      if (t.used && distance(t, uptime_ms, now_ms) <= kToleranceMs) {
        match = &t;
        break;
      }
    }
    if (match == nullptr) {
      // A new sequence replaces the least recently heard (or an unused) track.
      Track* slot = &tracks_[0];
      for (auto& t : tracks_) {
        if (!t.used || (slot->used && t.last_rx_ms < slot->last_rx_ms)) slot = &t;
      }
      *slot = Track{true, uptime_ms, uptime_ms, now_ms, now_ms, 1};
      ++sequences_;
      return v;
    }
    Track& other = tracks_[match == &tracks_[0] ? 1 : 0];
    const bool other_live = other.used && now_ms - other.last_rx_ms <= kLiveMs;
    ++match->heartbeats;
    match->uptime_ms = uptime_ms;
    match->last_rx_ms = now_ms;
    if (other.used && match->heartbeats == 2 && other.last_rx_ms < match->started_rx_ms) {
      // The new sequence goes on and the old one stopped when it began: a restart.
      v.restarted = true;
      v.expected_ms = predicted(other, match->started_rx_ms);
      v.uptime_ms = match->first_uptime_ms;
      other.used = false;
      ++restarts_;
    } else if (other_live) {
      if (!two_peers_) {
        v.second_peer = true;
        v.expected_ms = predicted(other, now_ms);
        v.uptime_ms = uptime_ms;
      }
      two_peers_ = true;
    }
    if (!other_live) two_peers_ = false;
    return v;
  }

  uint64_t sequences() const noexcept { return sequences_; }  // uptime sequences seen
  uint64_t restarts() const noexcept { return restarts_; }

 private:
  struct Track {
    bool used = false;
    uint32_t uptime_ms = 0;        // the last heartbeat's
    uint32_t first_uptime_ms = 0;  // the first heartbeat's
    int64_t last_rx_ms = 0, started_rx_ms = 0;
    uint32_t heartbeats = 0;
  };

  static uint32_t predicted(const Track& t, int64_t now_ms) noexcept {
    return t.uptime_ms + static_cast<uint32_t>(now_ms - t.last_rx_ms);
  }
  // |uptime - predicted| in modular u32 arithmetic (uptime wraps after 49.7 days).
  static int64_t distance(const Track& t, uint32_t uptime_ms, int64_t now_ms) noexcept {
    const auto d = static_cast<int32_t>(uptime_ms - predicted(t, now_ms));
    return d < 0 ? -int64_t{d} : int64_t{d};
  }

  std::array<Track, 2> tracks_{};
  uint64_t sequences_ = 0, restarts_ = 0;
  bool two_peers_ = false;
};

}  // namespace hil::rig
