#pragma once
// Shared by the libFuzzer harnesses (tests/fuzz, docs/testing.md): readers that take a path get
// the input through an in-memory file, and every harness accepts only the documented error type.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

namespace hil::fuzz {

inline std::string_view as_text(const uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// An in-memory file (memfd) holding the latest input, reachable by a path, so the loaders are
// fuzzed through the very entry points the binaries use (and name the file in their errors).
class MemFile {
 public:
  explicit MemFile(const char* name) : fd_(memfd_create(name, 0)) {
    if (fd_ < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  const std::string& write(std::string_view text) {
    if (ftruncate(fd_, 0) != 0 ||
        pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      std::perror("memfd write");
      std::abort();
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
};

// A finding: prints what happened and aborts, so libFuzzer saves the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

// The error must name the file it came from (every reader's documented wording).
inline void expect_names(const std::exception& e, const std::string& source) {
  if (std::string_view(e.what()).find(source) == std::string_view::npos) {
    finding("error does not name '" + source + "': " + e.what());
  }
}

}  // namespace hil::fuzz
