#include "hil/rig/pty_link.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace hil::rig {

namespace fs = std::filesystem;

namespace {

bool dangling_pts_link(const fs::path& path) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(path, ec);
  if (ec) return false;
  return target.string().starts_with("/dev/pts/") && !fs::exists(target, ec);
}

}  // namespace

std::string pty_link_problem(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (st.type() == fs::file_type::not_found) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty() && !fs::is_directory(parent, ec)) {
      return "--pty-link " + path + ": " + parent.string() + " is not a directory";
    }
    return "";
  }
  if (ec) return "--pty-link " + path + ": " + ec.message();
  if (st.type() == fs::file_type::symlink) {
    if (dangling_pts_link(path)) return "";
    return "--pty-link " + path + ": a symlink to " + fs::read_symlink(path, ec).string() +
           " is there; the rig replaces only a dangling link into /dev/pts (remove it yourself)";
  }
  const char* what = st.type() == fs::file_type::directory ? "a directory"
                     : st.type() == fs::file_type::regular ? "a file"
                                                           : "something that is not a symlink";
  return "--pty-link " + path + ": " + what + " is there; the rig never replaces it";
}

PtyLink::PtyLink(const std::string& path, const std::string& pty_path) {
  if (const std::string problem = pty_link_problem(path); !problem.empty()) {
    throw std::runtime_error(problem);
  }
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) fs::remove(path, ec);  // dangling, checked
  fs::create_symlink(pty_path, path, ec);
  if (ec)
    throw std::runtime_error("--pty-link " + path + ": cannot create the link: " + ec.message());
  path_ = path;
  target_ = pty_path;
}

PtyLink::~PtyLink() {
  remove();
}

PtyLink::PtyLink(PtyLink&& other) noexcept
    : path_(std::exchange(other.path_, {})), target_(std::exchange(other.target_, {})) {}

PtyLink& PtyLink::operator=(PtyLink&& other) noexcept {
  if (this != &other) {
    remove();
    path_ = std::exchange(other.path_, {});
    target_ = std::exchange(other.target_, {});
  }
  return *this;
}

void PtyLink::remove() noexcept {
  if (path_.empty()) return;
  std::error_code ec;
  // Only our link: the user may have replaced it meanwhile.
  if (fs::read_symlink(path_, ec) == fs::path(target_) && !ec) fs::remove(path_, ec);
  path_.clear();
}

}  // namespace hil::rig
