// TOML presets: the shipped files load, and every kind of bad input is reported with the file,
// the key and the allowed range.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hil/plant/cart_pendulum_config.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/plant/rwp_config.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kSourceDir{HIL_SOURCE_DIR};
const std::filesystem::path kRwpPreset = kSourceDir / "config/plants/rwp.toml";
const std::filesystem::path kSimplifiedPreset =
    kSourceDir / "config/plants/rwp_paper_simplified.toml";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the shipped preset with one textual edit into a per-test temporary file.
class RwpConfigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("hil_plant_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& text) const {
    const auto path = dir_ / "preset.toml";
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path edited(const std::string& from, const std::string& to) const {
    std::string text = read_text(kRwpPreset);
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "preset no longer contains: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return write(text);
  }
  // The message load_rwp_params throws for path, or "" if it loads.
  static std::string load_error(const std::filesystem::path& path) {
    try {
      load_rwp_params(path);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;
};

TEST(RwpPresets, PhysicalPresetIsThePaperTables) {
  const RwpParams p = load_rwp_params(kRwpPreset);
  const RwpParams paper;  // defaults = Tables 1-2
  EXPECT_EQ(p.pendulum_mass_kg, paper.pendulum_mass_kg);
  EXPECT_EQ(p.motor_mass_kg, paper.motor_mass_kg);
  EXPECT_EQ(p.wheel_mass_kg, paper.wheel_mass_kg);
  EXPECT_EQ(p.pendulum_inertia_kgm2, paper.pendulum_inertia_kgm2);
  EXPECT_EQ(p.wheel_inertia_kgm2, paper.wheel_inertia_kgm2);
  EXPECT_EQ(p.pivot_friction_Nms, paper.pivot_friction_Nms);
  EXPECT_EQ(p.motor_friction_Nms, paper.motor_friction_Nms);
  EXPECT_EQ(p.com_distance_m, paper.com_distance_m);
  EXPECT_EQ(p.gravity_m_s2, paper.gravity_m_s2);
  EXPECT_EQ(p.armature_resistance_ohm, paper.armature_resistance_ohm);
  EXPECT_EQ(p.back_emf_V_s, paper.back_emf_V_s);
  EXPECT_EQ(p.torque_constant_Nm_A, paper.torque_constant_Nm_A);
  EXPECT_EQ(p.gear_ratio, paper.gear_ratio);
  EXPECT_TRUE(p.motor_speed_relative);
  EXPECT_EQ(p.hbridge.supply_V, 24.0);
  EXPECT_EQ(p.hbridge.max_duty, 1.0);
  EXPECT_EQ(p.hbridge.zero_mode, HBridgeParams::ZeroDutyMode::kBrake);
  EXPECT_EQ(p.pendulum_encoder.counts_per_rev, 8192);
  EXPECT_EQ(p.motor_encoder.counts_per_rev, 2048);
  EXPECT_EQ(p.rate_hz, 10000.0);
  EXPECT_EQ(p.initial_state[0], 0.0872665);  // 5 degrees
  EXPECT_NEAR(p.initial_state[0], 5.0 * 3.14159265358979 / 180.0, 1e-7);
  EXPECT_EQ(p.initial_state[1], 0.0);
  EXPECT_EQ(p.initial_state[2], 0.0);
  EXPECT_EQ(p.initial_state[3], 0.0);
}

TEST(RwpPresets, SimplifiedPresetDiffersOnlyInMotorSpeed) {
  const RwpParams physical = load_rwp_params(kRwpPreset);
  RwpParams simplified = load_rwp_params(kSimplifiedPreset);
  EXPECT_FALSE(simplified.motor_speed_relative);
  simplified.motor_speed_relative = true;
  // Same parameters otherwise: identical trajectories.
  ReactionWheelPendulum a{physical}, b{simplified};
  a.set_actuators(std::array<double, 1>{0.4});
  b.set_actuators(std::array<double, 1>{0.4});
  for (int k = 0; k < 1000; ++k) {
    a.step(1e-4);
    b.step(1e-4);
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(a.state()[i], b.state()[i]);
}

TEST(RwpPresets, MakePlantBuildsTheRwp) {
  const auto plant = make_plant("rwp", kRwpPreset);
  ASSERT_NE(plant, nullptr);
  EXPECT_EQ(plant->name(), "rwp");
  EXPECT_EQ(plant->state()[0], 0.0872665);
  EXPECT_DOUBLE_EQ(plant->nominal_step_s(), 1e-4);
  ASSERT_EQ(plant_names().size(), 3U);
  EXPECT_EQ(plant_names()[0], "rwp");
}

TEST(RwpPresets, MakePlantRejectsUnknownNames) {
  try {
    make_plant("cart_pole", kRwpPreset);
    FAIL() << "unknown plant accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              kRwpPreset.string() +
                  ": plant = \"cart_pole\": unknown plant name; allowed \"rwp\", "
                  "\"cart_pendulum\", \"two_wheeled_robot\"");
    EXPECT_EQ(e.key(), "plant");
  }
}

TEST_F(RwpConfigFile, OutOfRange) {
  const auto path = edited("armature_resistance_ohm = 21.0", "armature_resistance_ohm = -3");
  EXPECT_EQ(
      load_error(path),
      path.string() + ": motor.armature_resistance_ohm = -3: out of range; allowed (0, 10000]");
  try {
    load_rwp_params(path);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.key(), "motor.armature_resistance_ohm");
  }
}

TEST_F(RwpConfigFile, OutOfRangeFloatAndNan) {
  EXPECT_EQ(load_error(edited("max_duty = 1.0", "max_duty = 1.5")),
            dir_.string() + "/preset.toml: hbridge.max_duty = 1.5: out of range; allowed (0, 1]");
  EXPECT_EQ(load_error(edited("gravity_m_s2 = 9.82", "gravity_m_s2 = nan")),
            dir_.string() +
                "/preset.toml: environment.gravity_m_s2 = nan: out of range; allowed [0, 100]");
  EXPECT_EQ(
      load_error(edited("rate_hz = 10000", "rate_hz = 5e6")),
      dir_.string() + "/preset.toml: simulation.rate_hz = 5e6: out of range; allowed [100, 1e6]");
  EXPECT_EQ(
      load_error(edited("motor_counts_per_rev = 2048", "motor_counts_per_rev = 0")),
      dir_.string() +
          "/preset.toml: encoders.motor_counts_per_rev = 0: out of range; allowed [1, 16777216]");
}

// A dead time longer than a PWM period loads as a ConfigError naming the key, like the cart's and
// the robot's (it used to load, then the H-bridge threw naming neither file nor key).
TEST_F(RwpConfigFile, DeadTimeLongerThanAPwmPeriodNamesTheKey) {
  const auto path = edited("max_duty = 1.0", "max_duty = 1.0\ndead_time_s = 0.0001");
  EXPECT_EQ(load_error(path), path.string() +
                                  ": hbridge.dead_time_s = 0.0001: longer than a PWM period; "
                                  "allowed < 1 / pwm_frequency_hz");
  EXPECT_EQ(load_error(edited("max_duty = 1.0", "max_duty = 1.0\ndead_time_s = 0.00001")), "");
}

TEST_F(RwpConfigFile, UnknownKeyIsATypoNotADefault) {
  const auto path = edited("pivot_friction_Nms = 0.0012", "pivot_fricton_Nms = 0.0012");
  EXPECT_EQ(load_error(path),
            path.string() +
                ": pendulum.pivot_fricton_Nms: unknown key; allowed keys in [pendulum]: mass_kg, "
                "inertia_kgm2, com_distance_m, pivot_friction_Nms");
}

TEST_F(RwpConfigFile, UnknownSection) {
  const auto path = edited("[simulation]", "[simulaton]");
  EXPECT_EQ(load_error(path),
            path.string() +
                ": simulaton: unknown section; allowed [pendulum], [wheel], [motor], "
                "[backlash], [environment], [hbridge], [encoders], [simulation], [initial], "
                "description");
}

TEST_F(RwpConfigFile, WrongTypes) {
  EXPECT_EQ(load_error(edited("gear_ratio = 14", "gear_ratio = \"14\"")),
            dir_.string() +
                "/preset.toml: motor.gear_ratio = \"14\": wrong type (string); "
                "allowed number in (0, 1000]");
  EXPECT_EQ(
      load_error(edited("pendulum_counts_per_rev = 8192", "pendulum_counts_per_rev = 8192.0")),
      dir_.string() +
          "/preset.toml: encoders.pendulum_counts_per_rev = 8192.0: wrong type "
          "(float); allowed integer in [1, 16777216]");
  EXPECT_EQ(load_error(edited("speed_relative_to_body = true", "speed_relative_to_body = 1")),
            dir_.string() +
                "/preset.toml: motor.speed_relative_to_body = 1: wrong type "
                "(integer); allowed boolean true | false");
  EXPECT_EQ(load_error(edited("zero_duty_mode = \"brake\"", "zero_duty_mode = \"float\"")),
            dir_.string() +
                "/preset.toml: hbridge.zero_duty_mode = \"float\": unknown value; "
                "allowed \"brake\" | \"coast\"");
  EXPECT_EQ(load_error(edited("supply_V = 24.0", "supply_V = [24.0]")),
            dir_.string() +
                "/preset.toml: hbridge.supply_V = <array>: wrong type (array); "
                "allowed number in (0, 1000]");
}

TEST_F(RwpConfigFile, SectionThatIsNotATable) {
  const auto path = edited("[environment]\ngravity_m_s2 = 9.82\n", "");
  std::string text = read_text(path);
  text.insert(0, "environment = 9.82\n");
  EXPECT_EQ(
      load_error(write(text)),
      path.string() + ": environment = 9.82: wrong type (float); allowed table [environment]");
}

TEST_F(RwpConfigFile, MissingRequiredKey) {
  const auto path = edited("inertia_kgm2 = 16.28e-4", "");
  EXPECT_EQ(load_error(path),
            path.string() + ": wheel.inertia_kgm2: missing required key; allowed (0, 100]");
}

TEST_F(RwpConfigFile, MissingOptionalKeysTakeDocumentedDefaults) {
  std::string text = read_text(kRwpPreset);
  // Keep only the required physics: drop the optional sections wholesale.
  for (const char* section :
       {"[environment]", "[hbridge]", "[encoders]", "[simulation]", "[initial]"}) {
    const auto start = text.find(section);
    ASSERT_NE(start, std::string::npos);
    const auto end = text.find("\n[", start + 1);
    text.erase(start, end == std::string::npos ? std::string::npos : end - start + 1);
  }
  const auto speed = text.find("speed_relative_to_body = true");
  ASSERT_NE(speed, std::string::npos);
  text.erase(speed, text.find('\n', speed) - speed);
  const RwpParams p = load_rwp_params(write(text));
  const RwpParams defaults;
  EXPECT_EQ(p.gravity_m_s2, defaults.gravity_m_s2);
  EXPECT_EQ(p.hbridge.supply_V, 24.0);
  EXPECT_EQ(p.hbridge.zero_mode, HBridgeParams::ZeroDutyMode::kBrake);
  EXPECT_EQ(p.pendulum_encoder.counts_per_rev, 8192);
  EXPECT_EQ(p.rate_hz, 10000.0);
  EXPECT_TRUE(p.motor_speed_relative);
  EXPECT_EQ(p.initial_state[0], 0.0);
}

TEST_F(RwpConfigFile, SyntaxErrorNamesTheLine) {
  const std::string text = read_text(kRwpPreset);
  const auto at = text.find("gear_ratio = 14");
  ASSERT_NE(at, std::string::npos);
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  const auto path = edited("gear_ratio = 14", "gear_ratio = = 14");
  const std::string message = load_error(path);
  const std::string expected_start = path.string() + ": line " + std::to_string(line) + ", column ";
  EXPECT_EQ(message.substr(0, expected_start.size()), expected_start) << message;
  EXPECT_NE(message.find("TOML syntax error: "), std::string::npos) << message;
}

TEST_F(RwpConfigFile, MissingFile) {
  const auto path = dir_ / "does_not_exist.toml";
  EXPECT_EQ(load_error(path),
            path.string() + ": cannot open file: does not exist; allowed a readable TOML file");
  EXPECT_EQ(load_error(dir_),
            dir_.string() + ": cannot open file: not a regular file; allowed a readable TOML file");
}

// Cells of a markdown table row, split on unescaped '|', trimmed, "\\|" unescaped, backticks
// dropped.
std::vector<std::string> table_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (row[i] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else if (row[i] != '`') {
      cell += row[i];
    }
  }
  cells.push_back(cell);
  for (auto& c : cells) {
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
  }
  return cells;
}

// docs/config.md documents every key with its range and default; this keeps it from drifting.
TEST(RwpConfigDocs, EveryKeyIsDocumentedWithRangeAndDefault) {
  const std::string doc = read_text(kSourceDir / "docs/config.md");
  ASSERT_FALSE(doc.empty());
  // Each plant's table follows its own heading, so equal key names of different plants are told
  // apart.
  const std::vector<std::pair<std::string, std::vector<ConfigKeyInfo>>> plants = {
      {"## Reaction-wheel pendulum (`rwp`)", rwp_config_keys()},
      {"## Bytronics cart-pendulum (`cart_pendulum`)", cart_pendulum_config_keys()},
      {"## Two-wheeled robot (`two_wheeled_robot`)", two_wheeled_robot_config_keys()},
  };
  for (const auto& [heading, keys] : plants) {
    const auto section = doc.find(heading);
    ASSERT_NE(section, std::string::npos) << heading;
    for (const auto& key : keys) {
      const auto at = doc.find("| `" + key.path + "` |", section);
      ASSERT_NE(at, std::string::npos) << key.path << " is not documented";
      const std::string row = doc.substr(at, doc.find('\n', at) - at);
      // | key | type | unit | allowed | default | meaning |
      const auto cells = table_cells(row);
      ASSERT_EQ(cells.size(), 8U) << row;
      EXPECT_EQ(cells[1], key.path);
      EXPECT_EQ(cells[4], key.allowed) << row;
      EXPECT_EQ(cells[5], key.required ? "required" : key.default_value) << row;
    }
  }
}

// Issue 15 (fuzzing): inputs that broke a header-only toml++ 3.3.0 with assertions; with the
// shipped library they are a syntax error naming the preset file.
TEST_F(RwpConfigFile, InputsThatBrokeHeaderOnlyTomlPlusPlusNameTheFile) {
  for (const std::string& text : {std::string("\xCA\xA4"), std::string("[\n")}) {
    const auto path = write(text);
    const std::string e = load_error(path);
    EXPECT_EQ(e.rfind(path.string() + ": line 1, column ", 0), 0u) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace hil::plant
