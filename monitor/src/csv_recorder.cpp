#include "hil/monitor/csv_recorder.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace hil::monitor {

namespace {

constexpr const char* kHeader =
    "rig,seq,gap_before,rig_time_ns,receive_time_ns,sim_time_s,"
    "x0,x1,x2,x3,x4,x5,x6,x7,sensor0,sensor1,sensor2,sensor3,duty0,duty1,duty2,duty3,"
    "wakeup_latency_max_ns,wakeup_latency_last_ns,exec_time_max_ns,overruns_total,cycles_total,"
    "frames_sent,frames_received,frames_bad,dut_latency_last_ns,dut_alive,end_of_run";

[[noreturn]] void fail(const std::string& what, const std::string& file) {
  throw std::runtime_error(fmt::format("--record: {} '{}': {}", what, file, std::strerror(errno)));
}

}  // namespace

CsvRecorder::CsvRecorder(std::string path, uint64_t max_bytes)
    : path_(std::move(path)), max_bytes_(max_bytes) {
  if (max_bytes_ < 4096) {
    throw std::runtime_error(
        fmt::format("--record-max-bytes {}: too small; allowed >= 4096", max_bytes_));
  }
  open_next();
}

CsvRecorder::~CsvRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

const char* CsvRecorder::header() {
  return kHeader;
}

std::string CsvRecorder::part_name(const std::string& path, std::size_t n) {
  if (n == 0) return path;
  const std::filesystem::path p(path);
  const std::string ext = p.extension().string();
  const std::string stem = ext.empty() ? path : path.substr(0, path.size() - ext.size());
  return fmt::format("{}.{}{}", stem, n, ext);
}

void CsvRecorder::open_next() {
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0) {
      file_ = nullptr;
      fail("cannot close", files_.back());
    }
    file_ = nullptr;
  }
  const std::string name = part_name(path_, files_.size());
  file_ = std::fopen(name.c_str(), "w");
  if (file_ == nullptr) fail("cannot open", name);
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  files_.push_back(name);
  const int n = std::fprintf(file_, "%s\n", kHeader);
  if (n < 0) fail("cannot write", name);
  file_bytes_ = static_cast<uint64_t>(n);
}

void CsvRecorder::record(const ReceivedTelemetry& r) {
  if (file_ == nullptr) throw std::runtime_error("--record: recorder already closed");
  const std::string_view rig = r.rig();
  const TelemetrySample& s = r.sample;
  uint64_t gap_before = 0;
  auto it = next_seq_.find(rig);
  if (it == next_seq_.end()) {
    it = next_seq_.emplace(std::string(rig), s.seq + 1).first;
  } else if (s.seq >= it->second) {
    gap_before = s.seq - it->second;
    if (gap_before > 0) {
      ++gap_events_;
      missing_ += gap_before;
    }
    it->second = s.seq + 1;
  } else {
    ++out_of_order_;  // late or duplicate: recorded, not counted as a gap
  }

  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "{},{},{},{},{},{}", rig, s.seq, gap_before, s.rig_time_ns, r.receive_time_ns,
                 s.sim_time_s);
  for (std::size_t i = 0; i < kMaxStates; ++i) {
    if (i < s.state_count) {
      fmt::format_to(out, ",{}", s.state[i]);
    } else {
      b.push_back(',');
    }
  }
  for (std::size_t i = 0; i < kMaxSensors; ++i) {
    if (i < s.sensor_count) {
      fmt::format_to(out, ",{}", s.sensor_counts[i]);
    } else {
      b.push_back(',');
    }
  }
  for (std::size_t i = 0; i < kMaxActuators; ++i) {
    if (i < s.actuator_count) {
      fmt::format_to(out, ",{}", s.duty[i]);
    } else {
      b.push_back(',');
    }
  }
  fmt::format_to(out, ",{},{},{},{},{},{},{},{},{},{},{}\n", s.wakeup_latency_max_ns,
                 s.wakeup_latency_last_ns, s.exec_time_max_ns, s.overruns_total, s.cycles_total,
                 s.frames_sent, s.frames_received, s.frames_bad, s.dut_latency_last_ns,
                 s.dut_alive ? 1 : 0, s.end_of_run ? 1 : 0);
  if (file_bytes_ + b.size() > max_bytes_ && rows_in_file_ > 0) {
    open_next();
    rows_in_file_ = 0;
  }
  if (std::fwrite(b.data(), 1, b.size(), file_) != b.size()) fail("cannot write", files_.back());
  file_bytes_ += b.size();
  ++rows_;
  ++rows_in_file_;
}

void CsvRecorder::close() {
  if (file_ == nullptr) return;
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) fail("cannot write", files_.back());
}

}  // namespace hil::monitor
