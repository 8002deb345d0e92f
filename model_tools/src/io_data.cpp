#include "hil/model/io_data.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/QR>

#include "hil/rt/config_error.hpp"
#include "hil/rt/csv_columns.hpp"

namespace hil::model {
namespace {

// A bad data file is bad input: hil::rt::ConfigError, exit code 2.
rt::ConfigError bad_file(const std::string& message) {
  return rt::ConfigError("", "", message);
}

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Rows evenly spaced: their period, else an error naming the first irregular row.
double uniform_period_s(const rt::CsvColumns& c, const std::filesystem::path& file) {
  const auto& t = c.values[2];
  if (t.size() < 2) throw bad_file(file.string() + ": fewer than 2 rows");
  const double period_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(period_s > 0.0)) {
    throw bad_file(file.string() + ": column " + c.names[2] + " does not increase");
  }
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (std::abs(t[i] - t[i - 1] - period_s) > 0.01 * period_s) {
      throw bad_file(file.string() + ":" + std::to_string(c.line_numbers[i]) + ": column " +
                     c.names[2] + ": step " + std::to_string(t[i] - t[i - 1]) +
                     " s, the mean step is " + std::to_string(period_s) +
                     " s; give --ts to resample the rows at a fixed period");
    }
  }
  return period_s;
}

// The last row at or before each k * period after the first row.
IoData resample(const rt::CsvColumns& c, double period_s, const std::filesystem::path& file) {
  const auto& t = c.values[2];
  std::vector<double> u, y;
  std::size_t row = 0;
  for (std::size_t k = 0;; ++k) {
    const double at_s = t.front() + static_cast<double>(k) * period_s;
    if (at_s > t.back() + 1e-9 * period_s) break;
    while (row + 1 < t.size() && t[row + 1] <= at_s + 1e-9 * period_s) {
      if (t[row + 1] < t[row]) {
        throw bad_file(file.string() + ":" + std::to_string(c.line_numbers[row + 1]) + ": column " +
                       c.names[2] + " goes back in time");
      }
      ++row;
    }
    u.push_back(c.values[0][row]);
    y.push_back(c.values[1][row]);
  }
  IoData d;
  d.u = to_vector(u);
  d.y = to_vector(y);
  d.sample_time_s = period_s;
  return d;
}

}  // namespace

IoData read_io_csv(const std::filesystem::path& file, const IoCsvOptions& options) {
  if (options.input_column.empty() || options.output_column.empty()) {
    throw std::invalid_argument("--input and --output name the data's columns");
  }
  if (options.time_column.empty() && !(options.sample_time_s > 0.0)) {
    throw std::invalid_argument("without --time, --ts gives the rows' sample time");
  }
  std::vector<std::string> columns{options.input_column, options.output_column};
  if (!options.time_column.empty()) columns.push_back(options.time_column);
  const auto c = rt::read_csv_columns(file, columns);
  IoData d;
  if (options.time_column.empty()) {
    d.u = to_vector(c.values[0]);
    d.y = to_vector(c.values[1]);
    d.sample_time_s = options.sample_time_s;
  } else if (options.sample_time_s > 0.0) {
    d = resample(c, options.sample_time_s, file);
  } else {
    d.sample_time_s = uniform_period_s(c, file);
    d.u = to_vector(c.values[0]);
    d.y = to_vector(c.values[1]);
  }
  d.input_name = c.names[0];
  d.output_name = c.names[1];
  return d;
}

void check_identifiable(const IoData& data, std::size_t parameters, const std::string& what) {
  const auto n = static_cast<std::size_t>(data.y.size());
  if (data.u.size() != data.y.size())
    throw std::invalid_argument(what + ": u and y differ in length");
  if (n < 2 * parameters + 10) {
    throw std::invalid_argument(what + ": " + std::to_string(n) + " samples; a model with " +
                                std::to_string(parameters) + " parameters needs at least " +
                                std::to_string(2 * parameters + 10));
  }
  if (!data.u.allFinite() || !data.y.allFinite()) {
    throw std::invalid_argument(what + ": the data has NaN or infinite samples");
  }
  const auto constant = [](const Eigen::VectorXd& v) {
    return (v.array() - v(0)).abs().maxCoeff() <= 1e-12 * std::max(1.0, std::abs(v(0)));
  };
  if (constant(data.u)) {
    throw std::invalid_argument(what + ": the input " + data.input_name +
                                " is constant: it excites nothing");
  }
  if (constant(data.y)) {
    throw std::invalid_argument(what + ": the output " + data.output_name + " is constant");
  }
}

IoSplit split_io(const IoData& data, std::size_t estimation_samples,
                 std::size_t validation_samples) {
  const auto n = static_cast<std::size_t>(data.y.size());
  if (estimation_samples == 0 || estimation_samples >= n) {
    throw std::invalid_argument("--estimation " + std::to_string(estimation_samples) +
                                ": out of range; allowed [1, " + std::to_string(n - 1) +
                                "] (the data has " + std::to_string(n) + " samples)");
  }
  const std::size_t rest = n - estimation_samples;
  if (validation_samples > rest) {
    throw std::invalid_argument("--validation " + std::to_string(validation_samples) +
                                ": out of range; allowed [0, " + std::to_string(rest) + "]");
  }
  const std::size_t v = validation_samples == 0 ? rest : validation_samples;
  const auto e = static_cast<Eigen::Index>(estimation_samples);
  IoSplit s{data, data};
  s.estimation.u = data.u.head(e);
  s.estimation.y = data.y.head(e);
  s.validation.u = data.u.segment(e, static_cast<Eigen::Index>(v));
  s.validation.y = data.y.segment(e, static_cast<Eigen::Index>(v));
  return s;
}

Eigen::Vector2d remove_means(IoData& data) {
  const Eigen::Vector2d means{data.u.mean(), data.y.mean()};
  data.u.array() -= means(0);
  data.y.array() -= means(1);
  return means;
}

void detrend(IoData& data) {
  const Eigen::Index n = data.y.size();
  Eigen::MatrixXd line(n, 2);
  line.col(0).setOnes();
  line.col(1) = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1));
  const auto qr = line.colPivHouseholderQr();
  data.u -= line * qr.solve(data.u);
  data.y -= line * qr.solve(data.y);
}

}  // namespace hil::model
