#include "hil/model/identification.hpp"

#include <algorithm>
#include <stdexcept>

#include "hil/model/arx.hpp"

namespace hil::model {

DataFit judge(const PolynomialModel& m, const IoData& data, std::size_t lags) {
  const std::size_t first = first_predicted_sample(m.orders);
  const Eigen::VectorXd e = prediction_errors(m, data);
  DataFit f;
  f.counted = static_cast<std::size_t>(data.y.size()) - first;
  f.loss =
      e.tail(static_cast<Eigen::Index>(f.counted)).squaredNorm() / static_cast<double>(f.counted);
  f.fit_one_step_percent = fit_percent(data.y, data.y - e, first);
  f.fit_simulation_percent = fit_percent(data.y, simulate(m, data), first);
  f.whiteness = residual_whiteness(e, first, lags);
  f.independence = input_independence(e, data.u, first, lags);
  return f;
}

namespace {

IdentifiedModel estimate_one(const IoData& estimation, const IoData& validation,
                             const PolynomialOrders& o, const IdentifyRequest& request) {
  IdentifiedModel out;
  if (o.armax()) {
    auto r = estimate_armax(estimation, o, request.armax_options);
    out.model = std::move(r.model);
    out.armax = r.report;
  } else {
    out.model = estimate_arx(estimation, o);
  }
  const auto& m = out.model;
  out.criteria = information_criteria(m.loss * static_cast<double>(m.residual_count),
                                      m.residual_count, o.parameter_count());
  out.estimation = judge(m, estimation, request.lags);
  if (validation.y.size() > static_cast<Eigen::Index>(first_predicted_sample(o)) + 2) {
    out.validation = judge(m, validation, request.lags);
  }
  return out;
}

void check_range(const OrderRange& r, const char* option) {
  if (r.first > r.last) {
    throw std::invalid_argument(std::string(option) + " " + std::to_string(r.first) + ":" +
                                std::to_string(r.last) + ": the range is empty");
  }
}

}  // namespace

std::vector<IdentifiedModel> identify(const IoData& estimation, const IoData& validation,
                                      const IdentifyRequest& request) {
  check_range(request.na, "--na");
  check_range(request.nb, "--nb");
  check_range(request.nc, "--nc");
  check_range(request.nk, "--nk");
  if (request.armax && request.nc.first < 1) {
    throw std::invalid_argument("--model armax needs --nc >= 1");
  }
  if (!request.armax && (request.nc.first != 0 || request.nc.last != 0)) {
    throw std::invalid_argument("--nc is for --model armax; ARX has no C polynomial");
  }
  std::vector<PolynomialOrders> structures;
  for (int na = request.na.first; na <= request.na.last; ++na) {
    for (int nb = request.nb.first; nb <= request.nb.last; ++nb) {
      for (int nc = request.nc.first; nc <= request.nc.last; ++nc) {
        for (int nk = request.nk.first; nk <= request.nk.last; ++nk) {
          structures.push_back({na, nb, nc, nk});
        }
      }
    }
  }
  // Every structure counts the same samples, so that their AIC and FPE compare: a model with a
  // shorter regressor skips the samples the longest one needs.
  std::size_t first_common = 0;
  for (const auto& o : structures) first_common = std::max(first_common, first_predicted_sample(o));
  std::vector<IdentifiedModel> out;
  for (const auto& o : structures) {
    const auto skip = static_cast<Eigen::Index>(first_common - first_predicted_sample(o));
    IoData common = estimation;
    common.u = estimation.u.tail(std::max<Eigen::Index>(0, estimation.u.size() - skip));
    common.y = estimation.y.tail(std::max<Eigen::Index>(0, estimation.y.size() - skip));
    out.push_back(estimate_one(common, validation, o, request));
  }
  return out;
}

namespace {

// The index of the model with the smallest criterion.
std::size_t smallest(const std::vector<IdentifiedModel>& models,
                     double InformationCriteria::*criterion) {
  const auto it = std::min_element(models.begin(), models.end(), [&](const auto& a, const auto& b) {
    return a.criteria.*criterion < b.criteria.*criterion;
  });
  return static_cast<std::size_t>(it - models.begin());
}

}  // namespace

std::size_t best_by_aic(const std::vector<IdentifiedModel>& models) {
  return smallest(models, &InformationCriteria::aic);
}

std::size_t best_by_fpe(const std::vector<IdentifiedModel>& models) {
  return smallest(models, &InformationCriteria::fpe);
}

}  // namespace hil::model
