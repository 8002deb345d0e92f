#include "hil/rt/csv_columns.hpp"

#include "hil/rt/config_error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace hil::rt {
namespace {

// A bad data file is bad input, like a bad configuration file: exit code 2, nothing run.
ConfigError bad_file(const std::string& message) {
  return ConfigError("", "", message);
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"'))
    s.remove_suffix(1);
  return s;
}

bool is_skipped(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

// The header index of `column`: its name, else a 0-based index.
std::size_t column_index(const std::vector<std::string_view>& header, const std::string& column,
                         const std::string& where) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (trim(header[i]) == column) return i;
  }
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(column.data(), column.data() + column.size(), index);
  if (ec == std::errc{} && end == column.data() + column.size() && index < header.size()) {
    return index;
  }
  std::string allowed;
  for (const auto& h : header) allowed += (allowed.empty() ? "" : ", ") + std::string(trim(h));
  throw bad_file(where + ": no column '" + column + "'; the header has " + allowed +
                 " (or a 0-based index below " + std::to_string(header.size()) + ")");
}

double finite_cell(std::string_view cell, const std::string& where, const std::string& column) {
  cell = trim(cell);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || ec != std::errc{} || end != cell.data() + cell.size()) {
    throw bad_file(where + ": column " + column + ": not a number: '" +
                   std::string(cell.substr(0, 40)) + "'");
  }
  if (!std::isfinite(v)) {
    throw bad_file(where + ": column " + column + ": " + std::string(cell) +
                   ": not finite; allowed a finite number");
  }
  return v;
}

}  // namespace

CsvColumns read_csv_columns(const std::filesystem::path& file,
                            const std::vector<std::string>& columns) {
  std::ifstream in(file);
  if (!in) throw bad_file(file.string() + ": cannot open for reading");
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line) && (++line_no, is_skipped(line))) {
  }
  if (!in) throw bad_file(file.string() + ": no header line");
  const auto header = split_cells(line);
  const std::string header_where = file.string() + ":" + std::to_string(line_no);
  CsvColumns out;
  std::vector<std::size_t> index;
  for (const auto& c : columns) {
    index.push_back(column_index(header, c, header_where));
    out.names.emplace_back(trim(header[index.back()]));
  }
  out.values.resize(columns.size());
  while (std::getline(in, line)) {
    ++line_no;
    if (is_skipped(line)) continue;
    const auto cells = split_cells(line);
    const std::string where = file.string() + ":" + std::to_string(line_no);
    for (std::size_t k = 0; k < index.size(); ++k) {
      if (index[k] >= cells.size()) {
        throw bad_file(where + ": " + std::to_string(cells.size()) + " cells; column " +
                       out.names[k] + " is cell " + std::to_string(index[k] + 1));
      }
      out.values[k].push_back(finite_cell(cells[index[k]], where, out.names[k]));
    }
    out.line_numbers.push_back(line_no);
  }
  return out;
}

}  // namespace hil::rt
