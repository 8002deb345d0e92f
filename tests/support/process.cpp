#include "process.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <signal.h>

#include "hil/rt/proc_stat.hpp"

namespace hil::test {
namespace {

hil::rt::ChildSpec spec_of(std::vector<std::string> argv, const std::string& log_path) {
  hil::rt::ChildSpec spec;
  spec.argv = std::move(argv);
  spec.output_path = log_path;
  return spec;
}

}  // namespace

Process::Process(std::vector<std::string> argv, const std::string& log_path)
    : child_(spec_of(std::move(argv), log_path)) {}

int Process::wait(std::chrono::milliseconds timeout) {
  return child_.wait(timeout).value_or(-1);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string make_temp_dir() {
  std::string tmpl = "/tmp/hil-test-XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

pid_t read_pid_file(const std::string& path) {
  for (int i = 0; i < 500; ++i) {
    std::ifstream in(path);
    pid_t pid = 0;
    if (in >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

bool process_alive(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  const auto stat = hil::rt::read_proc_stat(pid);
  return stat && !stat->gone();
}

}  // namespace hil::test
