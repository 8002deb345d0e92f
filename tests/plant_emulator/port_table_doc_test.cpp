// docs/protocol.md "Port tables" against the registry: every plant's sensor and actuator tables,
// built from its default preset, row by row and cell by cell. Fails when the doc and the code
// disagree; on failure it prints the table the code has (paste it into the doc if the code is
// right).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hil/plant/registry.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kRoot(HIL_SOURCE_DIR);

std::string kind_name(link::PortKind k) {
  switch (k) {
    case link::PortKind::kQuadratureCounts:
      return "quadrature_counts";
    case link::PortKind::kAdcCode:
      return "adc_code";
    case link::PortKind::kImuRegister:
      return "imu_register";
    case link::PortKind::kPwmDuty:
      return "pwm_duty";
    case link::PortKind::kDigitalInputs:
      return "digital_inputs";
  }
  return "?";
}

std::string scale_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string row_text(std::size_t channel, const link::PortDescriptor& p) {
  std::ostringstream s;
  s << "| " << channel << " | " << p.name << " | " << kind_name(p.kind) << " | "
    << int{p.width_bits} << " | " << p.unit << " | " << scale_text(p.scale) << " | " << p.zero_code
    << " | " << (p.sign > 0 ? "+1" : "-1") << " | " << p.meaning << " |";
  return s.str();
}

std::string table_text(std::span<const link::PortDescriptor> ports) {
  std::string s =
      "| channel | name | kind | width | unit | scale | zero | sign | meaning |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < ports.size(); ++i) s += row_text(i, ports[i]) + "\n";
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" `");
  const auto e = s.find_last_not_of(" `");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line.substr(1));  // after the leading '|'
  std::string cell;
  while (std::getline(ss, cell, '|')) out.push_back(trim(cell));
  return out;
}

// plant name -> "sensors"/"actuators" -> data rows (cells), from the "## Port tables" section.
using DocTables =
    std::map<std::string, std::map<std::string, std::vector<std::vector<std::string>>>>;

DocTables parse_doc(const std::filesystem::path& file) {
  std::ifstream in(file);
  DocTables t;
  std::string line, plant, table;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Port tables";
    if (!in_section) continue;
    if (line.rfind("### ", 0) == 0) {
      std::istringstream h(line.substr(4));
      h >> plant;  // "### rwp (config/plants/rwp.toml)"
      table.clear();
    } else if (line.rfind("Sensors", 0) == 0 && !plant.empty()) {
      table = "sensors";
      t[plant][table];  // an empty table is a table (with no rows)
    } else if (line.rfind("Actuators", 0) == 0 && !plant.empty()) {
      table = "actuators";
      t[plant][table];
    } else if (line.rfind("|", 0) == 0 && !plant.empty() && !table.empty()) {
      const auto c = cells(line);
      if (c.empty() || c[0] == "channel" || c[0].rfind("---", 0) == 0) continue;
      t[plant][table].push_back(c);
    }
  }
  return t;
}

void compare(const std::string& where, const std::vector<std::vector<std::string>>& rows,
             std::span<const link::PortDescriptor> ports) {
  ASSERT_EQ(rows.size(), ports.size()) << where << ": rows; the code has\n" << table_text(ports);
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const auto& r = rows[i];
    const auto& p = ports[i];
    const std::string at = where + " channel " + std::to_string(i);
    ASSERT_EQ(r.size(), 9U) << at << ": cells";
    EXPECT_EQ(r[0], std::to_string(i)) << at;
    EXPECT_EQ(r[1], p.name) << at;
    EXPECT_EQ(r[2], kind_name(p.kind)) << at;
    EXPECT_EQ(r[3], std::to_string(int{p.width_bits})) << at;
    EXPECT_EQ(r[4], p.unit) << at;
    EXPECT_NEAR(std::stod(r[5]), p.scale, 1e-8 * p.scale) << at << ": scale";
    EXPECT_EQ(r[6], std::to_string(p.zero_code)) << at << ": zero";
    EXPECT_EQ(r[7], p.sign > 0 ? "+1" : "-1") << at << ": sign";
    EXPECT_EQ(r[8], p.meaning) << at << ": meaning";
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << where << ": the code has\n" << table_text(ports);
      return;
    }
  }
}

TEST(PortTableDoc, ProtocolMdListsEveryPlantsPortsAsTheRegistryBuildsThem) {
  const DocTables doc = parse_doc(kRoot / "docs/protocol.md");
  ASSERT_FALSE(doc.empty()) << "docs/protocol.md has no \"## Port tables\" section with tables";
  for (const auto& e : plant_registry()) {
    const auto plant = e.make(kRoot / "config/plants" / e.default_preset);
    const auto it = doc.find(std::string(e.name));
    ASSERT_NE(it, doc.end()) << "docs/protocol.md: no \"### " << e.name << "\" port tables";
    const auto s = it->second.find("sensors");
    const auto a = it->second.find("actuators");
    ASSERT_NE(s, it->second.end()) << e.name << ": no Sensors table";
    ASSERT_NE(a, it->second.end()) << e.name << ": no Actuators table";
    compare(std::string(e.name) + " sensors", s->second, plant->sensor_ports());
    compare(std::string(e.name) + " actuators", a->second, plant->actuator_ports());
  }
  EXPECT_EQ(doc.size(), plant_registry().size()) << "docs/protocol.md lists a plant the registry "
                                                    "does not have";
}

}  // namespace
}  // namespace hil::plant
