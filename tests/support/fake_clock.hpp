#pragma once
// A clock the test sets by hand, for classes that take an rt::Clock: time moves only when the test
// moves it, so cycle counts and timestamps in assertions are exact.
#include <cstdint>

#include "hil/rt/clock.hpp"

namespace hil::test {

class FakeClock {
 public:
  explicit FakeClock(int64_t start_ns = 0) noexcept : now_ns_(start_ns) {}
  FakeClock(const FakeClock&) = delete;  // clock() hands out a pointer to this object
  FakeClock& operator=(const FakeClock&) = delete;

  void set_ns(int64_t now_ns) noexcept { now_ns_ = now_ns; }
  void advance_ns(int64_t delta_ns) noexcept { now_ns_ += delta_ns; }
  int64_t now_ns() const noexcept { return now_ns_; }
  // How often the code under test read the clock (proves it reads this one, not the real one).
  uint64_t reads() const noexcept { return reads_; }

  // Valid while this object lives.
  rt::Clock clock() const noexcept {
    return rt::Clock{[](const void* context) noexcept {
                       const auto* self = static_cast<const FakeClock*>(context);
                       ++self->reads_;
                       return self->now_ns_;
                     },
                     this};
  }

 private:
  int64_t now_ns_;
  mutable uint64_t reads_ = 0;
};

}  // namespace hil::test
