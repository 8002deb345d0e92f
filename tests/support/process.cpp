#include "process.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

}  // namespace hil::test
