#pragma once
// The soak's leak check must be able to fail: --debug-leak-kib-per-s makes the main thread (not
// the loop thread) allocate, touch and keep memory at a steady rate while the run lasts.
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "hil/rt/clock.hpp"

namespace hil::rig {

class DebugLeak {
 public:
  explicit DebugLeak(double kib_per_s) : kib_per_s_(kib_per_s), start_ns_(rt::monotonic_ns()) {}
  void tick() {
    if (kib_per_s_ <= 0) return;
    const double due_kib = kib_per_s_ * static_cast<double>(rt::monotonic_ns() - start_ns_) / 1e9;
    while (static_cast<double>(leaked_kib_) + 1 <= due_kib) {
      auto block = std::make_unique<char[]>(1024);
      std::memset(block.get(), 0x5a, 1024);  // resident, not just reserved
      blocks_.push_back(std::move(block));
      ++leaked_kib_;
    }
  }
  uint64_t leaked_kib() const { return leaked_kib_; }

 private:
  double kib_per_s_;
  int64_t start_ns_;
  uint64_t leaked_kib_ = 0;
  std::vector<std::unique_ptr<char[]>> blocks_;
};

}  // namespace hil::rig
