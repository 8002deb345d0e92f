#include "hil/plant/registry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "hil/fw/cart_pendulum_controller.hpp"
#include "hil/fw/robot_balance_controller.hpp"
#include "hil/fw/robot_lqr_controller.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/fw/rwp_swing_up_controller.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/cart_pendulum_config.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/rwp_config.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"
#include "hil/rt/angle.hpp"
#include "hil/rt/config_error.hpp"

namespace hil::plant {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kHalfDegree_rad = 0.5 / kRadToDeg;  // the pendulums' balance threshold
// The robot's: its wheel encoders' 1 deg quantum keeps the corrected controller in a lean cycle of
// up to about 0.5 deg (0.514 deg seen over a pty), so 0.5 deg would judge the quantum, not balance.
constexpr double kOneDegree_rad = 1.0 / kRadToDeg;

// Each entry's plant type; a plant another entry made is a programming error of the caller.
template <class P>
const P& as(const Plant& plant) {
  const auto* p = dynamic_cast<const P*>(&plant);
  if (p == nullptr) {
    throw std::invalid_argument("registry: plant \"" + std::string(plant.name()) +
                                "\" is not the one this entry makes");
  }
  return *p;
}

// A preset the loader accepted must build; if the plant's constructor still refuses it (a check the
// loader lacks), the error names the file like every other configuration error (issue 15).
template <class P, class Params>
std::unique_ptr<Plant> build(const std::filesystem::path& file, const Params& params) {
  try {
    return std::make_unique<P>(params);
  } catch (const std::invalid_argument& e) {
    throw rt::ConfigError(file.string(), "",
                          file.string() + ": the plant cannot be built from it: " + e.what());
  }
}

// --- rwp ---------------------------------------------------------------------------------------
std::unique_ptr<Plant> make_rwp(const std::filesystem::path& file) {
  return build<ReactionWheelPendulum>(file, load_rwp_params(file));
}
fw::RwpControllerConfig rwp_lqr_config(const ReactionWheelPendulum& p, double period_s) {
  fw::RwpControllerConfig c;
  c.pendulum_counts_per_rev = p.pendulum_encoder().decoded_counts_per_rev();
  c.motor_counts_per_rev = p.motor_encoder().decoded_counts_per_rev();
  c.gear_ratio = p.params().gear_ratio;
  if (period_s > 0.0) c.control_period_s = period_s;
  return c;
}
std::unique_ptr<fw::Controller> rwp_controller(const Plant& plant, double period_s) {
  return std::make_unique<fw::RwpLqrController>(
      rwp_lqr_config(as<ReactionWheelPendulum>(plant), period_s));
}
std::unique_ptr<fw::Controller> rwp_swing_up_controller(const Plant& plant, double period_s) {
  const auto& p = as<ReactionWheelPendulum>(plant);
  fw::RwpSwingUpConfig c;
  c.lqr = rwp_lqr_config(p, period_s);
  c.pendulum_inertia_kgm2 = p.params().pendulum_inertia_kgm2;
  c.gravity_torque_Nm =
      p.params().total_mass_kg() * p.params().gravity_m_s2 * p.params().com_distance_m;
  return std::make_unique<fw::RwpSwingUpController>(c);
}
// theta wrapped to [-pi, pi): a pendulum that fell and came round is upright again.
double rwp_angle_rad(const Plant& plant) noexcept {
  return rt::wrap_angle_rad(plant.state()[ReactionWheelPendulum::kTheta]);
}

// --- cart_pendulum -----------------------------------------------------------------------------
std::unique_ptr<Plant> make_cart(const std::filesystem::path& file) {
  return build<CartPendulum>(file, load_cart_pendulum_params(file));
}
std::unique_ptr<fw::Controller> cart_controller(const Plant& plant, double period_s) {
  const auto& p = as<CartPendulum>(plant);
  fw::CartPendulumControllerConfig c;
  c.adc_max_code = p.position_adc().max_code();
  c.position_at_zero_m = p.params().position_adc.value_at_zero;
  c.position_at_full_m = p.params().position_adc.value_at_full;
  c.angle_at_zero_rad = p.params().angle_adc.value_at_zero;
  c.angle_at_full_rad = p.params().angle_adc.value_at_full;
  if (period_s > 0.0) c.control_period_s = period_s;
  return std::make_unique<fw::CartPendulumController>(c);
}
// theta between the stops (+-30 deg by default), so no wrap.
double cart_angle_rad(const Plant& plant) noexcept {
  return plant.state()[CartPendulum::kTheta];
}

// --- two_wheeled_robot -------------------------------------------------------------------------
std::unique_ptr<Plant> make_robot(const std::filesystem::path& file) {
  return build<TwoWheeledRobot>(file, load_two_wheeled_robot_params(file));
}
// What both robot controllers read: the IMU's gyro scale, the battery ADC and the port indices.
template <class RobotControllerConfig>
void set_imu_and_battery(RobotControllerConfig& c, const TwoWheeledRobot& p) {
  c.filter.gyro_lsb_per_dps = p.imu().gyro_lsb_per_rad_s() * (std::numbers::pi / 180.0);
  c.battery_adc_max_code = p.battery_adc().max_code();
  c.battery_V_at_full = p.params().battery_adc.value_at_full;
  c.accel_x_port = TwoWheeledRobot::kAccelX;
  c.accel_z_port = TwoWheeledRobot::kAccelZ;
  c.gyro_y_port = TwoWheeledRobot::kGyroY;
  c.battery_port = TwoWheeledRobot::kBatteryAdc;
}
// The paper's controller: complementary filter + the Tustin PID of eq. 71, clamped to 6 V.
std::unique_ptr<fw::Controller> robot_paper_controller(const Plant& plant, double period_s) {
  const auto& p = as<TwoWheeledRobot>(plant);
  fw::RobotBalanceControllerConfig c;
  set_imu_and_battery(c, p);
  if (period_s > 0.0) {
    c.filter.dt_s = period_s;
    c.pid.sample_time_s = period_s;
  }
  return std::make_unique<fw::RobotBalanceController>(c);
}
// The corrected controller: discrete LQR on the filter, the gyro and the wheel encoders.
std::unique_ptr<fw::Controller> robot_lqr_controller(const Plant& plant, double period_s) {
  return std::make_unique<fw::RobotLqrController>(robot_lqr_controller_config(plant, period_s));
}
// The wheels' travel over the floor: theta r.
double robot_wheel_travel_m(const Plant& plant) noexcept {
  const auto& p = static_cast<const TwoWheeledRobot&>(plant);
  return p.state()[TwoWheeledRobot::kTheta] * p.params().wheel_radius_m;
}
// psi, unwrapped (a robot that fell keeps its large pitch).
double robot_pitch_rad(const Plant& plant) noexcept {
  return plant.state()[TwoWheeledRobot::kPsi];
}

double cart_position_m(const Plant& plant) noexcept {
  return plant.state()[CartPendulum::kX];
}
double cart_end_stop_hits(const Plant& plant) noexcept {
  return static_cast<double>(static_cast<const CartPendulum&>(plant).impact_count());
}
const std::array<ReportedQuantity, 2> kCartReported = {{
    {"cart_position_m", "cart position from the centre", "m", &cart_position_m, false},
    {"end_stop_hits", "end-stop hits (cart travel and pendulum stops)", "", &cart_end_stop_hits,
     true},
}};
const std::array<ReportedQuantity, 1> kRobotReported = {{
    {"wheel_travel_m", "wheel travel over the floor", "m", &robot_wheel_travel_m, false},
}};

const std::array<ControllerEntry, 2> kRwpControllers = {{
    {"lqr", "the published LQR (seed 000)", &rwp_controller},
    {"swing_up", "from hanging: energy pumping with the wheel, then the LQR within 20 deg",
     &rwp_swing_up_controller},
}};
const std::array<ControllerEntry, 1> kCartControllers = {{
    {"state_feedback", "state feedback on the potentiometer ADC codes through the servo drive",
     &cart_controller},
}};
const std::array<ControllerEntry, 2> kRobotControllers = {{
    {"lqr", "corrected: discrete LQR on filter, gyro and encoders, up to the full battery",
     &robot_lqr_controller},
    {"paper", "the paper's: complementary filter + Tustin PID (eq. 71), 6 V; falls on motor 2",
     &robot_paper_controller},
}};

const std::array<PlantEntry, 3> kEntries = {{
    {"rwp",
     link::PlantId::kReactionWheelPendulum,
     "rwp.toml",
     &make_rwp,
     kRwpControllers,
     {"pendulum angle from upright", "rad", &rwp_angle_rad, kHalfDegree_rad, "deg", kRadToDeg},
     {},
     ReactionWheelPendulum::kTheta},
    {"cart_pendulum",
     link::PlantId::kCartPendulum,
     "cart_pendulum.toml",
     &make_cart,
     kCartControllers,
     {"pendulum angle from upright", "rad", &cart_angle_rad, kHalfDegree_rad, "deg", kRadToDeg},
     kCartReported,
     CartPendulum::kTheta},
    {"two_wheeled_robot",
     link::PlantId::kTwoWheeledRobot,
     "two_wheeled_robot.toml",
     &make_robot,
     kRobotControllers,
     {"body pitch from upright", "rad", &robot_pitch_rad, kOneDegree_rad, "deg", kRadToDeg},
     kRobotReported,
     TwoWheeledRobot::kPsi},
}};
// The names, in the entries' order (built once from them: no second list to keep in step).
const std::array<std::string_view, kEntries.size()> kNames = [] {
  std::array<std::string_view, kEntries.size()> names{};
  for (std::size_t i = 0; i < kEntries.size(); ++i) names[i] = kEntries[i].name;
  return names;
}();

// Every controller name once, in the entries' order.
const std::vector<std::string_view> kControllerNames = [] {
  std::vector<std::string_view> names;
  for (const auto& e : kEntries) {
    for (const auto& c : e.controllers) {
      if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
    }
  }
  return names;
}();

std::string allowed_names() {
  std::string allowed;
  for (const auto& e : kEntries) {
    allowed += (allowed.empty() ? "\"" : ", \"") + std::string(e.name) + "\"";
  }
  return allowed;
}

const PlantEntry* lookup(std::string_view name) noexcept {
  for (const auto& e : kEntries) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace

std::span<const PlantEntry> plant_registry() noexcept {
  return kEntries;
}

std::span<const std::string_view> plant_names() noexcept {
  return kNames;
}

std::span<const std::string_view> controller_names() noexcept {
  return kControllerNames;
}

fw::RobotLqrControllerConfig robot_lqr_controller_config(const Plant& plant,
                                                         double control_period_s) {
  const auto& p = as<TwoWheeledRobot>(plant);
  fw::RobotLqrControllerConfig c;
  set_imu_and_battery(c, p);
  if (control_period_s > 0.0) c.sample_time_s = control_period_s;
  c.wheel_rad_per_count = p.sensor_ports()[TwoWheeledRobot::kLeftEncoder].scale;
  c.left_wheel_port = TwoWheeledRobot::kLeftEncoder;
  c.right_wheel_port = TwoWheeledRobot::kRightEncoder;
  return c;
}

std::vector<std::string> plant_choices() {
  return {kNames.begin(), kNames.end()};
}

std::vector<std::string> controller_choices() {
  return {kControllerNames.begin(), kControllerNames.end()};
}

std::string describe_controllers() {
  std::string text = "reference controller of the plant (default: its first):";
  for (const auto& e : kEntries) {
    text += "\n  " + std::string(e.name) + ":";
    for (const auto& c : e.controllers) {
      text += "\n    " + std::string(c.name) + ": " + std::string(c.summary);
    }
  }
  return text;
}

const PlantEntry& find_plant(std::string_view name) {
  if (const auto* e = lookup(name)) return *e;
  throw std::invalid_argument("plant \"" + std::string(name) + "\": unknown plant name; allowed " +
                              allowed_names());
}

const PlantEntry& entry_of(const Plant& plant) {
  return find_plant(plant.name());
}

const ControllerEntry& find_controller(const PlantEntry& entry, std::string_view controller) {
  if (controller.empty()) return entry.controllers.front();
  std::string allowed;
  for (const auto& c : entry.controllers) {
    if (c.name == controller) return c;
    allowed += (allowed.empty() ? "\"" : ", \"") + std::string(c.name) + "\"";
  }
  throw std::invalid_argument("--controller " + std::string(controller) + ": plant \"" +
                              std::string(entry.name) + "\" has no such controller; allowed " +
                              allowed);
}

std::unique_ptr<fw::Controller> make_reference_controller(const Plant& plant,
                                                          double control_period_s,
                                                          std::string_view controller) {
  return find_controller(entry_of(plant), controller).make(plant, control_period_s);
}

// A preset that another plant's loader accepts was given to the wrong plant (issue 13): the error
// says which plant it is for, on top of the key the loader named.
std::unique_ptr<Plant> make_plant(std::string_view name, const std::filesystem::path& toml_file) {
  const std::string file = toml_file.string();
  if (const auto* e = lookup(name)) {
    try {
      return e->make(toml_file);
    } catch (const ConfigError& err) {
      std::string text = std::string(err.what()) + " (loading it as a preset of plant \"" +
                         std::string(name) + "\")";
      for (const auto& other : kEntries) {
        if (&other == e) continue;
        try {
          (void)other.make(toml_file);
          text += "; it is a preset of plant \"" + std::string(other.name) + "\": give --plant " +
                  std::string(other.name);
          break;
        } catch (const std::exception&) {
          // not this one either
        }
      }
      throw ConfigError(err.file(), err.key(), text);
    }
  }
  throw ConfigError(file, "plant",
                    file + ": plant = \"" + std::string(name) + "\": unknown plant name; allowed " +
                        allowed_names());
}

std::filesystem::path find_default_preset(const PlantEntry& entry) {
  namespace fs = std::filesystem;
  const fs::path rel = fs::path("config") / "plants" / entry.default_preset;
  std::vector<fs::path> candidates{rel};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / ".." / rel);
    candidates.push_back(exe.parent_path() / ".." / "share" / "hil-rig" / "plants" /
                         entry.default_preset);
  }
  for (const auto& c : candidates) {
    if (fs::exists(c)) return fs::weakly_canonical(c);
  }
  throw std::runtime_error("no configuration for plant '" + std::string(entry.name) +
                           "': looked for " + rel.string() + " here and beside " + exe.string() +
                           "; give one with --plant-config");
}

uint32_t port_table_hash(const PlantEntry& entry, const Plant& plant) noexcept {
  return link::port_table_hash(entry.id, plant.sensor_ports(), plant.actuator_ports());
}

}  // namespace hil::plant
