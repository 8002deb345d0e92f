// hil-link-bench: frames/s through encode_frame + FrameDecoder for each frame type.
#include <benchmark/benchmark.h>

#include <array>

#include "hil/link/can_codec.hpp"
#include "hil/link/frame_codec.hpp"

namespace {

using namespace hil::link;

// Sensor frames have 4 channels unless told (the v1 maximum, so figures compare across versions).
Frame make_frame(FrameType type, uint8_t sensor_channels = 4) {
  switch (type) {
    case FrameType::kSensor: {
      SensorFrame s;
      s.seq = 123456;
      s.rig_time_ns = 987654321012345;
      s.channel_count = sensor_channels;
      s.counts = {-100000, 2000000, 0, 7, 1, -1, 300, -300, 65536, -65536, 12, 13};
      return s;
    }
    case FrameType::kActuator: {
      ActuatorFrame a;
      a.dut_seq = 55;
      a.sensor_seq = 123456;
      a.channel_count = 1;
      a.duty_q15[0] = -12000;
      return a;
    }
    case FrameType::kHeartbeat:
      break;
  }
  Heartbeat h;
  h.seq = 99;
  h.uptime_ms = 100000;
  return h;
}

// Counter "frames/s": frames per second of CPU time.
void count_frames(benchmark::State& state) {
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EncodeDecode(benchmark::State& state, FrameType type, uint8_t sensor_channels = 4) {
  const Frame frame = make_frame(type, sensor_channels);
  std::array<uint8_t, kMaxEncodedFrameSize> wire{};
  FrameDecoder decoder;
  std::size_t delivered = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::size_t n = encode_frame(frame, wire);
    decoder.feed(std::span<const uint8_t>(wire.data(), n), [&](const Frame& f) {
      benchmark::DoNotOptimize(&f);
      ++delivered;
    });
    bytes += n;
  }
  if (delivered != static_cast<std::size_t>(state.iterations())) state.SkipWithError("lost frames");
  count_frames(state);
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}

void BM_Encode(benchmark::State& state, FrameType type) {
  const Frame frame = make_frame(type);
  std::array<uint8_t, kMaxEncodedFrameSize> wire{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_frame(frame, wire));
    benchmark::ClobberMemory();
  }
  count_frames(state);
}

void BM_Decode(benchmark::State& state, FrameType type) {
  const Frame frame = make_frame(type);
  std::array<uint8_t, kMaxEncodedFrameSize> wire{};
  const std::size_t n = encode_frame(frame, wire);
  FrameDecoder decoder;
  for (auto _ : state) {
    decoder.feed(std::span<const uint8_t>(wire.data(), n),
                 [](const Frame& f) { benchmark::DoNotOptimize(&f); });
  }
  count_frames(state);
}

BENCHMARK_CAPTURE(BM_EncodeDecode, sensor_4ch, FrameType::kSensor);
BENCHMARK_CAPTURE(BM_EncodeDecode, sensor_12ch, FrameType::kSensor, uint8_t{kMaxChannels});
BENCHMARK_CAPTURE(BM_EncodeDecode, actuator_1ch, FrameType::kActuator);
BENCHMARK_CAPTURE(BM_EncodeDecode, heartbeat, FrameType::kHeartbeat);
BENCHMARK_CAPTURE(BM_Encode, sensor_4ch, FrameType::kSensor);
BENCHMARK_CAPTURE(BM_Encode, actuator_1ch, FrameType::kActuator);
BENCHMARK_CAPTURE(BM_Encode, heartbeat, FrameType::kHeartbeat);
BENCHMARK_CAPTURE(BM_Decode, sensor_4ch, FrameType::kSensor);
BENCHMARK_CAPTURE(BM_Decode, actuator_1ch, FrameType::kActuator);
BENCHMARK_CAPTURE(BM_Decode, heartbeat, FrameType::kHeartbeat);

// CAN mapping: encode_can + CanDecoder::feed of every message (classic: one per channel; a
// classic heartbeat is two messages since v2).
void BM_CanEncodeDecode(benchmark::State& state, FrameType type, CanFormat format,
                        uint8_t sensor_channels = 4) {
  const Frame frame = make_frame(type, sensor_channels);
  std::array<CanMessage, kMaxCanMessagesPerFrame> msgs;
  CanDecoder decoder;
  const CanMapping mapping{kCanIdBaseDefault, format};
  std::size_t delivered = 0;
  for (auto _ : state) {
    const std::size_t n = encode_can(frame, mapping, msgs);
    for (std::size_t i = 0; i < n; ++i) {
      Frame out;
      if (decoder.feed(msgs[i], out)) {
        benchmark::DoNotOptimize(&out);
        ++delivered;
      }
    }
  }
  if (delivered != static_cast<std::size_t>(state.iterations())) state.SkipWithError("lost frames");
  count_frames(state);
}
BENCHMARK_CAPTURE(BM_CanEncodeDecode, classic_sensor_4ch, FrameType::kSensor, CanFormat::kClassic);
BENCHMARK_CAPTURE(BM_CanEncodeDecode, classic_actuator_1ch, FrameType::kActuator,
                  CanFormat::kClassic);
BENCHMARK_CAPTURE(BM_CanEncodeDecode, classic_heartbeat, FrameType::kHeartbeat,
                  CanFormat::kClassic);
BENCHMARK_CAPTURE(BM_CanEncodeDecode, classic_sensor_12ch, FrameType::kSensor, CanFormat::kClassic,
                  uint8_t{kMaxChannels});
BENCHMARK_CAPTURE(BM_CanEncodeDecode, fd_sensor_4ch, FrameType::kSensor, CanFormat::kFd);
BENCHMARK_CAPTURE(BM_CanEncodeDecode, fd_sensor_12ch, FrameType::kSensor, CanFormat::kFd,
                  uint8_t{kMaxChannels});
BENCHMARK_CAPTURE(BM_CanEncodeDecode, fd_actuator_1ch, FrameType::kActuator, CanFormat::kFd);
BENCHMARK_CAPTURE(BM_CanEncodeDecode, fd_heartbeat, FrameType::kHeartbeat, CanFormat::kFd);

}  // namespace

BENCHMARK_MAIN();
