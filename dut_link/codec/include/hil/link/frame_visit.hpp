#pragma once
// Dispatch on a Frame with one handler per frame type:
//   visit_frame(frame, Overloaded{[](const SensorFrame&) {...}, [](const ActuatorFrame&) {...},
//                                 [](const Heartbeat&) {...}});
// Write no generic `auto` handler: then adding a frame type to Frame is a compile error at every
// dispatch site until it is handled there. No allocation, no exception. RT-safe.
#include <type_traits>
#include <utility>
#include <variant>

#include "hil/link/frames.hpp"

namespace hil::link {

template <class... Handlers>
struct Overloaded : Handlers... {
  using Handlers::operator()...;
};
template <class... Handlers>
Overloaded(Handlers...) -> Overloaded<Handlers...>;

namespace detail {
// Not a frame type: a visitor that accepts it has a generic handler.
struct NotAFrame {};
}  // namespace detail

// std::visit over a Frame. A Frame is never valueless (its alternatives cannot throw on copy), so
// this never throws.
template <class Visitor>
decltype(auto) visit_frame(const Frame& frame, Visitor&& visitor) noexcept {
  static_assert(!std::is_invocable_v<Visitor&, const detail::NotAFrame&>,
                "visit_frame: no generic (auto) handler, one handler per frame type");
  return std::visit(std::forward<Visitor>(visitor), frame);
}
template <class Visitor>
decltype(auto) visit_frame(Frame& frame, Visitor&& visitor) noexcept {
  static_assert(!std::is_invocable_v<Visitor&, detail::NotAFrame&>,
                "visit_frame: no generic (auto) handler, one handler per frame type");
  return std::visit(std::forward<Visitor>(visitor), frame);
}

}  // namespace hil::link
