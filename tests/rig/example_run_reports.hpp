#pragma once
// Run reports for the report renderers' tests and the example page: make_report's JSON from
// plausible rig figures, plus the scenario engine's keys (the JSON contract of issue 14).
#include <nlohmann/json.hpp>
#include <string>

namespace hil::rig::test {

// make_report's keys only (an older report): rig, balance, loop, link, dut_latency, events...
nlohmann::json rig_only_report(const std::string& plant = "rwp");

// A realistic run: 10 s at 100 Hz of a decaying swing, two timeline events (a torque impulse with
// an end time, an instantaneous sensor fault), three criteria of which `settle` failed (exit 1),
// the duty and four state components, and the three latency histograms.
nlohmann::json example_run_report();

// example_run_report() with the verdict and every criterion passed (exit 0).
nlohmann::json passing_run_report(const std::string& name = "rwp_lqr_passing");

// A run the rig could not judge: verdict exit 3 "dut never answered", criteria not judged, no
// trace and no histograms.
nlohmann::json unjudged_run_report();

// A failed run whose names, descriptions and messages hold markup characters <&"'>, control
// characters and a byte that is not UTF-8.
nlohmann::json hostile_names_run_report();

}  // namespace hil::rig::test
