#pragma once
// An identification run: every ARX or ARMAX structure in the given order ranges estimated on the
// estimation data and judged on it and on the validation data (model_criteria.hpp).
#include <cstddef>
#include <optional>
#include <vector>

#include "hil/model/armax.hpp"
#include "hil/model/io_data.hpp"
#include "hil/model/model_criteria.hpp"
#include "hil/model/polynomial_model.hpp"

namespace hil::model {

struct DataFit {
  std::size_t counted = 0;
  double loss = 0.0;                    // mean squared one-step error
  double fit_one_step_percent = 0.0;    // %FIT of the one-step prediction
  double fit_simulation_percent = 0.0;  // %FIT of the simulation from u alone
  CorrelationTest whiteness, independence;
};

struct IdentifiedModel {
  PolynomialModel model;
  std::optional<ArmaxReport> armax;  // ARMAX only
  InformationCriteria criteria;      // on the estimation data
  DataFit estimation;
  std::optional<DataFit> validation;
};

struct OrderRange {
  int first = 0, last = 0;
};

struct IdentifyRequest {
  bool armax = false;
  OrderRange na{2, 2}, nb{2, 2}, nc{0, 0}, nk{1, 1};
  std::size_t lags = 25;  // residual test lags
  ArmaxOptions armax_options;
};

DataFit judge(const PolynomialModel& m, const IoData& data, std::size_t lags);

// One model per combination of orders, in the order na, nb, nc, nk (the last fastest), all
// counting the same estimation samples (from the largest first_predicted_sample() on).
// validation may be empty (no samples): then no validation figures.
std::vector<IdentifiedModel> identify(const IoData& estimation, const IoData& validation,
                                      const IdentifyRequest& request);

// The index of the smallest AIC / FPE.
std::size_t best_by_aic(const std::vector<IdentifiedModel>& models);
std::size_t best_by_fpe(const std::vector<IdentifiedModel>& models);

}  // namespace hil::model
