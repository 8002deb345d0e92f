// The run's trace at a scenario's exact period (trace_period_s) and its CSV form (--trace-csv),
// the input of hil-model identify.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "fake_clock.hpp"
#include "fake_dut_link.hpp"
#include "fake_plant.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/run_trace.hpp"
#include "hil/rig/scenario_run.hpp"
#include "hil/rt/config_error.hpp"

namespace {

TEST(RunTrace, ItsCsvHasNamedColumnsWithUnitsAndEmptyCellsForNonFiniteValues) {
  hil::rig::RunTrace trace(10, 2);  // a point every 2 steps
  for (int k = 0; k < 6; ++k) {
    const double duty[1] = {0.1 * k};
    const double state[2] = {1.0 * k, k == 5 ? std::numeric_limits<double>::quiet_NaN() : -1.0};
    trace.record(0.01 * (k + 1), 0.5 * k, duty, 1, state, 2);
  }
  const auto j = trace.to_json("pendulum angle from upright", "deg", 2.0, {"cart_reference"},
                               {"x_m", "theta_rad"});
  std::ostringstream csv;
  hil::rig::write_trace_csv(j, csv);
  EXPECT_EQ(csv.str(),
            "time_s,pendulum_angle_from_upright_deg,cart_reference_duty,x_m,theta_rad\n"
            "0.02,1,0.05,1,-1\n"  // the state at the block's end, the duty's mean over it
            "0.04,3,0.25,3,-1\n"
            "0.06,5,0.45,5,\n");
}

hil::rig::Scenario traced_every(double period_s) {
  hil::rig::Scenario s;
  s.file = "traced.toml";
  s.plant = "rwp";
  s.duration_s = 10.0;
  s.trace_period_s = period_s;
  return s;
}

std::string trace_error(double period_s, uint64_t planned_steps) {
  hil::test::FakeClock clock;
  hil::test::FakeDutLink link(clock);
  hil::test::FakePlant plant;
  try {
    hil::rig::ScenarioRun run(traced_every(period_s), {}, plant,
                              hil::plant::find_plant("rwp").judged, link, true, 1e-4,
                              planned_steps);
  } catch (const hil::rt::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunTrace, AScenarioPeriodIsExactOrAnErrorNamingTheKey) {
  hil::test::FakeClock clock;
  hil::test::FakeDutLink link(clock);
  hil::test::FakePlant plant;
  hil::rig::ScenarioRun run(traced_every(0.01), {}, plant, hil::plant::find_plant("rwp").judged,
                            link, true, 1e-4, 100'000);
  EXPECT_EQ(run.hooks().trace->every(), 100u);  // 10 ms of 0.1 ms steps, exactly
  const std::string not_whole = trace_error(0.00015, 100'000);
  EXPECT_NE(not_whole.find("traced.toml: scenario.trace_period_s = 0.00015"), std::string::npos)
      << not_whole;
  EXPECT_NE(not_whole.find("a multiple of 0.0001 s"), std::string::npos) << not_whole;
  const std::string too_many = trace_error(0.001, 100'000);  // 10000 points > 4000
  EXPECT_NE(too_many.find("10000 points over the run; the trace holds 4000"), std::string::npos)
      << too_many;
  EXPECT_NE(too_many.find(">= 0.0025 s"), std::string::npos) << too_many;
  EXPECT_EQ(trace_error(0.0025, 100'000), "");
}

}  // namespace
