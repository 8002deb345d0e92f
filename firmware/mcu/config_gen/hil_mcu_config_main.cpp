// hil-mcu-config: writes the C++ header that configures a Cortex-M image (firmware/mcu) exactly
// as hil-fw configures itself: the plant registry makes the plant's reference controller from
// the preset, and its configuration is written out field by field as constexpr initialisers
// (doubles as hexadecimal literals, so bit for bit), with the plant id and the port table hash
// the rig checks in the DUT's heartbeat. Run by the build; tests/firmware checks that the
// header's configuration equals the registry's.
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <span>
#include <sstream>
#include <string>

#include "hil/fw/cart_pendulum_controller.hpp"
#include "hil/fw/robot_balance_controller.hpp"
#include "hil/fw/robot_lqr_controller.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/fw/rwp_swing_up_controller.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/exit_for_exception.hpp"
#include "hil/rt/output_file.hpp"

namespace {

// "{.name = value, ...}" with exact values.
class Initialiser {
 public:
  Initialiser& add(const char* name, double v) {
    std::array<char, 40> text{};
    std::snprintf(text.data(), text.size(), "%a", v);
    return raw(name, text.data());
  }
  Initialiser& add(const char* name, int32_t v) { return raw(name, std::to_string(v)); }
  Initialiser& add(const char* name, std::size_t v) { return raw(name, std::to_string(v) + "u"); }
  Initialiser& add(const char* name, bool v) { return raw(name, v ? "true" : "false"); }
  template <std::size_t N>
  Initialiser& add(const char* name, const std::array<double, N>& v) {
    Initialiser list(false);
    for (const double x : v) list.add(nullptr, x);
    return raw(name, list.str());
  }
  Initialiser& raw(const char* name, const std::string& value) {
    out_ << (first_ ? "" : ", ") << (name && designated_ ? std::string(".") + name + " = " : "")
         << value;
    first_ = false;
    return *this;
  }
  std::string str() const { return "{" + out_.str() + "}"; }
  explicit Initialiser(bool designated = true) : designated_(designated) {}

 private:
  std::ostringstream out_;
  bool first_ = true;
  bool designated_;
};

std::string init(const hil::fw::RwpControllerConfig& c) {
  return Initialiser()
      .add("pendulum_counts_per_rev", c.pendulum_counts_per_rev)
      .add("motor_counts_per_rev", c.motor_counts_per_rev)
      .add("gear_ratio", c.gear_ratio)
      .add("control_period_s", c.control_period_s)
      .add("gain_K", c.gain_K)
      .add("max_duty", c.max_duty)
      .add("velocity_filter_hz", c.velocity_filter_hz)
      .add("wheel_speed_absolute", c.wheel_speed_absolute)
      .str();
}
std::string init(const hil::fw::RwpSwingUpConfig& c) {
  return Initialiser()
      .raw("lqr", init(c.lqr))
      .add("pendulum_inertia_kgm2", c.pendulum_inertia_kgm2)
      .add("gravity_torque_Nm", c.gravity_torque_Nm)
      .add("pump_gain", c.pump_gain)
      .add("catch_angle_rad", c.catch_angle_rad)
      .add("release_angle_rad", c.release_angle_rad)
      .str();
}
std::string init(const hil::fw::CartPendulumControllerConfig& c) {
  return Initialiser()
      .add("adc_max_code", c.adc_max_code)
      .add("position_at_zero_m", c.position_at_zero_m)
      .add("position_at_full_m", c.position_at_full_m)
      .add("angle_at_zero_rad", c.angle_at_zero_rad)
      .add("angle_at_full_rad", c.angle_at_full_rad)
      .add("control_period_s", c.control_period_s)
      .add("gain_K", c.gain_K)
      .add("velocity_filter_hz", c.velocity_filter_hz)
      .add("max_output", c.max_output)
      .str();
}
std::string init(const hil::fw::ComplementaryFilterConfig& c) {
  return Initialiser()
      .add("gyro_weight", c.gyro_weight)
      .add("gyro_lsb_per_dps", c.gyro_lsb_per_dps)
      .add("dt_s", c.dt_s)
      .add("gyro_sign", c.gyro_sign)
      .str();
}
std::string init(const hil::fw::TustinPidConfig& c) {
  return Initialiser()
      .add("kp", c.kp)
      .add("ki", c.ki)
      .add("kd", c.kd)
      .add("sample_time_s", c.sample_time_s)
      .str();
}
std::string init(const hil::fw::RobotBalanceControllerConfig& c) {
  return Initialiser()
      .raw("filter", init(c.filter))
      .raw("pid", init(c.pid))
      .add("max_voltage_V", c.max_voltage_V)
      .add("battery_adc_max_code", c.battery_adc_max_code)
      .add("battery_V_at_full", c.battery_V_at_full)
      .add("accel_x_port", c.accel_x_port)
      .add("accel_z_port", c.accel_z_port)
      .add("gyro_y_port", c.gyro_y_port)
      .add("battery_port", c.battery_port)
      .str();
}
std::string init(const hil::fw::RobotLqrControllerConfig& c) {
  return Initialiser()
      .raw("filter", init(c.filter))
      .add("sample_time_s", c.sample_time_s)
      .add("gains_V", c.gains_V)
      .add("max_voltage_V", c.max_voltage_V)
      .add("wheel_rad_per_count", c.wheel_rad_per_count)
      .add("battery_adc_max_code", c.battery_adc_max_code)
      .add("battery_V_at_full", c.battery_V_at_full)
      .add("left_wheel_port", c.left_wheel_port)
      .add("right_wheel_port", c.right_wheel_port)
      .add("accel_x_port", c.accel_x_port)
      .add("accel_z_port", c.accel_z_port)
      .add("gyro_y_port", c.gyro_y_port)
      .add("battery_port", c.battery_port)
      .str();
}

struct ControllerSource {
  const char* header;
  const char* type;
  const char* config_type;
  std::string initialiser;
};

// The controller's C++ type and its configuration; one case per reference controller class.
ControllerSource describe(const hil::fw::Controller& c) {
  using namespace hil::fw;
  if (const auto* p = dynamic_cast<const RwpLqrController*>(&c))
    return {"rwp_lqr_controller", "RwpLqrController", "RwpControllerConfig", init(p->config())};
  if (const auto* p = dynamic_cast<const RwpSwingUpController*>(&c))
    return {"rwp_swing_up_controller", "RwpSwingUpController", "RwpSwingUpConfig",
            init(p->config())};
  if (const auto* p = dynamic_cast<const CartPendulumController*>(&c))
    return {"cart_pendulum_controller", "CartPendulumController", "CartPendulumControllerConfig",
            init(p->config())};
  if (const auto* p = dynamic_cast<const RobotBalanceController*>(&c))
    return {"robot_balance_controller", "RobotBalanceController", "RobotBalanceControllerConfig",
            init(p->config())};
  if (const auto* p = dynamic_cast<const RobotLqrController*>(&c))
    return {"robot_lqr_controller", "RobotLqrController", "RobotLqrControllerConfig",
            init(p->config())};
  throw std::runtime_error("hil-mcu-config: controller " + std::string(c.name()) +
                           " has no MCU configuration writer (add one here)");
}

struct Options {
  std::string image;
  std::string plant = "rwp";
  std::string controller;
  std::string plant_config;
  std::string out;
};

std::string header_text(const Options& opt) {
  const auto& entry = hil::plant::find_plant(opt.plant);
  const std::filesystem::path preset = opt.plant_config.empty()
                                           ? hil::plant::find_default_preset(entry)
                                           : std::filesystem::path(opt.plant_config);
  const auto plant = hil::plant::make_plant(entry.name, preset);
  const auto controller = hil::plant::find_controller(entry, opt.controller).make(*plant, 0.0);
  const ControllerSource src = describe(*controller);
  std::array<char, 16> hash{};
  std::snprintf(hash.data(), hash.size(), "0x%08xu", hil::plant::port_table_hash(entry, *plant));
  std::ostringstream h;
  h << "#pragma once\n"
    << "// Generated by hil-mcu-config for the image \"" << opt.image << "\": plant " << entry.name
    << ", controller " << controller->name() << ", from " << preset.filename().string()
    << ". Do not edit.\n"
    << "#include <cstdint>\n\n#include \"hil/fw/" << src.header << ".hpp\"\n"
    << "#include \"hil/link/ports.hpp\"\n\n"
    << "#ifndef HIL_MCU_SENSOR_TRIGGER\n#define HIL_MCU_SENSOR_TRIGGER 0\n#endif\n\n"
    << "// constexpr, not inline: internal linkage, so that tests/firmware can compile several\n"
    << "// images' headers into one program.\n"
    << "namespace hil::mcu::image {\n"
    << "constexpr const char* kImageName = \"" << opt.image << "\";\n"
    << "constexpr auto kPlantId = static_cast<hil::link::PlantId>(" << static_cast<int>(entry.id)
    << ");\n"
    << "constexpr uint32_t kPortTableHash = " << hash.data() << ";\n"
    << "// 1: control on every sensor frame (the *_sensor_trigger images); 0: on the control "
       "timer.\n"
    << "constexpr bool kSensorTrigger = HIL_MCU_SENSOR_TRIGGER != 0;\n"
    << "using Controller = hil::fw::" << src.type << ";\n"
    << "constexpr hil::fw::" << src.config_type << " kControllerConfig = " << src.initialiser
    << ";\n"
    << "}  // namespace hil::mcu::image\n";
  return h.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-mcu-config: the C++ header that configures a Cortex-M image from a preset"};
  app.option_defaults()->always_capture_default();
  Options opt;
  app.add_option("--image", opt.image, "the image's name (written into the header)")->required();
  app.add_option("--plant", opt.plant, "plant whose reference controller the image runs")
      ->check(CLI::IsMember(hil::plant::plant_choices()));
  app.add_option("--controller", opt.controller, "reference controller (default: the plant's)")
      ->check(CLI::IsMember(hil::plant::controller_choices()));
  app.add_option("--plant-config", opt.plant_config,
                 "plant TOML (default config/plants/<plant>.toml)");
  app.add_option("--out", opt.out, "the header to write")->required();
  app.footer(hil::rt::exit_code_table());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? hil::rt::kExitOk : hil::rt::kExitUsage;
  }
  try {
    const std::string text = header_text(opt);
    hil::rt::OutputFile out("--out", opt.out);
    out.stream() << text;
    out.close();
    return hil::rt::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-mcu-config: %s\n", e.what());
    return hil::rt::exit_code_for(e);
  }
}
