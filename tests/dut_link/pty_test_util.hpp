#pragma once
// Helpers for tests over real pseudo-terminals.

#include <chrono>
#include <thread>
#include <vector>

#include "hil/link/framed_link.hpp"

namespace hil::link::test {

// A FramedLink plus everything it has received.
struct Endpoint {
  explicit Endpoint(SerialPort port) : link(std::move(port)) {}
  std::size_t poll() {
    return link.poll([this](const Frame& f) { rx.push_back(f); });
  }
  FramedLink link;
  std::vector<Frame> rx;
};

// Polls the endpoints until `done()` or a generous deadline (no timing assertion: the deadline
// only turns a hang into a failure). Returns done().
template <class Done>
bool pump_until(std::initializer_list<Endpoint*> endpoints, Done done,
                std::chrono::milliseconds deadline = std::chrono::seconds(10)) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    for (Endpoint* e : endpoints) e->poll();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

}  // namespace hil::link::test
