#include "hil/model/state_space.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace hil::model {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto at = s.find(sep, start);
    parts.push_back(
        trim(s.substr(start, at == std::string_view::npos ? s.size() - start : at - start)));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

double parse_number(const std::string& item, std::string_view what, std::string_view text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(item.c_str(), &end);
  if (item.empty() || end != item.c_str() + item.size() || errno != 0 || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " = \"" + std::string(text) + "\": \"" + item +
                                "\" is not a finite number; allowed rows separated by ';', "
                                "finite numbers separated by ','");
  }
  return v;
}

}  // namespace

Eigen::MatrixXd parse_matrix(std::string_view text, std::string_view what) {
  const auto rows = split(text, ';');
  std::vector<std::vector<double>> values;
  for (const auto& row : rows) {
    std::vector<double> r;
    for (const auto& item : split(row, ',')) r.push_back(parse_number(item, what, text));
    values.push_back(std::move(r));
  }
  const std::size_t cols = values.front().size();
  for (const auto& r : values) {
    if (r.size() != cols) {
      throw std::invalid_argument(std::string(what) + " = \"" + std::string(text) +
                                  "\": rows have different lengths; allowed a rectangular matrix");
    }
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = values[i][j];
    }
  }
  return m;
}

Eigen::VectorXd parse_vector(std::string_view text, std::string_view what) {
  const auto items = split(text, ',');
  Eigen::VectorXd v(static_cast<Eigen::Index>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = parse_number(items[i], what, text);
  }
  return v;
}

}  // namespace hil::model
