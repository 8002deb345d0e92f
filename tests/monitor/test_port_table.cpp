// The port table (hil_ports): built from a plant's declared ports, validated on the monitor's side
// (it arrives over DDS: untrusted), kept per rig by RigDirectory.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "hil/link/ports.hpp"
#include "hil/monitor/csv_recorder.hpp"
#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_directory.hpp"
#include "hil/plant/registry.hpp"

namespace hil::monitor {
namespace {

using link::PortKind;

constexpr std::array<link::PortDescriptor, 2> kSensors = {{
    {"pendulum_angle", PortKind::kQuadratureCounts, 32, "rad", 0.0015, 0, 1, "from upright"},
    {"accel_x", PortKind::kImuRegister, 16, "m/s^2", 0.001, 0, -1, ""},
}};
constexpr std::array<link::PortDescriptor, 1> kActuators = {{
    {"motor_duty", PortKind::kPwmDuty, 16, "1", 1.0 / 32767, 0, 1, ""},
}};
constexpr std::array<std::string_view, 2> kStates = {"theta_rad", "theta_dot_rad_s"};

PortTableSample good(const char* rig = "main") {
  PortTableSample t = make_port_table("rwp", 0x1234, kStates, kSensors, kActuators);
  set_fixed(t.rig_name, rig);
  return t;
}

TEST(PortTable, MadeFromThePlantsPortsAndValid) {
  const PortTableSample t = good();
  EXPECT_EQ(validate(t), "");
  EXPECT_EQ(view(t.plant), "rwp");
  EXPECT_EQ(t.port_table_hash, 0x1234u);
  ASSERT_EQ(t.state_count, 2u);
  ASSERT_EQ(t.sensor_count, 2u);
  ASSERT_EQ(t.actuator_count, 1u);
  EXPECT_EQ(view(t.state_names[1]), "theta_dot_rad_s");
  EXPECT_EQ(view(t.sensors[1].name), "accel_x");
  EXPECT_EQ(view(t.sensors[1].unit), "m/s^2");
  EXPECT_EQ(t.sensors[1].kind, static_cast<uint8_t>(PortKind::kImuRegister));
  EXPECT_EQ(t.sensors[1].sign, -1);
  EXPECT_EQ(t.sensors[0].scale, 0.0015);
  EXPECT_EQ(view(t.actuators[0].name), "motor_duty");
  EXPECT_EQ(code_unit(t.sensors[0].kind), "count");
  EXPECT_EQ(code_unit(t.actuators[0].kind), "1");
  // The comment line of the CSV: no comma (a CSV reader sees one cell), every port named.
  const std::string d = describe(t);
  EXPECT_EQ(d.find(','), std::string::npos) << d;
  EXPECT_NE(d.find("rig=main plant=rwp hash=0x00001234 states=theta_rad;theta_dot_rad_s"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("sensors=pendulum_angle:1:rad:0.0015:0:1;accel_x:3:m/s^2:0.001:0:-1"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("actuators=motor_duty:4:1:"), std::string::npos) << d;
}

TEST(PortTable, MakeRejectsANameTheMonitorWouldReject) {
  const std::array<link::PortDescriptor, 1> bad = {
      {{"pendulum angle", PortKind::kAdcCode, 12, "rad", 1, 0, 1, ""}}};
  try {
    make_port_table("rwp", 1, kStates, bad, kActuators);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("plant rwp"), std::string::npos) << what;
    EXPECT_NE(what.find("'pendulum angle'"), std::string::npos) << what;
  }
}

// Each malformed table is rejected with what is wrong, naming the member and the allowed values.
TEST(PortTable, ValidateRejectsMalformedTables) {
  struct Case {
    const char* what;
    void (*spoil)(PortTableSample&);
    const char* expect;
  };
  const Case cases[] = {
      {"sensor count", [](PortTableSample& t) { t.sensor_count = 13; }, "allowed 0..8, 0..12"},
      {"state count", [](PortTableSample& t) { t.state_count = 9; }, "state_count 9"},
      {"judged state", [](PortTableSample& t) { t.judged_state = t.state_count; },
       "judged_state 2: allowed 0..1 (a state of the table)"},
      {"actuator count", [](PortTableSample& t) { t.actuator_count = 200; }, "actuator_count 200"},
      {"name chars", [](PortTableSample& t) { set_fixed(t.sensors[1].name, "a,b"); },
       "sensor 1 name 'a,b' has characters outside [A-Za-z0-9_]"},
      {"newline", [](PortTableSample& t) { set_fixed(t.state_names[0], "x\n"); }, "state 0 name"},
      {"empty name", [](PortTableSample& t) { t.actuators[0].name = {}; },
       "actuator 0 name is empty"},
      {"unit", [](PortTableSample& t) { set_fixed(t.sensors[0].unit, "r]ad"); },
       "'pendulum_angle' unit 'r]ad'"},
      {"kind", [](PortTableSample& t) { t.sensors[0].kind = 4; }, "kind 4: allowed 1..3"},
      {"actuator kind", [](PortTableSample& t) { t.actuators[0].kind = 1; }, "kind 1: allowed 4"},
      {"sign", [](PortTableSample& t) { t.sensors[0].sign = 0; }, "sign 0: allowed -1 or 1"},
      {"scale", [](PortTableSample& t) { t.sensors[0].scale = 0; }, "scale 0"},
      {"plant", [](PortTableSample& t) { set_fixed(t.plant, "rwp;rm"); }, "plant 'rwp;rm'"},
      {"rig", [](PortTableSample& t) { t.rig_name = {}; }, "rig_name is empty"},
      {"rig comma", [](PortTableSample& t) { set_fixed(t.rig_name, "a,b"); }, "rig_name 'a,b'"},
  };
  for (const Case& c : cases) {
    PortTableSample t = good();
    c.spoil(t);
    const std::string e = validate(t);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.what << ": " << e;
    EXPECT_NE(e.find("hil_ports"), std::string::npos) << c.what << ": " << e;
  }
  // Entries beyond the counts are not looked at.
  PortTableSample t = good();
  set_fixed(t.sensors[5].name, "not checked!");
  EXPECT_EQ(validate(t), "");
  set_fixed(t.rig_name, "bench-2.lab");  // rig names are free text, within reason
  EXPECT_EQ(validate(t), "");
}

TEST(PortTable, DirectoryKeepsTheValidTableAndCountsRejections) {
  RigDirectory dir("main");
  EXPECT_TRUE(dir.accept(good()));
  ASSERT_TRUE(dir.rig("main").ports.has_value());
  PortTableSample bad = good();
  bad.sensor_count = 40;
  bad.port_table_hash = 99;
  EXPECT_FALSE(dir.accept(bad));
  EXPECT_EQ(dir.rejected_port_tables(), 1u);
  EXPECT_NE(dir.last_rejection().find("sensor_count 40"), std::string::npos);
  EXPECT_EQ(dir.rig("main").ports->port_table_hash, 0x1234u);  // the previous table stays
  EXPECT_FALSE(dir.accept(good("other")));                     // not watched
  EXPECT_EQ(dir.rigs().count("other"), 0u);
  const auto j = dir.report_json();
  EXPECT_EQ(j["rejected_port_tables"], 1);
  EXPECT_EQ(j["rigs"]["main"]["ports"]["plant"], "rwp");
  EXPECT_EQ(j["rigs"]["main"]["ports"]["sensors"][0]["name"], "pendulum_angle");
  EXPECT_EQ(j["rigs"]["main"]["ports"]["sensors"][1]["unit"], "m/s^2");
}

// Every plant of the registry, from its default preset: the rig's table is valid (RigApp would
// refuse to start otherwise) and names every channel in the CSV header.
TEST(PortTable, EveryRegistryPlantsTableIsValidAndNamesItsColumns) {
  for (const plant::PlantEntry& entry : plant::plant_registry()) {
    const auto preset =
        std::filesystem::path(HIL_SOURCE_DIR) / "config" / "plants" / entry.default_preset;
    const auto plant = entry.make(preset);
    PortTableSample t =
        make_port_table(entry.name, plant::port_table_hash(entry, *plant), plant->state_names(),
                        plant->sensor_ports(), plant->actuator_ports(), entry.initial_angle_state);
    set_fixed(t.rig_name, "main");
    EXPECT_EQ(validate(t), "") << entry.name;
    EXPECT_EQ(t.judged_state, entry.initial_angle_state) << entry.name;
    EXPECT_TRUE(std::string(plant->state_names()[t.judged_state]).ends_with("_rad"))
        << entry.name;  // an angle: theta of the pendulums, psi of the robot
    EXPECT_EQ(t.sensor_count, plant->sensor_count()) << entry.name;
    EXPECT_EQ(t.actuator_count, plant->actuator_count()) << entry.name;
    const std::string header = CsvRecorder::header(t);
    for (const auto& p : plant->sensor_ports()) {
      EXPECT_NE(header.find("," + std::string(p.name) + "["), std::string::npos)
          << entry.name << ": " << header;
    }
    EXPECT_NE(header.find("," + std::string(plant->state_names()[0]) + ","), std::string::npos)
        << header;
    if (entry.name == "rwp") {
      EXPECT_NE(header.find(",pendulum_angle[count],motor_shaft_angle[count],motor_duty[1],"),
                std::string::npos)
          << header;
    }
    if (entry.name == "two_wheeled_robot") {
      EXPECT_GE(t.sensor_count, 8u);  // more than the 4 telemetry used to carry
      EXPECT_NE(header.find(",gyro_z[lsb],"), std::string::npos) << header;
    }
  }
}

}  // namespace
}  // namespace hil::monitor
