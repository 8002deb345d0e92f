#pragma once
// Input-output data for identification: one input u and one output y sampled every
// sample_time_s, and the preprocessing the seed 001 paper used (mean removal, detrending, an
// estimation/validation split).
#include <cstddef>
#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace hil::model {

struct IoData {
  Eigen::VectorXd u;
  Eigen::VectorXd y;
  double sample_time_s = 0.0;
  std::string input_name = "u", output_name = "y";
};

struct IoCsvOptions {
  std::string input_column, output_column;
  std::string time_column;     // empty: rows are samples already, sample_time_s must be given
  double sample_time_s = 0.0;  // with time_column: resample at this period (0 = the rows' own)
};

// Reads two columns of a CSV (hil::rt::read_csv_columns). With a time column and a sample time,
// takes at each k * sample_time_s the last row at or before it (what a sampler holding its
// input sees); without a sample time, the rows must be evenly spaced to 1 %. Throws
// hil::rt::ConfigError naming the file, line and column, std::invalid_argument for bad options.
IoData read_io_csv(const std::filesystem::path& file, const IoCsvOptions& options);

// Throws std::invalid_argument if the data cannot identify a model with `parameters`
// parameters: fewer than 2 * parameters + 10 samples, or a constant input or output.
void check_identifiable(const IoData& data, std::size_t parameters, const std::string& what);

struct IoSplit {
  IoData estimation, validation;
};
// The first `estimation_samples` samples, then the next `validation_samples` (0 = the rest).
IoSplit split_io(const IoData& data, std::size_t estimation_samples,
                 std::size_t validation_samples);

// Subtracts each signal's mean (the paper's "removing the mean"); returns the means.
Eigen::Vector2d remove_means(IoData& data);
// Subtracts each signal's least-squares straight line.
void detrend(IoData& data);

}  // namespace hil::model
