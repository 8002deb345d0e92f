#include "hil/rig/run_trace.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ostream>

namespace hil::rig {

RunTrace::RunTrace(uint64_t planned_steps, uint32_t min_every) {
  const uint64_t need = planned_steps == 0 ? 1 : (planned_steps + kCapacity - 1) / kCapacity;
  every_ = static_cast<uint32_t>(std::max<uint64_t>({need, min_every, 1}));
}

void RunTrace::record(double t_s, double judged, const double* duty, std::size_t duty_count,
                      const double* state, std::size_t state_count) noexcept {
  if (size_ >= kCapacity) return;
  duty_count_ = std::min(duty_count, duty_sum_.size());
  for (std::size_t c = 0; c < duty_count_; ++c) duty_sum_[c] += duty[c];
  if (++summed_ < every_) return;
  // The point at the end of its block: the state then, the duties' mean over the block (what
  // the plant received over the period, wherever in it the DUT changed its duty).
  Point& p = (*points_)[size_++];
  p.t_s = t_s;
  p.judged = judged;
  state_count_ = std::min(state_count, p.state.size());
  for (std::size_t c = 0; c < duty_count_; ++c) {
    p.duty[c] = duty_sum_[c] / static_cast<double>(summed_);
    duty_sum_[c] = 0.0;
  }
  std::copy_n(state, state_count_, p.state.begin());
  summed_ = 0;
}

nlohmann::json RunTrace::to_json(const std::string& judged_name, const std::string& judged_unit,
                                 double judged_scale, const std::vector<std::string>& duty_names,
                                 const std::vector<std::string>& state_names) const {
  // JSON has no NaN: a non-finite value is written as null.
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json t = nlohmann::json::array(), judged = nlohmann::json::array();
  nlohmann::json duty(duty_count_, nlohmann::json::array()),
      state(state_count_, nlohmann::json::array());
  for (std::size_t i = 0; i < size_; ++i) {
    const Point& p = (*points_)[i];
    t.push_back(p.t_s);
    judged.push_back(num(p.judged * judged_scale));
    for (std::size_t c = 0; c < duty_count_; ++c) duty[c].push_back(num(p.duty[c]));
    for (std::size_t c = 0; c < state_count_; ++c) state[c].push_back(num(p.state[c]));
  }
  const auto names = [](const std::vector<std::string>& all, std::size_t n) {
    return std::vector<std::string>(
        all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(n, all.size())));
  };
  return {{"every_steps", every_},
          {"time_s", t},
          {"judged", {{"name", judged_name}, {"unit", judged_unit}, {"values", judged}}},
          {"duty", {{"names", names(duty_names, duty_count_)}, {"values", duty}}},
          {"state", {{"names", names(state_names, state_count_)}, {"values", state}}}};
}

void write_trace_csv(const nlohmann::json& trace, std::ostream& out) {
  const auto& judged = trace.at("judged");
  const auto& duty = trace.at("duty");
  const auto& state = trace.at("state");
  // A column name without spaces: "pendulum angle from upright" -> pendulum_angle_from_upright.
  std::string judged_column =
      judged.at("name").get<std::string>() + "_" + judged.at("unit").get<std::string>();
  std::replace_if(
      judged_column.begin(), judged_column.end(),
      [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) == 0; }, '_');
  out << "time_s," << judged_column;
  for (const auto& n : duty.at("names")) out << "," << n.get<std::string>() << "_duty";
  for (const auto& n : state.at("names")) out << "," << n.get<std::string>();
  out << "\n";
  const auto cell = [&out](const nlohmann::json& v) {
    out << ",";
    if (v.is_number()) out << v.get<double>();
  };
  const auto& t = trace.at("time_s");
  out.precision(10);
  for (std::size_t i = 0; i < t.size(); ++i) {
    out << t[i].get<double>();
    cell(judged.at("values")[i]);
    for (const auto& column : duty.at("values")) cell(column[i]);
    for (const auto& column : state.at("values")) cell(column[i]);
    out << "\n";
  }
}

}  // namespace hil::rig
