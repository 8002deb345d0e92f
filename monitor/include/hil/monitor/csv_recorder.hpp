#pragma once
// hil-monitor --record FILE: telemetry samples as CSV, one row per sample, with a header line at
// the top of every file. When a file would grow beyond max_bytes the recorder continues in a new
// one: run.csv, run.1.csv, run.2.csv, ... (the index goes before the extension). Sequence gaps are
// counted per rig and written into each row (gap_before). Format: docs/monitor.md.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "hil/monitor/received_telemetry.hpp"

namespace hil::monitor {

class CsvRecorder {
 public:
  // Opens path (truncating it). max_bytes >= 4096. Throws std::runtime_error naming the file.
  CsvRecorder(std::string path, uint64_t max_bytes);
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  static const char* header();  // the first line of every file, without the newline

  // Appends one row; rotates first if the row would not fit. Throws on write errors.
  void record(const ReceivedTelemetry& r);
  // Flushes and closes the current file; further record() calls throw.
  void close();

  uint64_t rows() const { return rows_; }
  const std::vector<std::string>& files() const { return files_; }  // in the order written
  uint64_t gap_events() const { return gap_events_; }
  uint64_t missing() const { return missing_; }
  uint64_t out_of_order() const { return out_of_order_; }

  // The name of part n (0: path itself).
  static std::string part_name(const std::string& path, std::size_t n);

 private:
  void open_next();

  std::string path_;
  uint64_t max_bytes_;
  std::FILE* file_ = nullptr;
  uint64_t file_bytes_ = 0, rows_in_file_ = 0;
  uint64_t rows_ = 0, gap_events_ = 0, missing_ = 0, out_of_order_ = 0;
  std::vector<std::string> files_;
  std::map<std::string, uint64_t, std::less<>> next_seq_;  // per rig: the seq expected next
};

}  // namespace hil::monitor
