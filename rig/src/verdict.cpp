#include "hil/rig/verdict.hpp"

#include <fmt/format.h>

#include "hil/rt/exit_codes.hpp"

namespace hil::rig {

Verdict decide_verdict(const nlohmann::json& r, const RunEndFacts& end) {
  if (end.interrupted && !end.open_ended) {
    return {rt::kExitInterrupted, "interrupted", "stopped by a signal before the planned end"};
  }
  if (end.timed_out) {
    return {rt::kExitRuntimeError, "rig error",
            "the run did not finish in time (the plant stepped far slower than real time)"};
  }
  if (r["dut_plant"].value("refused", false)) {
    return {rt::kExitFailed, "dut wrong plant",
            "the DUT was built for another plant or port table (dut_wrong_plant)"};
  }
  if (r["dut_peer"].value("looped_back", false)) {
    return {rt::kExitFailed, "link looped back", "the rig heard its own heartbeats"};
  }
  if (r["dut_peer"].value("second_peer", false)) {
    return {rt::kExitFailed, "dut second peer", "two DUTs answered on one link"};
  }
  const auto& dut = r["dut_latency"];
  if (!end.open_ended && dut.value("actuator_frames", uint64_t{0}) == 0 &&
      r["dut_plant"].value("refused_actuator_frames", uint64_t{0}) == 0) {
    std::string why = "no actuator frame from the DUT in the whole run";
    const std::string status = r.value("dut_process", nlohmann::json::object()).value("status", "");
    if (!status.empty() && status != "not started") why += " (DUT command: " + status + ")";
    return {rt::kExitPeerMissing, "dut never answered", why};
  }
  // A criterion failed: the DUT failed. One not judged: no pass (the run could not show it).
  std::string failed, unjudged;
  for (const auto& c : r.value("criteria", nlohmann::json::array())) {
    std::string& list = c["judged"].get<bool>() ? failed : unjudged;
    if (c["judged"].get<bool>() && c["passed"].get<bool>()) continue;
    if (!list.empty()) list += "; ";
    list += c["name"].get<std::string>() + ": " + c["message"].get<std::string>();
    if (c["judged"].get<bool>() && c["first_violation_s"].get<double>() >= 0)
      list += fmt::format(", first violation at t={:.3f} s", c["first_violation_s"].get<double>());
  }
  if (!failed.empty()) return {rt::kExitFailed, "criterion failed", failed};
  if (!unjudged.empty()) return {rt::kExitNotJudged, "not judged", unjudged};
  const bool has_criteria = !r.value("criteria", nlohmann::json::array()).empty();
  return {rt::kExitOk, "passed", has_criteria ? "every criterion passed" : "no criteria"};
}

nlohmann::json to_json(const Verdict& v) {
  return {{"passed", v.passed()},
          {"exit_code", v.exit_code},
          {"reason", v.reason},
          {"detail", v.detail}};
}

}  // namespace hil::rig
