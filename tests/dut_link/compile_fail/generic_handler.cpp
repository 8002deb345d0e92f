// Must NOT compile: a generic (auto) handler would swallow a frame type added later.
#include "hil/link/frame_visit.hpp"

int dispatch(const hil::link::Frame& f) {
  return hil::link::visit_frame(f, hil::link::Overloaded{
                                       [](const hil::link::SensorFrame&) { return 1; },
                                       [](const auto&) { return 2; },
                                   });
}
