#pragma once
// Numeric columns of a CSV file with a header line, picked by name or by 0-based index: the one
// reader for recordings (the monitor's --record, a real rig's logger, a spreadsheet export).
// Lines starting with '#' and blank lines are skipped. Every error names the file, the line and
// the column: "run.csv:17: column y_m: not a number: 'abc'".
#include <filesystem>
#include <string>
#include <vector>

namespace hil::rt {

struct CsvColumns {
  std::vector<std::string> names;           // as the header spells them, in the asked order
  std::vector<std::vector<double>> values;  // values[k] is column k, one entry per data row
  std::vector<std::size_t> line_numbers;    // the file line of each data row (1-based)
};

// Throws hil::rt::ConfigError (a bad input: exit code 2) for a missing file, no header, an unknown
// column (the message lists the header's columns), a short row, or a cell that is not a finite
// number.
CsvColumns read_csv_columns(const std::filesystem::path& file,
                            const std::vector<std::string>& columns);

}  // namespace hil::rt
