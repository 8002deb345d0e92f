// Must compile: one handler per frame type (the control for the two must-not-compile files).
#include "hil/link/frame_visit.hpp"

int dispatch(const hil::link::Frame& f) {
  return hil::link::visit_frame(f, hil::link::Overloaded{
                                       [](const hil::link::SensorFrame&) { return 1; },
                                       [](const hil::link::ActuatorFrame&) { return 2; },
                                       [](const hil::link::Heartbeat&) { return 3; },
                                   });
}
