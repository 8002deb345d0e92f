#pragma once
// Error for bad configuration input. The message always names the file and the key and says what
// is allowed: "<file>: <key> = <value>: <problem>; allowed <range>".
#include <stdexcept>
#include <string>
#include <utility>

namespace hil::plant {

class ConfigError : public std::runtime_error {
 public:
  // message is the complete text (see above); file and key are kept for programmatic use.
  ConfigError(std::string file, std::string key, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), key_(std::move(key)) {}

  const std::string& file() const noexcept { return file_; }
  // Dotted key path ("motor.gear_ratio"); empty for whole-file problems (missing file, syntax).
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  std::string key_;
};

}  // namespace hil::plant
