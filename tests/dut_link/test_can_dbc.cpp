// docs/hil.dbc (classic) and docs/hil_fd.dbc (CAN FD) agree with the codec, both ways: every
// message the codec sends is declared with its ID, name and real length, every declared message is
// sent, and every signal (start bit, length, byte order, signedness, scale, range) read from bytes
// the codec encoded from distinctive values gives the field value that was encoded.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "hil/link/can_codec.hpp"

namespace {

using namespace hil::link;

struct Signal {
  int start = 0, length = 0;
  bool is_signed = false, little_endian = true;
  double factor = 1, offset = 0, min = 0, max = 0;
};
struct Message {
  uint32_t id = 0;
  std::size_t len = 0;
  std::string name, sender;
  std::map<std::string, Signal> signals;
};
struct Dbc {
  std::string version;
  std::map<uint32_t, Message> messages;
};

Dbc load_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::regex version(R"(^VERSION \"([^\"]*)\")");
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) (\w+))");
  const std::regex sg(
      R"(^ SG_ (\w+) : (\d+)\|(\d+)@([01])([+-]) \(([-+0-9.eE]+),([-+0-9.eE]+)\) \[([-+0-9.eE]+)\|([-+0-9.eE]+)\])");
  Dbc out;
  Message* cur = nullptr;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, version)) {
      out.version = m[1];
    } else if (std::regex_search(line, m, bo)) {
      const auto id = static_cast<uint32_t>(std::stoul(m[1]));
      EXPECT_EQ(out.messages.count(id), 0u) << path << ": message " << id << " declared twice";
      cur = &out.messages[id];
      cur->id = id;
      cur->name = m[2];
      cur->len = std::stoul(m[3]);
      cur->sender = m[4];
    } else if (line.rfind(" SG_ ", 0) == 0) {
      EXPECT_TRUE(cur != nullptr && std::regex_search(line, m, sg)) << path << ": " << line;
      if (cur == nullptr || m.empty()) continue;
      cur->signals[m[1]] =
          Signal{std::stoi(m[2]), std::stoi(m[3]), m[5] == "-",     m[4] == "1",
                 std::stod(m[6]), std::stod(m[7]), std::stod(m[8]), std::stod(m[9])};
    }
  }
  return out;
}

// A little-endian (Intel) DBC signal from the bytes, sign-extended if signed.
int64_t read_signal(const CanMessage& msg, const Signal& s) {
  uint64_t v = 0;
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    if ((msg.data[static_cast<std::size_t>(bit / 8)] >> (bit % 8)) & 1) v |= uint64_t{1} << i;
  }
  if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1)) v |= ~uint64_t{0} << s.length;
  return static_cast<int64_t>(v);
}

// What the codec put into one field of one message.
struct Field {
  int64_t raw = 0;
  bool is_signed = false;
  double factor = 1;
};
// One message the codec sent, and the DBC name and fields it must be declared with.
struct Expected {
  CanMessage msg;
  std::string name;
  std::map<std::string, Field> fields;
};

constexpr double kDutyFactor = 1.0 / kDutyQ15Max;

std::string ch_name(const char* prefix, std::size_t ch) {
  return prefix + std::to_string(ch);
}

// Distinctive values: unsigned fields have their top bit set (read as signed they would differ),
// signed fields are negative or extreme, and no two fields of a message are equal.
SensorFrame sensor_frame(uint8_t n) {
  SensorFrame s;
  s.seq = 0xDEADBEEF;
  s.rig_time_ns = -123456789012345;
  s.channel_count = n;
  for (std::size_t i = 0; i < n; ++i) {
    s.counts[i] = static_cast<int32_t>(i % 2 == 0 ? -1000003 * static_cast<int32_t>(i + 1)
                                                  : 70001 * static_cast<int32_t>(i + 1));
  }
  s.counts[0] = -2147483647 - 1;
  if (n > 1) s.counts[1] = 2147483647;
  return s;
}
ActuatorFrame actuator_frame(uint8_t n) {
  ActuatorFrame a;
  a.dut_seq = 0x1234ABCD;
  a.sensor_seq = 0x80000063;
  a.channel_count = n;
  for (std::size_t i = 0; i < n; ++i)
    a.duty_q15[i] = static_cast<int16_t>(i % 2 == 0 ? -1001 * static_cast<int>(i + 1)
                                                    : 999 * static_cast<int>(i + 1));
  a.duty_q15[0] = -32767;
  if (n > 1) a.duty_q15[1] = 32767;
  return a;
}
Heartbeat heartbeat(Role role) {
  Heartbeat h;
  h.role = role;
  h.seq = 0x5A5C1;  // low 16 bits 0xA5C1: top bit set
  h.uptime_ms = 0xF0000001u;
  h.plant_id = static_cast<PlantId>(0xC3);  // any value is carried
  h.port_table_hash = 0x9ABCDEF1u;
  return h;
}

std::vector<Expected> encode_all(const Frame& f, CanFormat format) {
  std::array<CanMessage, kMaxCanMessagesPerFrame> msgs;
  const std::size_t n = encode_can(f, {kCanIdBaseDefault, format}, msgs);
  EXPECT_GT(n, 0u);
  std::vector<Expected> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(Expected{msgs[i], {}, {}});
  return out;
}

std::vector<Expected> classic_expectations() {
  std::vector<Expected> all;
  const SensorFrame s = sensor_frame(kMaxChannels);
  auto msgs = encode_all(s, CanFormat::kClassic);
  EXPECT_EQ(msgs.size(), kMaxChannels);
  for (std::size_t k = 0; k < msgs.size(); ++k) {
    const std::size_t ch = kMaxChannels - 1 - k;  // highest channel first
    msgs[k].name = ch_name("SENSOR_CH", ch);
    msgs[k].fields = {{"seq", {s.seq, false, 1}}, {"count", {s.counts[ch], true, 1}}};
    all.push_back(msgs[k]);
  }
  const ActuatorFrame a = actuator_frame(kMaxChannels);
  msgs = encode_all(a, CanFormat::kClassic);
  EXPECT_EQ(msgs.size(), kMaxChannels);
  for (std::size_t k = 0; k < msgs.size(); ++k) {
    const std::size_t ch = kMaxChannels - 1 - k;
    msgs[k].name = ch_name("ACTUATOR_CH", ch);
    msgs[k].fields = {{"sensor_seq", {a.sensor_seq, false, 1}},
                      {"duty_q15", {a.duty_q15[ch], true, kDutyFactor}},
                      {"dut_seq_lo", {a.dut_seq & 0xFFFF, false, 1}}};
    all.push_back(msgs[k]);
  }
  for (const Role role : {Role::kRig, Role::kDut}) {
    const Heartbeat h = heartbeat(role);
    const std::string who = role == Role::kRig ? "RIG" : "DUT";
    msgs = encode_all(h, CanFormat::kClassic);
    EXPECT_EQ(msgs.size(), 2u);
    if (msgs.size() != 2) continue;
    msgs[0].name = "HEARTBEAT_" + who + "_EXT";
    msgs[0].fields = {{"seq_lo", {h.seq & 0xFFFF, false, 1}},
                      {"plant_id", {static_cast<uint8_t>(h.plant_id), false, 1}},
                      {"port_table_hash", {h.port_table_hash, false, 1}}};
    msgs[1].name = "HEARTBEAT_" + who;
    msgs[1].fields = {{"protocol_version", {kProtocolVersion, false, 1}},
                      {"role", {static_cast<uint8_t>(role), false, 1}},
                      {"seq_lo", {h.seq & 0xFFFF, false, 1}},
                      {"uptime_ms", {h.uptime_ms, false, 1}}};
    all.insert(all.end(), msgs.begin(), msgs.end());
  }
  return all;
}

std::map<std::string, Field> fd_sensor_fields(const SensorFrame& s) {
  std::map<std::string, Field> f{{"seq", {s.seq, false, 1}},
                                 {"rig_time_ns", {s.rig_time_ns, true, 1}},
                                 {"channel_count", {s.channel_count, false, 1}}};
  for (std::size_t i = 0; i < s.channel_count; ++i) f[ch_name("count", i)] = {s.counts[i], true, 1};
  return f;
}
std::map<std::string, Field> fd_actuator_fields(const ActuatorFrame& a) {
  std::map<std::string, Field> f{{"dut_seq", {a.dut_seq, false, 1}},
                                 {"sensor_seq", {a.sensor_seq, false, 1}},
                                 {"channel_count", {a.channel_count, false, 1}}};
  for (std::size_t i = 0; i < a.channel_count; ++i)
    f[ch_name("duty_q15_", i)] = {a.duty_q15[i], true, kDutyFactor};
  return f;
}

std::vector<Expected> fd_expectations() {
  std::vector<Expected> all;
  auto msgs = encode_all(sensor_frame(kMaxChannels), CanFormat::kFd);
  msgs[0].name = "SENSOR_FD";
  msgs[0].fields = fd_sensor_fields(sensor_frame(kMaxChannels));
  all.push_back(msgs[0]);
  msgs = encode_all(actuator_frame(kMaxChannels), CanFormat::kFd);
  msgs[0].name = "ACTUATOR_FD";
  msgs[0].fields = fd_actuator_fields(actuator_frame(kMaxChannels));
  all.push_back(msgs[0]);
  for (const Role role : {Role::kRig, Role::kDut}) {
    const Heartbeat h = heartbeat(role);
    msgs = encode_all(h, CanFormat::kFd);
    msgs[0].name = role == Role::kRig ? "HEARTBEAT_RIG_FD" : "HEARTBEAT_DUT_FD";
    msgs[0].fields = {{"protocol_version", {kProtocolVersion, false, 1}},
                      {"role", {static_cast<uint8_t>(role), false, 1}},
                      {"seq", {h.seq, false, 1}},
                      {"uptime_ms", {h.uptime_ms, false, 1}},
                      {"plant_id", {static_cast<uint8_t>(h.plant_id), false, 1}},
                      {"port_table_hash", {h.port_table_hash, false, 1}}};
    all.push_back(msgs[0]);
  }
  return all;
}

void expect_signal(const Message& m, const CanMessage& msg, const std::string& name,
                   const Signal& sig, const Field& want) {
  const std::string where = m.name + "." + name;
  EXPECT_TRUE(sig.little_endian) << where << ": byte order";
  EXPECT_EQ(sig.is_signed, want.is_signed) << where << ": signedness";
  EXPECT_NEAR(sig.factor, want.factor, 1e-12 * want.factor) << where << ": scale";
  EXPECT_EQ(sig.offset, 0.0) << where << ": offset";
  EXPECT_LE(sig.start + sig.length, static_cast<int>(8 * msg.len)) << where << ": past the frame";
  EXPECT_EQ(read_signal(msg, sig), want.raw) << where << ": start bit / length";
  // The declared range holds the value sent (a tool shows a value outside it as an error).
  const double physical = static_cast<double>(want.raw) * sig.factor + sig.offset;
  const double slack = 1e-9 * std::max(1.0, std::abs(physical));
  EXPECT_GE(physical, sig.min - slack) << where << ": range [" << sig.min << "|" << sig.max << "]";
  EXPECT_LE(physical, sig.max + slack) << where << ": range [" << sig.min << "|" << sig.max << "]";
}

// Every sent message is declared as expected, and every declared message is sent.
void expect_dbc_matches(const Dbc& dbc, const std::vector<Expected>& sent) {
  EXPECT_NE(dbc.version.find("v" + std::to_string(kProtocolVersion)), std::string::npos)
      << dbc.version;
  std::set<uint32_t> ids;
  for (const Expected& e : sent) {
    ids.insert(e.msg.id);
    const auto it = dbc.messages.find(e.msg.id);
    ASSERT_NE(it, dbc.messages.end()) << e.name << " (ID " << e.msg.id << ") not declared";
    const Message& m = it->second;
    EXPECT_EQ(m.name, e.name) << "ID " << e.msg.id;
    EXPECT_EQ(m.len, e.msg.len) << m.name << ": DLC against the encoded size";
    std::set<std::string> declared, expected;
    for (const auto& [name, sig] : m.signals) declared.insert(name);
    for (const auto& [name, field] : e.fields) expected.insert(name);
    EXPECT_EQ(declared, expected) << m.name << ": signals";
    for (const auto& [name, field] : e.fields) {
      const auto s = m.signals.find(name);
      if (s != m.signals.end()) expect_signal(m, e.msg, name, s->second, field);
    }
  }
  for (const auto& [id, m] : dbc.messages) EXPECT_EQ(ids.count(id), 1u) << m.name << " never sent";
}

TEST(CanDbc, ClassicDbcMatchesTheCodec) {
  const Dbc dbc = load_dbc(HIL_SOURCE_DIR "/docs/hil.dbc");
  EXPECT_EQ(dbc.messages.size(), 2 * kMaxChannels + 4);
  expect_dbc_matches(dbc, classic_expectations());
}

TEST(CanDbc, FdDbcMatchesTheCodec) {
  const Dbc dbc = load_dbc(HIL_SOURCE_DIR "/docs/hil_fd.dbc");
  EXPECT_EQ(dbc.messages.size(), 4u);
  expect_dbc_matches(dbc, fd_expectations());
}

// With fewer channels the FD message is shorter than declared: every signal that is sent still
// lies inside the real frame and decodes; the rest lies beyond the real frame or in its padding.
TEST(CanDbc, FdSignalsOfShorterFramesLieInsideTheRealFrame) {
  const Dbc dbc = load_dbc(HIL_SOURCE_DIR "/docs/hil_fd.dbc");
  const Message& sm = dbc.messages.at(kCanIdBaseDefault + static_cast<uint32_t>(CanSlot::kSensor0));
  const Message& am =
      dbc.messages.at(kCanIdBaseDefault + static_cast<uint32_t>(CanSlot::kActuator0));
  for (uint8_t n = 1; n <= kMaxChannels; ++n) {
    const SensorFrame s = sensor_frame(n);
    const auto smsg = encode_all(s, CanFormat::kFd);
    EXPECT_LE(smsg[0].msg.len, sm.len) << int(n);
    for (const auto& [name, field] : fd_sensor_fields(s)) {
      const auto sig = sm.signals.find(name);
      ASSERT_NE(sig, sm.signals.end()) << name;
      expect_signal(sm, smsg[0].msg, name, sig->second, field);
    }
    const ActuatorFrame a = actuator_frame(n);
    const auto amsg = encode_all(a, CanFormat::kFd);
    EXPECT_LE(amsg[0].msg.len, am.len) << int(n);
    for (const auto& [name, field] : fd_actuator_fields(a)) {
      const auto sig = am.signals.find(name);
      ASSERT_NE(sig, am.signals.end()) << name;
      expect_signal(am, amsg[0].msg, name, sig->second, field);
    }
  }
}

}  // namespace
