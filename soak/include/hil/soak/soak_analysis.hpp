#pragma once
// Turns a soak record into figures and a verdict: resource trends (least-squares slope after the
// warm-up), loop timing per interval, link / DUT / telemetry errors, log volume with its 24 h
// projection, and every configured threshold checked. The result is JSON (the report's data);
// report_markdown() renders it.
#include <nlohmann/json.hpp>
#include <string>

#include "hil/soak/soak_config.hpp"
#include "hil/soak/soak_record.hpp"

namespace hil::soak {

nlohmann::json analyse_soak(const SoakRecord& record, const SoakConfig& config);

// A Markdown report of analyse_soak()'s result; `plot_file` is linked when not empty.
std::string report_markdown(const nlohmann::json& analysis, const std::string& plot_file);

// True when every checked threshold passed.
bool soak_passed(const nlohmann::json& analysis);

}  // namespace hil::soak
