#include "hil/monitor/csv_recorder.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace hil::monitor {

namespace {

constexpr const char* kHeaderStart = "rig,seq,gap_before,rig_time_ns,receive_time_ns,sim_time_s";
constexpr const char* kHeaderEnd =
    ",wakeup_latency_max_ns,wakeup_latency_last_ns,exec_time_max_ns,overruns_total,cycles_total,"
    "frames_sent,frames_received,frames_bad,dut_latency_last_ns,dut_alive,end_of_run";

std::string positional_header() {
  std::string h = kHeaderStart;
  for (std::size_t i = 0; i < kMaxStates; ++i) h += fmt::format(",x{}", i);
  for (std::size_t i = 0; i < kMaxSensors; ++i) h += fmt::format(",sensor{}", i);
  for (std::size_t i = 0; i < kMaxActuators; ++i) h += fmt::format(",duty{}", i);
  return h + kHeaderEnd;
}

[[noreturn]] void fail(const std::string& what, const std::string& file) {
  throw std::runtime_error(fmt::format("--record: {} '{}': {}", what, file, std::strerror(errno)));
}

// n cells: the first `count` values, empty cells after them.
template <class T, std::size_t N>
void cells(fmt::memory_buffer& out, const std::array<T, N>& values, std::size_t count,
           std::size_t n) {
  auto it = std::back_inserter(out);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < count && i < N) {
      fmt::format_to(it, ",{}", values[i]);
    } else {
      out.push_back(',');
    }
  }
}

// One row; columns: the named columns' table, or none (positional).
void format_row(const ReceivedTelemetry& r, uint64_t gap_before,
                const std::optional<PortTableSample>& columns, fmt::memory_buffer& b) {
  const TelemetrySample& s = r.sample;
  fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{}", r.rig(), s.seq, gap_before,
                 s.rig_time_ns, r.receive_time_ns, s.sim_time_s);
  // Named columns: as many as the table has; the sample's counts say which are filled.
  cells(b, s.state, s.state_count, columns ? columns->state_count : kMaxStates);
  cells(b, s.sensor_counts, s.sensor_count, columns ? columns->sensor_count : kMaxSensors);
  cells(b, s.duty, s.actuator_count, columns ? columns->actuator_count : kMaxActuators);
  fmt::format_to(std::back_inserter(b), ",{},{},{},{},{},{},{},{},{},{},{}\n",
                 s.wakeup_latency_max_ns, s.wakeup_latency_last_ns, s.exec_time_max_ns,
                 s.overruns_total, s.cycles_total, s.frames_sent, s.frames_received, s.frames_bad,
                 s.dut_latency_last_ns, s.dut_alive ? 1 : 0, s.end_of_run ? 1 : 0);
}

}  // namespace

CsvRecorder::CsvRecorder(std::string path, uint64_t max_bytes, std::string rig)
    : path_(std::move(path)), max_bytes_(max_bytes), rig_(std::move(rig)) {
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
  static const std::string h = positional_header();
  return h.c_str();
}

std::string CsvRecorder::header(const PortTableSample& t) {
  std::string h = kHeaderStart;
  for (std::size_t i = 0; i < t.state_count; ++i) h += fmt::format(",{}", view(t.state_names[i]));
  for (std::size_t i = 0; i < t.sensor_count; ++i) {
    h += fmt::format(",{}[{}]", view(t.sensors[i].name), code_unit(t.sensors[i].kind));
  }
  for (std::size_t i = 0; i < t.actuator_count; ++i) {
    h += fmt::format(",{}[{}]", view(t.actuators[i].name), code_unit(t.actuators[i].kind));
  }
  return h + kHeaderEnd;
}

std::string CsvRecorder::comment(const PortTableSample& t) {
  return "# ports " + describe(t);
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
    flush();
    if (std::fclose(file_) != 0) {
      file_ = nullptr;
      fail("cannot close", files_.back());
    }
    file_ = nullptr;
  }
  const std::string name = part_name(path_, files_.size());
  file_ = std::fopen(name.c_str(), "w");
  if (file_ == nullptr) fail("cannot open", name);
  // stdio's own buffer would write a row split at its boundary; pending_ holds whole rows instead.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  pending_.reserve(kPendingBytes);
  files_.push_back(name);
  file_bytes_ = 0;
  rows_in_file_ = 0;
  file_started_ = false;
}

void CsvRecorder::write_line(const std::string& line) {
  append(line);
  append("\n");
}

void CsvRecorder::append(std::string_view bytes) {
  if (pending_.size() + bytes.size() > pending_.capacity()) flush();
  pending_.append(bytes);
  file_bytes_ += bytes.size();
}

void CsvRecorder::flush() {
  if (file_ == nullptr || pending_.empty()) return;
  // One write of whole rows (the stream is unbuffered).
  if (std::fwrite(pending_.data(), 1, pending_.size(), file_) != pending_.size()) {
    fail("cannot write", files_.back());
  }
  pending_.clear();
}

void CsvRecorder::start_file() {
  if (header_.empty()) {
    // The columns are fixed now, for every part: named only for the one rig recorded.
    const auto it = rig_.empty() ? tables_.end() : tables_.find(rig_);
    if (it != tables_.end()) columns_ = it->second;
    header_ = columns_ ? header(*columns_) : std::string(header());
  }
  write_line(header_);
  for (const auto& [rig, t] : tables_) write_line(comment(t));
  file_started_ = true;
}

void CsvRecorder::set_ports(const PortTableSample& t) {
  const std::string_view rig = view(t.rig_name);
  if (const auto it = tables_.find(rig); it != tables_.end()) {
    if (same_ports(it->second, t)) return;
    it->second = t;
  } else {
    tables_.emplace(std::string(rig), t);
  }
  if (file_ == nullptr || !file_started_) return;  // the next file start writes it
  const std::string line = comment(t);
  // A new part starts with every table's comment, this one's included.
  if (!rotate_before(line.size() + 1)) write_line(line);
}

bool CsvRecorder::rotate_before(std::size_t bytes) {
  if (file_bytes_ + bytes <= max_bytes_ || rows_in_file_ == 0) return false;
  open_next();
  start_file();
  return true;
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

  if (!file_started_) start_file();
  fmt::memory_buffer b;  // inline storage: no heap per row
  format_row(r, gap_before, columns_, b);
  rotate_before(b.size());
  append(std::string_view(b.data(), b.size()));
  ++rows_;
  ++rows_in_file_;
}

void CsvRecorder::close() {
  if (file_ == nullptr) return;
  if (!file_started_) start_file();  // an empty recording still has its header
  flush();
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) fail("cannot write", files_.back());
}

}  // namespace hil::monitor
