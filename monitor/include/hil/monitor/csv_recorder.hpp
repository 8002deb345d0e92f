#pragma once
// hil-monitor --record FILE: telemetry samples as CSV, one row per sample, with a header line at
// the top of every file. When a file would grow beyond max_bytes the recorder continues in a new
// one: run.csv, run.1.csv, run.2.csv, ... (the index goes before the extension). Sequence gaps are
// counted per rig and written into each row (gap_before). Format: docs/monitor.md.
//
// Column names: recording one rig (hil-monitor --rig NAME) whose port table (hil_ports) is known
// by its first sample, the state, sensor and actuator columns carry the table's names and the unit
// of the recorded value ("theta_rad", "pendulum_angle[count]", "motor_duty[1]"); otherwise they
// are positional (x0..x7, sensor0..11, duty0..11). Either way every known table is written as a
// comment line "# ports rig=..." (no comma) after each header, and where a table arrives or
// changes, so that every column can be traced to a port.

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hil/monitor/port_table.hpp"
#include "hil/monitor/received_telemetry.hpp"

namespace hil::monitor {

class CsvRecorder {
 public:
  // Opens path (truncating it). max_bytes >= 4096. rig: the one rig recorded (named columns);
  // empty: any rigs (positional columns). Throws std::runtime_error naming the file.
  CsvRecorder(std::string path, uint64_t max_bytes, std::string rig = {});
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  static const char* header();                           // positional, without the newline
  static std::string header(const PortTableSample& t);   // named after t
  static std::string comment(const PortTableSample& t);  // "# ports " + describe(t)

  // A validated port table (RigDirectory::accept). The columns are fixed at the first row; a
  // table arriving later only adds its comment line.
  void set_ports(const PortTableSample& t);

  // Appends one row; rotates first if the row would not fit. Throws on write errors.
  void record(const ReceivedTelemetry& r);
  // Writes the rows appended so far to the file (whole rows: the file never ends in half a row,
  // so a SIGKILL loses at most the rows since the last flush). hil-monitor calls it once a second.
  void flush();
  // Flushes and closes the current file; further record() calls throw.
  void close();

  uint64_t rows() const { return rows_; }
  const std::vector<std::string>& files() const { return files_; }  // in the order written
  uint64_t gap_events() const { return gap_events_; }
  uint64_t missing() const { return missing_; }
  uint64_t out_of_order() const { return out_of_order_; }
  bool named_columns() const { return columns_.has_value(); }

  // The name of part n (0: path itself).
  static std::string part_name(const std::string& path, std::size_t n);

 private:
  void open_next();
  void start_file();  // the header (fixed on first use) and the known tables' comments
  void write_line(const std::string& line);
  // Appends whole lines to pending_; writes pending_ first when they would not fit in it.
  void append(std::string_view bytes);
  // Continues in a new part (header and comments written) if `bytes` more would not fit in this
  // one and it has rows; returns whether it did.
  bool rotate_before(std::size_t bytes);

  std::string path_;
  uint64_t max_bytes_;
  std::string rig_;
  std::FILE* file_ = nullptr;  // unbuffered: pending_ is the buffer, written in whole rows
  static constexpr std::size_t kPendingBytes = 256 * 1024;
  std::string pending_;  // capacity kPendingBytes, reserved once
  bool file_started_ = false;
  uint64_t file_bytes_ = 0, rows_in_file_ = 0;
  uint64_t rows_ = 0, gap_events_ = 0, missing_ = 0, out_of_order_ = 0;
  std::vector<std::string> files_;
  std::map<std::string, uint64_t, std::less<>> next_seq_;       // per rig: the seq expected next
  std::map<std::string, PortTableSample, std::less<>> tables_;  // per rig: the newest table
  std::string header_;                                          // empty until the first file starts
  std::optional<PortTableSample> columns_;  // named columns: the table they come from
};

}  // namespace hil::monitor
