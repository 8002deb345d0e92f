#pragma once
// One line of the firmware's text console, built without printf (newlib's printf can allocate):
// "key=value" pairs separated by spaces, like can-utils' plain logs, so a test or a person reads
// it with grep. Too long a line is cut, never overflowed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace hil::mcu {

class ConsoleLine {
 public:
  static constexpr std::size_t kCapacity = 640;

  ConsoleLine& text(std::string_view s) noexcept {
    for (const char c : s) put(c);
    return *this;
  }
  ConsoleLine& field(std::string_view key, uint64_t value) noexcept {
    return text(" ").text(key).text("=").decimal(value);
  }
  ConsoleLine& field_hex(std::string_view key, uint32_t value) noexcept {
    text(" ").text(key).text("=0x");
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(value >> shift) & 0xF]);
    return *this;
  }
  ConsoleLine& field(std::string_view key, std::string_view value) noexcept {
    return text(" ").text(key).text("=").text(value);
  }
  ConsoleLine& decimal(uint64_t value) noexcept {
    std::array<char, 20> digits{};
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  // The line with its "\r\n".
  std::span<const uint8_t> finish() noexcept {
    if (size_ > kCapacity - 2) size_ = kCapacity - 2;
    buf_[size_++] = '\r';
    buf_[size_++] = '\n';
    return {buf_.data(), size_};
  }

 private:
  void put(char c) noexcept {
    if (size_ < kCapacity - 2) buf_[size_++] = static_cast<uint8_t>(c);
  }
  std::array<uint8_t, kCapacity> buf_{};
  std::size_t size_ = 0;
};

}  // namespace hil::mcu
