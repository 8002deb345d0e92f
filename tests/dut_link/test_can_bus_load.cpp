// CAN bus-load estimate and the candump log line format.
#include <gtest/gtest.h>

#include <linux/can.h>

#include "hil/link/can_bus_load.hpp"
#include "hil/link/can_frame_log.hpp"

namespace {

using namespace hil::link;

TEST(CanBusLoad, ClassicFrameLengthsWithWorstCaseStuffing) {
  // Textbook worst case for standard IDs: 8 bytes -> 135 bits, 0 bytes -> 55 bits (incl. IFS 3).
  EXPECT_EQ(can_frame_bits_worst_case(8, false).nominal_bits, 135u);
  EXPECT_EQ(can_frame_bits_worst_case(0, false).nominal_bits, 55u);
  EXPECT_EQ(can_frame_bits_worst_case(8, false).data_bits, 0u);
}

TEST(CanBusLoad, FdFramesGrowWithPayloadAndUseTheDataPhase) {
  const auto b12 = can_frame_bits_worst_case(12, true);
  const auto b24 = can_frame_bits_worst_case(24, true);
  EXPECT_GT(b12.data_bits, 12u * 8);
  EXPECT_GT(b24.data_bits, b12.data_bits + 12 * 8);
  EXPECT_EQ(b12.nominal_bits,
            b24.nominal_bits);  // the arbitration phase does not depend on the length
}

TEST(CanBusLoad, DefaultTrafficAtFiveHundredKilobitNeedsSixtyPercent) {
  CanTrafficConfig
      cfg;  // classic, 2 sensor channels at 1 kHz, 1 actuator at 200 Hz, 10 Hz heartbeats
  cfg.bitrate = 500000;
  const CanBusLoad l = estimate_can_bus_load(cfg);
  // (2000 + 200 + 2 x 10 + 2 x 10) frames/s x 135 bits / 500 kbit/s (v2: a classic heartbeat is
  // two messages)
  EXPECT_NEAR(l.load, 2240.0 * 135.0 / 500000.0, 1e-9);
  ASSERT_EQ(l.streams.size(), 4u);
  EXPECT_DOUBLE_EQ(l.streams[0].messages_per_s, 2000.0);
  EXPECT_DOUBLE_EQ(l.streams[2].messages_per_s, 20.0);
  cfg.bitrate = 250000;
  EXPECT_GT(estimate_can_bus_load(cfg).load, 1.0);
  cfg.format = CanFormat::kFd;
  cfg.bitrate = 500000;
  cfg.data_bitrate = 2000000;
  const CanBusLoad fd = estimate_can_bus_load(cfg);
  EXPECT_LT(fd.load, l.load);
  EXPECT_DOUBLE_EQ(fd.streams[0].messages_per_s, 1000.0);
  EXPECT_DOUBLE_EQ(fd.streams[3].messages_per_s, 10.0);
  EXPECT_EQ(fd.streams[3].bits.nominal_bits, can_frame_bits_worst_case(16, true).nominal_bits);
  EXPECT_EQ(fd.streams[3].bits.data_bits, can_frame_bits_worst_case(16, true).data_bits);
}

TEST(CanFrameLog, LinesAreInCandumpLogFormat) {
  CanLogRecord r;
  r.realtime_ns = 1'700'000'000'123'456'789;
  r.can_id = 0x123;
  r.len = 4;
  r.data[0] = 0xDE;
  r.data[1] = 0xAD;
  r.data[2] = 0xBE;
  r.data[3] = 0xEF;
  EXPECT_EQ(CanFrameLog::format_line(r, "can0"), "(1700000000.123456) can0 123#DEADBEEF");
  r.fd = true;
  r.fd_flags = CANFD_BRS;
  EXPECT_EQ(CanFrameLog::format_line(r, "vcan0"), "(1700000000.123456) vcan0 123##1DEADBEEF");
  r.fd = false;
  r.len = 0;
  r.can_id = 0x7;
  EXPECT_EQ(CanFrameLog::format_line(r, "can1"), "(1700000000.123456) can1 007#");
  r.can_id = CAN_ERR_FLAG | 0x40;
  r.len = 8;
  r.data = {};
  EXPECT_EQ(CanFrameLog::format_line(r, "can0"),
            "(1700000000.123456) can0 20000040#0000000000000000");
}

// The reader of that format (hil-can-check reads the logs with it; fuzzed by fuzz_candump).
TEST(CanFrameLog, ParseLineReadsWhatFormatLineWrites) {
  std::string iface;
  auto r = CanFrameLog::parse_line("(1700000000.123456) can0 123#DEADBEEF", &iface);
  ASSERT_TRUE(r);
  EXPECT_EQ(iface, "can0");
  EXPECT_EQ(r->realtime_ns, 1'700'000'000'123'456'000);
  EXPECT_EQ(r->can_id, 0x123u);
  EXPECT_EQ(r->len, 4);
  EXPECT_EQ(r->data[0], 0xDE);
  EXPECT_EQ(r->data[3], 0xEF);
  EXPECT_FALSE(r->fd);
  r = CanFrameLog::parse_line("(1700000000.123456) vcan0 123##1DEADBEEF");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->fd);
  EXPECT_EQ(r->fd_flags, CANFD_BRS);
  r = CanFrameLog::parse_line("(1700000000.123456) can0 20000040#0000000000000000");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->can_id, CAN_ERR_FLAG | 0x40u);
  r = CanFrameLog::parse_line("(1700000000.123456) can0 00000123#01");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->can_id, CAN_EFF_FLAG | 0x123u);
  EXPECT_EQ(CanFrameLog::format_line(*r, "can0"), "(1700000000.123456) can0 00000123#01");
  // The last second int64 ns can hold.
  r = CanFrameLog::parse_line("(9223372035.999999) can0 123#");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->realtime_ns, 9'223'372'035'999'999'000);
}

// Issue 15 (fuzzing): hil-can-check read the ID with std::stoul, which threw
// std::invalid_argument (ending the check) on a line whose ID is not hex. parse_line rejects
// such lines, and every other malformed one, without throwing.
TEST(CanFrameLog, MalformedLinesAreRejected) {
  for (const char* line : {
           "(1700000000.123456) can0 zzz#00",                  // the stoul finding
           "(1700000000.123456) can0 800#00",                  // beyond 11 bits
           "(1700000000.123456) can0 123#0",                   // odd hex digits
           "(1700000000.123456) can0 123#000000000000000000",  // 9 classic bytes
           "(1700000000.12345) can0 123#00",                   // 5 usec digits
           "(99999999999.123456) can0 123#00",                 // seconds past int64 ns
           "(1700000000.123456)  123#00",                      // no interface
           "(1700000000.123456) can0 123##G00",                // bad FD flags
           "(1700000000.123456) can0 40000000#00",             // beyond error flag + 29 bits
           "",
       }) {
    EXPECT_FALSE(CanFrameLog::parse_line(line)) << line;
  }
}

}  // namespace
