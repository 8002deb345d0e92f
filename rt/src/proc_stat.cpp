#include "hil/rt/proc_stat.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hil::rt {

namespace {

std::optional<ProcStat> parse_stat(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  // pid (comm) state ppid pgrp ...: comm may hold spaces and parentheses, so use the last ')'.
  const auto open_paren = line.find('(');
  const auto close_paren = line.rfind(')');
  if (open_paren == std::string::npos || close_paren == std::string::npos ||
      close_paren < open_paren) {
    return std::nullopt;
  }
  ProcStat s;
  std::istringstream head(line.substr(0, open_paren));
  std::istringstream rest(line.substr(close_paren + 1));
  if (!(head >> s.pid) || !(rest >> s.state >> s.ppid >> s.pgrp)) return std::nullopt;
  s.comm = line.substr(open_paren + 1, close_paren - open_paren - 1);
  return s;
}

}  // namespace

std::optional<ProcStat> read_proc_stat(pid_t pid) {
  if (pid <= 0) return std::nullopt;
  return parse_stat(std::filesystem::path("/proc") / std::to_string(pid) / "stat");
}

std::vector<ProcStat> list_processes() {
  std::vector<ProcStat> out;
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/proc", ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (auto s = parse_stat(it->path() / "stat")) out.push_back(std::move(*s));
  }
  return out;
}

}  // namespace hil::rt
