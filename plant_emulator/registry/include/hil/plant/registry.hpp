#pragma once
// The plant registry: one entry per plant, the only place that names them. An app picks a plant by
// name and gets from its entry the preset loader, the reference controller (hil-fw and the
// closed-loop sim), and what the run's report judges. The port tables come from the plant itself
// (Plant::sensor_ports / actuator_ports).
//
// Adding a plant = its own files (plant, params, preset loader, port table, controller) + one
// entry in registry.cpp + config/plants/<name>.toml (docs/models.md "Adding a plant").
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hil/fw/controller.hpp"
#include "hil/fw/robot_lqr_controller.hpp"
#include "hil/link/ports.hpp"
#include "hil/plant/config_error.hpp"
#include "hil/plant/plant.hpp"

namespace hil::plant {

// What a run is judged on: |value(plant)| against a threshold (RigLoop, the report, hil-model sim).
struct JudgedQuantity {
  std::string_view name;         // in words, e.g. "pendulum angle from upright"
  std::string_view unit;         // of value() and the threshold: "rad"
  JudgedFn value = nullptr;      // RT-safe, noexcept
  double default_threshold = 0;  // in unit
  std::string_view report_unit;  // what the report prints: "deg"
  double report_scale = 1;       // report_unit per unit
};

// A further quantity the rig reports for the plant beside the judged one: the largest |value| over
// the run (for a counter such as the cart's end-stop hits, its final value).
struct ReportedQuantity {
  std::string_view key;      // JSON key in the report's "plant_quantities": "cart_position_m"
  std::string_view name;     // in words: "cart position from the centre"
  std::string_view unit;     // of value(): "m", "" for a count
  JudgedFn value = nullptr;  // RT-safe, noexcept
  bool is_count = false;     // a counter: reported as "name: N", not "max |name|"
};

// One of a plant's reference controllers (firmware/core), configured from the plant's parameters
// (encoder resolution, ADC calibration, IMU scale); control_period_s <= 0 keeps the controller's
// own period. The plant must be one of the entry's.
struct ControllerEntry {
  std::string_view name;     // hil-fw / hil-model sim --controller NAME
  std::string_view summary;  // one line for --help and the docs
  std::unique_ptr<fw::Controller> (*make)(const Plant& plant, double control_period_s) = nullptr;
};

struct PlantEntry {
  std::string_view name;  // --plant NAME
  link::PlantId id = link::PlantId::kUndeclared;
  std::string_view default_preset;  // file name in config/plants/
  // Loads the preset and builds the plant; throws ConfigError naming the file and the key.
  std::unique_ptr<Plant> (*make)(const std::filesystem::path& preset) = nullptr;
  // The reference controllers; the first is the default.
  std::span<const ControllerEntry> controllers;
  JudgedQuantity judged;
  std::span<const ReportedQuantity> reported;  // at most RigLoopConfig::kMaxReported
  // The state component that --initial-angle-deg sets (the judged angle at t = 0).
  std::size_t initial_angle_state = 0;
};

// Every entry, in a fixed order ("rwp", "cart_pendulum", "two_wheeled_robot").
std::span<const PlantEntry> plant_registry() noexcept;
// The names, in registry order (for CLI choices).
std::span<const std::string_view> plant_names() noexcept;
// Throws std::invalid_argument for an unknown name, listing the allowed names.
const PlantEntry& find_plant(std::string_view name);
// The entry that made this plant (matched by Plant::name()); throws like find_plant.
const PlantEntry& entry_of(const Plant& plant);

// The controller called `controller` of the entry (empty: its default). Throws
// std::invalid_argument for a name the entry does not have, listing the ones it has.
const ControllerEntry& find_controller(const PlantEntry& entry, std::string_view controller);
// find_controller(entry_of(plant), controller).make(plant, control_period_s).
std::unique_ptr<fw::Controller> make_reference_controller(const Plant& plant,
                                                          double control_period_s = 0.0,
                                                          std::string_view controller = {});
// The robot's corrected controller's configuration as `lqr` builds it from this robot's ports and
// parameters (control_period_s 0: its own 10 ms), for a caller that changes one setting (e.g. the
// voltage limit). Throws std::invalid_argument if plant is not a two_wheeled_robot.
fw::RobotLqrControllerConfig robot_lqr_controller_config(const Plant& plant,
                                                         double control_period_s = 0.0);
// Every controller name of every plant, for CLI choices ("lqr", "paper", ...; no repeats).
std::span<const std::string_view> controller_names() noexcept;
// The --controller help text: each plant's controllers, the default first, with their summaries.
std::string describe_controllers();
// plant_names() and controller_names() as owning strings: the --plant and --controller choices
// of every tool (CLI::IsMember takes owning strings), built in one place.
std::vector<std::string> plant_choices();
std::vector<std::string> controller_choices();

// find_plant(name).make(toml_file), but an unknown name throws ConfigError(file, "plant", ...)
// listing the allowed names.
std::unique_ptr<Plant> make_plant(std::string_view name, const std::filesystem::path& toml_file);

// Finds config/plants/<entry.default_preset>: in the working directory, then beside the build tree
// or the installed binary (<prefix>/bin/../share/hil-rig/plants/). Throws std::runtime_error
// naming the places it looked and the option (--plant-config) that gives one.
std::filesystem::path find_default_preset(const PlantEntry& entry);

// link::port_table_hash of the plant's tables under the entry's id.
uint32_t port_table_hash(const PlantEntry& entry, const Plant& plant) noexcept;

}  // namespace hil::plant
