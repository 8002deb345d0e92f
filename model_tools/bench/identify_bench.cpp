// hil-identify-bench: the cost of identification on the paper's data size (1500 samples: 1000 to
// estimate, 500 to validate) beside a reference in the same run: one bare Householder QR solve
// of the same ARX regression (what least squares costs at the least).
#include <benchmark/benchmark.h>

#include <random>

#include <Eigen/QR>

#include "hil/model/arx.hpp"
#include "hil/model/identification.hpp"

namespace {

using hil::model::IoData;

// ARMAX(2,2,2,1) data with a random binary input: the sweeps' models are not all exact.
IoData data(int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  IoData d;
  d.sample_time_s = 0.01;
  d.u.resize(n);
  d.y.resize(n);
  double e1 = 0, e2 = 0;
  for (int t = 0; t < n; ++t) {
    d.u(t) = (rng() & 1) != 0 ? 1.0 : -1.0;
    const double e = noise(rng);
    d.y(t) = e - 0.6 * e1 + 0.2 * e2;
    if (t >= 1) d.y(t) += 1.5 * d.y(t - 1) + d.u(t - 1);
    if (t >= 2) d.y(t) += -0.7 * d.y(t - 2) + 0.5 * d.u(t - 2);
    e2 = e1;
    e1 = e;
  }
  return d;
}

const IoData kAll = data(1500);
const IoData kEst{kAll.u.head(1000), kAll.y.head(1000), 0.01};
const IoData kVal{kAll.u.tail(500), kAll.y.tail(500), 0.01};

void BM_ReferenceBareQrSolveArx221(benchmark::State& state) {
  Eigen::MatrixXd phi(998, 4);
  for (Eigen::Index t = 2; t < 1000; ++t) {
    phi.row(t - 2) << -kEst.y(t - 1), -kEst.y(t - 2), kEst.u(t - 1), kEst.u(t - 2);
  }
  const Eigen::VectorXd target = kEst.y.tail(998);
  for (auto _ : state) benchmark::DoNotOptimize(phi.householderQr().solve(target).eval());
}
BENCHMARK(BM_ReferenceBareQrSolveArx221);

void BM_Arx221(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(hil::model::estimate_arx(kEst, {2, 2, 0, 1}));
}
BENCHMARK(BM_Arx221);

// Estimated and judged on both parts (criteria, fits, residual tests), as hil-model runs it.
void BM_ArxSweepTo4(benchmark::State& state) {
  hil::model::IdentifyRequest r;
  r.na = {1, 4};
  r.nb = {1, 4};
  for (auto _ : state) benchmark::DoNotOptimize(hil::model::identify(kEst, kVal, r));
  state.counters["models"] = 16;
}
BENCHMARK(BM_ArxSweepTo4)->Unit(benchmark::kMillisecond);

void BM_Armax2211(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(hil::model::estimate_armax(kEst, {2, 2, 1, 1}));
}
BENCHMARK(BM_Armax2211)->Unit(benchmark::kMillisecond);

void BM_ArmaxSweepTo4(benchmark::State& state) {
  hil::model::IdentifyRequest r;
  r.armax = true;
  r.na = {1, 4};
  r.nb = {1, 4};
  r.nc = {1, 4};
  for (auto _ : state) benchmark::DoNotOptimize(hil::model::identify(kEst, kVal, r));
  state.counters["models"] = 64;
}
BENCHMARK(BM_ArmaxSweepTo4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
