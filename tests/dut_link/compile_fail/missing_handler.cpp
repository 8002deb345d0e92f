// Must NOT compile: the ActuatorFrame handler is missing.
#include "hil/link/frame_visit.hpp"

int dispatch(const hil::link::Frame& f) {
  return hil::link::visit_frame(f, hil::link::Overloaded{
                                       [](const hil::link::SensorFrame&) { return 1; },
                                       [](const hil::link::Heartbeat&) { return 2; },
                                   });
}
