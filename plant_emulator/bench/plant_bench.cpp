// hil-plant-bench: one plant step (RK4 incl. sensors) per plant through the Plant interface, and
// the same equations as a minimal hand-written loop; prints the abstraction-overhead ratio. Also
// the cost of a snapshot save + restore pair per plant.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/two_wheeled_robot.hpp"

namespace {

using hil::plant::Plant;
constexpr double kDt = 1e-4;
constexpr int kResetEvery = 1000;  // keeps the cart's pendulum off its stops, same in both loops

void run_plant(benchmark::State& state, Plant& plant, const std::vector<double>& x0) {
  plant.reset(x0);
  std::array<int32_t, 16> sensors{};
  const std::span<int32_t> s(sensors.data(), plant.sensor_count());
  const std::array<double, 2> both{0.05, 0.05};  // the robot's two motors take the same duty
  const std::span<const double> duty(both.data(), plant.actuator_count());
  int k = 0;
  for (auto _ : state) {
    if (++k == kResetEvery) {
      k = 0;
      plant.reset(x0);
    }
    plant.set_actuators(duty);
    plant.step(kDt);
    plant.read_sensors(s);
    benchmark::DoNotOptimize(sensors);
  }
}

void BM_Plant_rwp(benchmark::State& state) {
  hil::plant::ReactionWheelPendulum plant{hil::plant::RwpParams{}};
  run_plant(state, plant, {0.01, 0.0, 0.0, 0.0});
}
void BM_Plant_cart_pendulum(benchmark::State& state) {
  hil::plant::CartPendulum plant{hil::plant::CartPendulumParams{}};
  run_plant(state, plant, {0.0, 0.0, 0.01, 0.0});
}
void BM_Plant_two_wheeled_robot(benchmark::State& state) {
  hil::plant::TwoWheeledRobot plant{hil::plant::TwoWheeledRobotParams{}};
  run_plant(state, plant, {0.0, 0.01, 0.0, 0.0});
}

// A save_snapshot / restore_snapshot pair through the Plant interface (the storage is made at setup
// time): what replaying a run from a snapshot costs on the loop thread.
void run_snapshot(benchmark::State& state, Plant& plant) {
  const auto snapshot = plant.make_snapshot();
  const std::array<double, 1> duty{0.05};
  plant.set_actuators(duty);
  plant.step(kDt);
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant.save_snapshot(*snapshot));
    benchmark::DoNotOptimize(plant.restore_snapshot(*snapshot));
    benchmark::ClobberMemory();
  }
}

void BM_Snapshot_rwp(benchmark::State& state) {
  hil::plant::ReactionWheelPendulum plant{hil::plant::RwpParams{}};
  run_snapshot(state, plant);
}
void BM_Snapshot_cart_pendulum(benchmark::State& state) {
  hil::plant::CartPendulum plant{hil::plant::CartPendulumParams{}};
  run_snapshot(state, plant);
}
void BM_Snapshot_two_wheeled_robot(benchmark::State& state) {
  hil::plant::TwoWheeledRobot plant{hil::plant::TwoWheeledRobotParams{}};
  run_snapshot(state, plant);
}

// ---- The same equations, hand-written: plain doubles, no virtual calls, no Eigen. ----

std::int32_t wrap_counts(double angle, double counts_per_rad) {
  const double c = std::floor(angle * counts_per_rad);
  double w = std::fmod(c, 4294967296.0);
  if (w < 0) w += 4294967296.0;
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(w));
}

std::int32_t adc_code(double v, double lo, double per_unit, double max_code) {
  const double c = std::round((v - lo) * per_unit);
  if (c <= 0) return 0;
  if (c >= max_code) return static_cast<std::int32_t>(max_code);
  return static_cast<std::int32_t>(c);
}

template <int N, class F>
void rk4(double (&x)[N], double dt, F f) {
  double k1[N], k2[N], k3[N], k4[N], t[N];
  f(x, k1);
  for (int i = 0; i < N; ++i) t[i] = x[i] + 0.5 * dt * k1[i];
  f(t, k2);
  for (int i = 0; i < N; ++i) t[i] = x[i] + 0.5 * dt * k2[i];
  f(t, k3);
  for (int i = 0; i < N; ++i) t[i] = x[i] + dt * k3[i];
  f(t, k4);
  for (int i = 0; i < N; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

void BM_Hand_rwp(benchmark::State& state) {
  const hil::plant::RwpParams p;
  const double mgd = p.total_mass_kg() * p.gravity_m_s2 * p.com_distance_m;
  const double v = 0.05 * p.hbridge.supply_V;
  const double cpr_p = 8192 / (2 * std::numbers::pi), cpr_m = 2048 / (2 * std::numbers::pi);
  double x[4] = {0.01, 0, 0, 0};
  std::int32_t counts[2];
  int k = 0;
  const auto f = [&](const double(&s)[4], double(&d)[4]) {
    const double wm = s[3] - s[1];
    const double i = (v - p.gear_ratio * p.back_emf_V_s * wm) / p.armature_resistance_ohm;
    const double tau = p.gear_ratio * p.torque_constant_Nm_A * i - p.motor_friction_Nms * wm;
    d[0] = s[1];
    d[1] = (mgd * std::sin(s[0]) - p.pivot_friction_Nms * s[1] - tau) / p.pendulum_inertia_kgm2;
    d[2] = s[3];
    d[3] = tau / p.wheel_inertia_kgm2;
  };
  for (auto _ : state) {
    if (++k == kResetEvery) {
      k = 0;
      x[0] = 0.01;
      x[1] = x[2] = x[3] = 0;
    }
    rk4<4>(x, kDt, f);
    counts[0] = wrap_counts(x[0], cpr_p);
    counts[1] = wrap_counts(p.gear_ratio * (x[2] - x[0]), cpr_m);
    benchmark::DoNotOptimize(counts);
  }
}

void BM_Hand_cart_pendulum(benchmark::State& state) {
  const hil::plant::CartPendulumParams p;
  const double m = p.pendulum_mass_kg(), d = p.com_distance_m(), jo = p.pivot_inertia_kgm2();
  const double mgd = m * p.gravity_m_s2 * d;
  const double xref = 0.05 * p.servo_reference_m_per_unit;
  const double per_x = 4095 / 0.6, per_th = 4095 / 1.2;
  const double zone_x = p.travel_limit_m - p.cart_switch_zone_m;
  const double zone_th = p.angle_limit_rad - p.pendulum_switch_zone_rad;
  double x[4] = {0, 0, 0.01, 0};
  std::int32_t codes[3];
  int k = 0;
  const auto f = [&](const double(&s)[4], double(&dx)[4]) {
    const double xdd = (xref - s[0] - p.servo_a1_s * s[1]) / p.servo_a2_s2;
    dx[0] = s[1];
    dx[1] = xdd;
    dx[2] = s[3];
    dx[3] =
        (mgd * std::sin(s[2]) - p.pivot_friction_Nms * s[3] - m * d * std::cos(s[2]) * xdd) / jo;
  };
  for (auto _ : state) {
    if (++k == kResetEvery) {
      k = 0;
      x[0] = x[1] = x[3] = 0;
      x[2] = 0.01;
    }
    rk4<4>(x, kDt, f);
    // The plant checks its stops after every step: the same comparisons here.
    if (std::abs(x[0]) > p.travel_limit_m || std::abs(x[2]) > p.angle_limit_rad) x[2] = 0.01;
    codes[0] = adc_code(x[0], -0.3, per_x, 4095);
    codes[1] = adc_code(x[2], -0.6, per_th, 4095);
    codes[2] = (x[0] <= -zone_x ? 1 : 0) | (x[0] >= zone_x ? 2 : 0) | (x[2] <= -zone_th ? 4 : 0) |
               (x[2] >= zone_th ? 8 : 0);
    benchmark::DoNotOptimize(codes);
  }
}

void BM_Hand_two_wheeled_robot(benchmark::State& state) {
  const hil::plant::TwoWheeledRobotParams p;
  const double r = p.wheel_radius_m, w = p.track_width_m, L = p.com_height_m;
  const double a = (p.body_mass_kg + 2 * p.wheel_mass_kg) * r * r + 2 * p.wheel_inertia_kgm2;
  const double b = p.body_mass_kg * r * L, c = p.body_inertia_kgm2;
  const double mgl = p.body_mass_kg * p.gravity_m_s2 * L;
  const double y0 = p.wheel_mass_kg * w * w / 2 + p.wheel_inertia_kgm2 * w * w / (2 * r * r) +
                    p.wheel_inertia_kgm2 + p.body_yaw_inertia_kgm2;
  const double ky = p.body_mass_kg * L * L + p.body_roll_inertia_kgm2 - p.body_yaw_inertia_kgm2;
  const double g = w / (2 * r);
  const double v_left = 0.05 * p.hbridge.supply_V, v_right = v_left;
  const double n = p.motor.gear_ratio;
  const double cpr = 360 / (2 * std::numbers::pi);
  const double acc_lsb = 16384 / 9.80665, gyro_lsb = 131 * 180 / std::numbers::pi;
  // [theta, psi, theta_dot, psi_dot, yaw, yaw_rate]
  double x[6] = {0, 0.01, 0, 0, 0, 0};
  std::int32_t s[9];
  double t = 0, next_sample = 0;
  int k = 0;
  const auto f = [&](const double(&q)[6], double(&d)[6]) {
    const double wl = q[2] - g * q[5] + q[3], wr = q[2] + g * q[5] + q[3];
    const double kt = n * p.motor.torque_constant_Nm_A, ke = n * p.motor.back_emf_V_s;
    const double tl = kt * (v_left - ke * wl) / p.motor.resistance_ohm;
    const double tr = kt * (v_right - ke * wr) / p.motor.resistance_ohm;
    const double tau = tl + tr;
    const double sn = std::sin(q[1]), cs = std::cos(q[1]);
    const double r1 = tau - b * sn * q[3] * q[3], r2 = mgl * sn + ky * sn * cs * q[5] * q[5] + tau;
    const double bc = b * cs;
    const double det = a * c - bc * bc;
    d[0] = q[2];
    d[1] = q[3];
    d[2] = (c * r1 + bc * r2) / det;
    d[3] = (bc * r1 + a * r2) / det;
    d[4] = q[5];
    d[5] = (g * (tr - tl) - 2 * ky * sn * cs * q[3] * q[5]) / (y0 + ky * sn * sn);
  };
  const auto reg = [](double value, double lsb) {
    const double cnt = std::round(value * lsb);
    return cnt >= 32767 ? 32767 : cnt <= -32768 ? -32768 : static_cast<std::int32_t>(cnt);
  };
  for (auto _ : state) {
    if (++k == kResetEvery) {
      k = 0;
      x[0] = x[2] = x[3] = x[4] = x[5] = 0;
      x[1] = 0.01;
      t = next_sample = 0;
    }
    rk4<6>(x, kDt, f);
    t += kDt;
    s[0] = wrap_counts(x[0] - g * x[4] + x[1], cpr);
    s[1] = wrap_counts(x[0] + g * x[4] + x[1], cpr);
    // The IMU holds its registers between samples (1 kHz): the specific force is evaluated only
    // at a sample instant, as the plant does.
    if (t >= next_sample) {
      double d[6];
      f(x, d);
      const double sn = std::sin(x[1]), cs = std::cos(x[1]), l = p.imu_distance_m;
      const double fx = r * d[2] - l * (d[3] * cs - x[3] * x[3] * sn) + x[5] * x[5] * l * sn;
      const double fy = r * x[2] * x[5] + l * (-d[5] * sn - 2 * x[5] * x[3] * cs);
      const double fz = -l * (d[3] * sn + x[3] * x[3] * cs) + p.gravity_m_s2;
      s[2] = reg(fx * cs + fz * sn, acc_lsb);
      s[3] = reg(fy, acc_lsb);
      s[4] = reg(-fx * sn + fz * cs, acc_lsb);
      s[5] = reg(x[5] * sn, gyro_lsb);
      s[6] = reg(-x[3], gyro_lsb);
      s[7] = reg(x[5] * cs, gyro_lsb);
      next_sample = (std::floor(t * 1000.0) + 1) / 1000.0;
    }
    s[8] = adc_code(p.hbridge.supply_V, 0.0, 1023 / 10.0, 1023);
    benchmark::DoNotOptimize(s);
  }
}

BENCHMARK(BM_Plant_rwp);
BENCHMARK(BM_Hand_rwp);
BENCHMARK(BM_Plant_cart_pendulum);
BENCHMARK(BM_Hand_cart_pendulum);
BENCHMARK(BM_Plant_two_wheeled_robot);
BENCHMARK(BM_Hand_two_wheeled_robot);
BENCHMARK(BM_Snapshot_rwp);
BENCHMARK(BM_Snapshot_cart_pendulum);
BENCHMARK(BM_Snapshot_two_wheeled_robot);

// Collects the CPU time per iteration of every run so that the ratios can be printed at the end:
// the median over the repetitions (--benchmark_repetitions=N; the machine may be loaded, so
// compare within one run and repeat), and the spread of the per-repetition ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      if (run.run_type == Run::RT_Iteration) {
        ns_[run.run_name.function_name].push_back(run.GetAdjustedCPUTime());
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    if (ns_.empty()) {
      // --benchmark_report_aggregates_only hands the reporter no single repetitions.
      std::printf(
          "\nno per-repetition times to compare: run without "
          "--benchmark_report_aggregates_only for the ratios\n");
      return;
    }
    std::printf(
        "\nplant step incl. sensors (target <= 300 ns) and interface/hand-written ratio "
        "(target <= 1.3), CPU time, median of %zu repetition(s):\n",
        ns_.empty() ? std::size_t{0} : ns_.begin()->second.size());
    for (const char* plant : {"rwp", "cart_pendulum", "two_wheeled_robot"}) {
      const auto a = ns_.find(std::string("BM_Plant_") + plant);
      const auto b = ns_.find(std::string("BM_Hand_") + plant);
      if (a == ns_.end() || b == ns_.end()) continue;
      // Ratio of the i-th repetitions (run one after the other unless interleaved).
      std::vector<double> ratios;
      for (std::size_t i = 0; i < std::min(a->second.size(), b->second.size()); ++i) {
        ratios.push_back(a->second[i] / b->second[i]);
      }
      const double plant_ns = median(a->second), hand_ns = median(b->second);
      std::printf(
          "  %-18s %7.1f ns   hand-written %7.1f ns   ratio %.2f   (per repetition %.2f .. "
          "%.2f)\n",
          plant, plant_ns, hand_ns, plant_ns / hand_ns,
          *std::min_element(ratios.begin(), ratios.end()),
          *std::max_element(ratios.begin(), ratios.end()));
    }
  }

 private:
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  std::map<std::string, std::vector<double>> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
