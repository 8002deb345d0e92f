#include "hil/rt/output_file.hpp"

#include <cerrno>
#include <cstring>
#include <utility>

namespace hil::rt {

OutputFile::OutputFile(std::string option, std::string path)
    : option_(std::move(option)), path_(std::move(path)) {
  if (path_.empty()) return;
  errno = 0;
  out_.open(path_, std::ios::out | std::ios::trunc);
  if (!out_) {
    const int err = errno;
    throw OutputOpenError(option_ + " " + path_ + ": cannot open for writing: " +
                          (err != 0 ? std::strerror(err) : "unknown error"));
  }
}

void OutputFile::close() {
  if (!out_.is_open()) return;
  errno = 0;
  out_.flush();
  out_.close();
  if (!out_) {
    const int err = errno;
    throw std::runtime_error(option_ + " " + path_ + ": cannot write: " +
                             (err != 0 ? std::strerror(err) : "unknown error"));
  }
}

}  // namespace hil::rt
