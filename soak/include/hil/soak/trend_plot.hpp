#pragma once
// The trend plot of a soak run: RSS change and open fds per process, wake-up latency and overruns
// per second, drawn by gnuplot (svg terminal) from data files written next to it.
#include <nlohmann/json.hpp>
#include <string>

#include "hil/soak/soak_record.hpp"

namespace hil::soak {

struct PlotResult {
  bool drawn = false;
  std::string svg_path;  // out_dir/trends.svg when drawn
  std::string message;   // why not, when not drawn
};

// Writes out_dir/trends.gp and out_dir/trends-data/*.dat, then runs `gnuplot trends.gp`.
PlotResult write_trend_plot(const SoakRecord& record, const nlohmann::json& analysis,
                            const std::string& out_dir);

}  // namespace hil::soak
