#pragma once
// Single-producer single-consumer ring with capacity fixed at compile time.
// The storage lives inside the object (no heap), so a queue created before the loop starts never
// allocates afterwards. try_push/try_pop are wait-free: a full queue makes the producer drop and
// count, it never blocks the real-time thread.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>

namespace hil::rt {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of 2");
  static_assert(std::is_trivially_copyable_v<T>, "queue elements are copied bytewise");

 public:
  // Producer side. RT-safe. Returns false (and counts a drop) when full.
  bool try_push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= Capacity) {
        drops_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & (Capacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Approximate (exact when both sides are quiescent).
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() noexcept { return Capacity; }
  uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }

 private:
  // Producer and consumer indices on separate cache lines to avoid false sharing.
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  // producer's view of tail
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  // consumer's view of head
  // size_t, not uint64_t: lock-free on a 32-bit microcontroller too (the firmware's UART rings).
  alignas(64) std::atomic<std::size_t> drops_{0};
  std::array<T, Capacity> slots_{};
};

}  // namespace hil::rt
