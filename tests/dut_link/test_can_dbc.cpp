// docs/hil.dbc (classic) and docs/hil_fd.dbc (CAN FD) agree with the codec: every message ID and
// length, and every signal read from encoded bytes with the DBC's start bit / length / sign gives
// the field value that was encoded.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "hil/link/can_codec.hpp"

namespace {

using namespace hil::link;

struct Signal {
  int start = 0, length = 0;
  bool is_signed = false, little_endian = true;
};
struct Message {
  uint32_t id = 0;
  std::size_t len = 0;
  std::string name;
  std::map<std::string, Signal> signals;
};

std::map<uint32_t, Message> load_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) (\w+))");
  const std::regex sg(R"(^ SG_ (\w+) : (\d+)\|(\d+)@([01])([+-]))");
  std::map<uint32_t, Message> out;
  Message* cur = nullptr;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, bo)) {
      const auto id = static_cast<uint32_t>(std::stoul(m[1]));
      cur = &out[id];
      cur->id = id;
      cur->name = m[2];
      cur->len = std::stoul(m[3]);
    } else if (cur != nullptr && std::regex_search(line, m, sg)) {
      cur->signals[m[1]] = Signal{std::stoi(m[2]), std::stoi(m[3]), m[5] == "-", m[4] == "1"};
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

const Message& find(const std::map<uint32_t, Message>& dbc, uint32_t id) {
  const auto it = dbc.find(id);
  if (it == dbc.end()) throw std::runtime_error("DBC has no message " + std::to_string(id));
  return it->second;
}

void expect_signal(const Message& m, const CanMessage& msg, const std::string& sig, int64_t want) {
  const auto it = m.signals.find(sig);
  ASSERT_NE(it, m.signals.end()) << m.name << " lacks " << sig;
  EXPECT_TRUE(it->second.little_endian) << m.name << "." << sig;
  EXPECT_EQ(read_signal(msg, it->second), want) << m.name << "." << sig;
}

TEST(CanDbc, ClassicDbcMatchesTheCodec) {
  const auto dbc = load_dbc(HIL_SOURCE_DIR "/docs/hil.dbc");
  EXPECT_EQ(dbc.size(), 10u);
  std::array<CanMessage, kMaxCanMessagesPerFrame> msgs;
  const CanMapping map{0x100, CanFormat::kClassic};

  SensorFrame s;
  s.seq = 0xDEADBEEF;
  s.channel_count = 4;
  s.counts = {-5, 70000, -2147483647 - 1, 2147483647};
  ASSERT_EQ(encode_can(s, map, msgs), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t ch = 3 - k;
    const Message& m = find(dbc, 0x100 + static_cast<uint32_t>(ch));
    EXPECT_EQ(msgs[k].id, m.id);
    EXPECT_EQ(msgs[k].len, m.len);
    EXPECT_EQ(m.signals.size(), 2u);
    expect_signal(m, msgs[k], "seq", 0xDEADBEEF);
    expect_signal(m, msgs[k], "count", s.counts[ch]);
  }
  ActuatorFrame a;
  a.dut_seq = 0x1234ABCD;
  a.sensor_seq = 99;
  a.channel_count = 4;
  a.duty_q15 = {-32767, 32767, -1, 100};
  ASSERT_EQ(encode_can(a, map, msgs), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t ch = 3 - k;
    const Message& m = find(dbc, 0x104 + static_cast<uint32_t>(ch));
    EXPECT_EQ(msgs[k].id, m.id);
    EXPECT_EQ(msgs[k].len, m.len);
    EXPECT_EQ(m.signals.size(), 3u);
    expect_signal(m, msgs[k], "sensor_seq", 99);
    expect_signal(m, msgs[k], "duty_q15", a.duty_q15[ch]);
    expect_signal(m, msgs[k], "dut_seq_lo", 0xABCD);
  }
  for (const Role role : {Role::kRig, Role::kDut}) {
    Heartbeat h;
    h.role = role;
    h.seq = 0x50001;
    h.uptime_ms = 4000000000u;
    ASSERT_EQ(encode_can(h, map, msgs), 1u);
    const Message& m = find(dbc, msgs[0].id);
    EXPECT_EQ(m.name, role == Role::kRig ? "HEARTBEAT_RIG" : "HEARTBEAT_DUT");
    EXPECT_EQ(msgs[0].len, m.len);
    EXPECT_EQ(m.signals.size(), 4u);
    expect_signal(m, msgs[0], "protocol_version", 1);
    expect_signal(m, msgs[0], "role", static_cast<int64_t>(role));
    expect_signal(m, msgs[0], "seq_lo", 1);
    expect_signal(m, msgs[0], "uptime_ms", 4000000000);
  }
}

TEST(CanDbc, FdDbcMatchesTheCodec) {
  const auto dbc = load_dbc(HIL_SOURCE_DIR "/docs/hil_fd.dbc");
  EXPECT_EQ(dbc.size(), 4u);
  std::array<CanMessage, kMaxCanMessagesPerFrame> msgs;
  const CanMapping map{0x100, CanFormat::kFd};
  SensorFrame s;
  s.seq = 7;
  s.rig_time_ns = -123456789012345;
  s.channel_count = 4;
  s.counts = {1, -2, 3, -4};
  ASSERT_EQ(encode_can(s, map, msgs), 1u);
  const Message& sm = find(dbc, msgs[0].id);
  EXPECT_EQ(msgs[0].len, sm.len);
  EXPECT_EQ(sm.signals.size(), 7u);
  expect_signal(sm, msgs[0], "seq", 7);
  expect_signal(sm, msgs[0], "rig_time_ns", s.rig_time_ns);
  expect_signal(sm, msgs[0], "channel_count", 4);
  for (int i = 0; i < 4; ++i)
    expect_signal(sm, msgs[0], "count" + std::to_string(i), s.counts[static_cast<std::size_t>(i)]);

  ActuatorFrame a;
  a.dut_seq = 0xFFFFFFFF;
  a.sensor_seq = 0x80000000;
  a.channel_count = 4;
  a.duty_q15 = {5, -6, 32767, -32767};
  ASSERT_EQ(encode_can(a, map, msgs), 1u);
  const Message& am = find(dbc, msgs[0].id);
  EXPECT_EQ(msgs[0].len, am.len);
  EXPECT_EQ(am.signals.size(), 7u);
  expect_signal(am, msgs[0], "dut_seq", 0xFFFFFFFF);
  expect_signal(am, msgs[0], "sensor_seq", 0x80000000);
  expect_signal(am, msgs[0], "channel_count", 4);
  for (int i = 0; i < 4; ++i)
    expect_signal(am, msgs[0], "duty_q15_" + std::to_string(i),
                  a.duty_q15[static_cast<std::size_t>(i)]);

  for (const Role role : {Role::kRig, Role::kDut}) {
    Heartbeat h;
    h.role = role;
    h.seq = 0x50001;
    h.uptime_ms = 12;
    ASSERT_EQ(encode_can(h, map, msgs), 1u);
    const Message& m = find(dbc, msgs[0].id);
    EXPECT_EQ(msgs[0].len, m.len);
    expect_signal(m, msgs[0], "protocol_version", 1);
    expect_signal(m, msgs[0], "role", static_cast<int64_t>(role));
    expect_signal(m, msgs[0], "seq", 0x50001);
    expect_signal(m, msgs[0], "uptime_ms", 12);
  }
}

}  // namespace
