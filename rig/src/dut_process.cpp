#include "hil/rig/dut_process.hpp"

#include <chrono>

namespace hil::rig {

DutProcess::~DutProcess() {
  stop(200);
}

std::string DutProcess::substitute(const std::string& command_template, const std::string& tty_path,
                                   const std::string& preset_path) {
  std::string out = command_template;
  for (const auto& [key, value] :
       {std::pair<std::string, const std::string&>{"{tty}", tty_path}, {"{preset}", preset_path}}) {
    for (std::size_t pos = out.find(key); pos != std::string::npos; pos = out.find(key, pos)) {
      out.replace(pos, key.size(), value);
      pos += value.size();
    }
  }
  return out;
}

void DutProcess::start(const std::string& command_template, const std::string& tty_path,
                       const std::string& preset_path) {
  command_ = substitute(command_template, tty_path, preset_path);
  // A process group of its own (ChildProcess), so stop() reaches the firmware even when the
  // shell does not exec it (dash forks for compound commands): an orphaned firmware on a pty
  // path keeps reopening /dev/pts/N, and the next rig that gets that number would be driven by it.
  child_ = hil::rt::ChildProcess(hil::rt::ChildSpec::shell(command_));
}

std::string DutProcess::stop(int grace_ms) {
  if (!child_.started()) return "not started";
  child_.stop(std::chrono::milliseconds(grace_ms));
  const std::string text = child_.status_text();
  child_ = hil::rt::ChildProcess();
  return text;
}

}  // namespace hil::rig
