#pragma once
// A file an option names as an output (--report-json, --histogram-file): opened at start-up, so a
// bad path stops the program before any work, with the option, the path and the errno; written at
// the end and checked on close. One implementation for every binary (issue 15).
#include <fstream>
#include <stdexcept>
#include <string>

namespace hil::rt {

// A path that cannot be opened: a bad option (exit 2), found before anything ran.
class OutputOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  OutputFile() = default;  // no output (the option was not given)
  // Opens `path` for writing (created or truncated) unless it is empty; throws OutputOpenError
  // "--report-json /proc/b.json: cannot open for writing: No such file or directory".
  OutputFile(std::string option, std::string path);

  bool is_open() const { return out_.is_open(); }
  std::ostream& stream() { return out_; }
  // Flushes and closes; throws std::runtime_error naming option, path and errno if any write
  // failed (a full disk). No-op when not open.
  void close();

 private:
  std::string option_;
  std::string path_;
  std::ofstream out_;
};

}  // namespace hil::rt
