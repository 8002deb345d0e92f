#pragma once
// --pty-link PATH: a stable name for the rig's pty (the pts number changes every run). The path
// belongs to the user: the rig makes its symlink only where nothing is, or over a dangling
// symlink into /dev/pts (left by a rig that died), and removes only the link it made.
#include <string>

namespace hil::rig {

// "" when `path` may take the link; otherwise why not, naming --pty-link and what is there.
std::string pty_link_problem(const std::string& path);

class PtyLink {
 public:
  PtyLink() = default;
  // Throws std::runtime_error naming the path when pty_link_problem() says no or the link
  // cannot be made.
  PtyLink(const std::string& path, const std::string& pty_path);
  ~PtyLink();  // removes the link if it is still the one this object made
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;
  PtyLink(PtyLink&& other) noexcept;
  PtyLink& operator=(PtyLink&& other) noexcept;

  void remove() noexcept;
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_, target_;
};

}  // namespace hil::rig
