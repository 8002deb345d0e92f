#pragma once
// The run's trace for the HTML report and --trace-csv: the judged quantity and the state at every
// `every`-th plant step, and the duties the plant received averaged over those `every` steps, in
// storage fixed at setup (kCapacity points; the decimation is chosen from the planned number of
// steps, or given). RT-safe record().
#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>

#include <nlohmann/json.hpp>

#include "hil/monitor/telemetry_sample.hpp"

namespace hil::rig {

class RunTrace {
 public:
  static constexpr std::size_t kCapacity = 4000;
  struct Point {
    double t_s = 0, judged = 0;
    std::array<double, monitor::kMaxActuators> duty{};
    std::array<double, monitor::kMaxStates> state{};
  };

  // planned_steps: the run's plant steps (0 = open-ended: the first kCapacity * every steps).
  explicit RunTrace(uint64_t planned_steps, uint32_t min_every = 1);

  // RT-safe: keeps one point per `every` calls (at the last of them) while there is room.
  void record(double t_s, double judged, const double* duty, std::size_t duty_count,
              const double* state, std::size_t state_count) noexcept;

  std::size_t size() const noexcept { return size_; }
  uint32_t every() const noexcept { return every_; }
  // {"time_s": [...], "judged": {name, unit, values}, "duty": {names, values}, "state": {...}};
  // judged values multiplied by judged_scale (the report unit).
  nlohmann::json to_json(const std::string& judged_name, const std::string& judged_unit,
                         double judged_scale, const std::vector<std::string>& duty_names,
                         const std::vector<std::string>& state_names) const;

 private:
  std::unique_ptr<std::array<Point, kCapacity>> points_ =
      std::make_unique<std::array<Point, kCapacity>>();
  std::size_t size_ = 0, duty_count_ = 0, state_count_ = 0;
  uint32_t every_ = 1, summed_ = 0;
  std::array<double, monitor::kMaxActuators> duty_sum_{};
};

// A report's "trace" (RunTrace::to_json) as CSV, the form hil-model identify reads: a header
// "time_s,<judged>_<unit>,<duty names>,<state names>" (duty columns suffixed "_duty"), one row per
// point, an empty cell for a non-finite value.
void write_trace_csv(const nlohmann::json& trace, std::ostream& out);

}  // namespace hil::rig
