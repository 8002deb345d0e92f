// Closed loop with the firmware controllers, offline.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hil/fw/complementary_filter.hpp"
#include "hil/fw/robot_lqr_controller.hpp"
#include "hil/fw/tustin_pid.hpp"
#include "hil/link/frames.hpp"
#include "hil/model/closed_loop_sim.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/angle.hpp"

namespace hil::model {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

TEST(ClosedLoopSim, RwpLqrBalancesFrom5Degrees) {
  auto plant = plant::make_plant("rwp", kPresets / "rwp.toml");
  auto controller = plant::make_reference_controller(*plant);
  SimOptions o;
  o.duration_s = 3.0;
  std::ostringstream csv;
  const auto r = run_closed_loop(*plant, *controller, o, &csv);
  EXPECT_EQ(r.steps, 30000U);
  EXPECT_LT(std::abs(r.final_balance_angle_rad), 0.01);
  EXPECT_NE(csv.str().find("time_s,theta_rad,theta_dot_rad_s"), std::string::npos);
}

// From hanging (exactly, as the rig's --initial-angle-deg 180 puts it) the swing-up pumps the
// pendulum over in about 6 s and the LQR holds it upright to the end.
TEST(ClosedLoopSim, RwpSwingUpFromHangingIsUprightWithin15SecondsAndStays) {
  auto plant = plant::make_plant("rwp", kPresets / "rwp.toml");
  std::vector<double> x0(plant->state().size(), 0.0);
  x0[0] = 3.141592653589793;
  plant->reset(x0);
  auto controller = plant::make_reference_controller(*plant, 0.0, "swing_up");
  SimOptions o;
  o.duration_s = 20.0;
  std::ostringstream csv;
  o.csv_decimation = 50;  // 200 Hz rows
  const auto r = run_closed_loop(*plant, *controller, o, &csv);
  // The last time |theta| was above 0.5 deg, from the CSV (theta_rad is the first state).
  double last_above_s = -1.0;
  std::istringstream rows(csv.str());
  std::string line;
  std::getline(rows, line);  // header
  while (std::getline(rows, line)) {
    const double t = std::stod(line);
    const double theta = std::stod(line.substr(line.find(',') + 1));
    const double wrapped = rt::wrap_angle_rad(theta);
    if (std::abs(wrapped) > 0.5 * 0.017453292519943295) last_above_s = t;
  }
  std::printf("rwp swing-up from hanging: last above 0.5 deg at %.3f s, final %.5f rad\n",
              last_above_s, r.final_balance_angle_rad);
  EXPECT_GT(last_above_s, 3.0);   // it really had to swing
  EXPECT_LT(last_above_s, 15.0);  // upright within 15 s, and held to the end
  EXPECT_LT(std::abs(r.final_balance_angle_rad), 0.5 * 0.017453292519943295);
}

TEST(ClosedLoopSim, CartPendulumStateFeedbackBalancesFrom3Degrees) {
  auto plant = plant::make_plant("cart_pendulum", kPresets / "cart_pendulum.toml");
  auto controller = plant::make_reference_controller(*plant);
  SimOptions o;
  o.duration_s = 5.0;
  const auto r = run_closed_loop(*plant, *controller, o, nullptr);
  EXPECT_LT(std::abs(r.final_balance_angle_rad), 0.01);
  EXPECT_LT(r.max_abs_balance_angle_rad, 0.5236);  // never reached the stop
}

TEST(ClosedLoopSim, RobotPaperPidFallsWithTheFirstMotor) {
  // The paper's practical result: with the first motor the robot falls in under 2 s. (Its claim
  // that the second motor fixes it is not reproduced in closed loop with the discrete PID; the
  // figures are printed and discussed in docs/models.md.)
  SimOptions o;
  o.duration_s = 2.0;
  const auto run_preset = [&](const char* preset) {
    auto plant = plant::make_plant("two_wheeled_robot", kPresets / preset);
    auto controller = plant::make_reference_controller(*plant, 0.0, "paper");
    return run_closed_loop(*plant, *controller, o, nullptr);
  };
  const auto weak = run_preset("two_wheeled_robot.toml");
  const auto paper2 = run_preset("two_wheeled_robot_paper_motor2.toml");
  const auto physical2 = run_preset("two_wheeled_robot_motor2.toml");
  std::printf(
      "robot PID, max |psi| over 2 s from 2 deg: motor 1 %.3f rad, paper model motor 2 "
      "%.3f rad, physical model motor 2 %.3f rad\n",
      weak.max_abs_balance_angle_rad, paper2.max_abs_balance_angle_rad,
      physical2.max_abs_balance_angle_rad);
  EXPECT_GT(weak.max_abs_balance_angle_rad, 1.0);  // fell
  EXPECT_TRUE(std::isfinite(paper2.max_abs_balance_angle_rad));
  EXPECT_TRUE(std::isfinite(physical2.max_abs_balance_angle_rad));
}

// The reference controller with its output applied one control period late (out[n] is written
// at the next sample instant), as a slow DUT would.
class OnePeriodLate final : public fw::Controller {
 public:
  explicit OnePeriodLate(std::unique_ptr<fw::Controller> inner) : inner_(std::move(inner)) {}
  std::string_view name() const noexcept override { return "one period late"; }
  double control_period_s() const noexcept override { return inner_->control_period_s(); }
  std::size_t actuator_count() const noexcept override { return inner_->actuator_count(); }
  void on_sensor(std::uint32_t seq, std::span<const std::int32_t> s) noexcept override {
    inner_->on_sensor(seq, s);
  }
  bool has_sensor() const noexcept override { return inner_->has_sensor(); }
  std::uint32_t sensor_seq_used() const noexcept override { return inner_->sensor_seq_used(); }
  double tilt_rad() const noexcept override { return inner_->tilt_rad(); }
  std::size_t compute(std::span<double> duty) noexcept override {
    const std::size_t n = std::min(duty.size(), inner_->actuator_count());
    std::array<double, link::kMaxChannels> next{};
    inner_->compute(std::span<double>(next.data(), n));
    for (std::size_t i = 0; i < n; ++i) duty[i] = pending_[i];
    pending_ = next;
    return n;
  }
  void reset() noexcept override {
    inner_->reset();
    pending_ = {};
  }

 private:
  std::unique_ptr<fw::Controller> inner_;
  std::array<double, link::kMaxChannels> pending_{};
};

TEST(ClosedLoopSim, RobotMotor2FallsAlsoWhenThePidOutputIsLate) {
  // The linear analysis (robot_discrete_pid_test.cpp) finds the sampled motor-2 loop stable when
  // the PID output is applied one period late (largest |z| 0.961). The emulated loop does not
  // follow it from 2 deg: the 6 V clamp (2 deg asks for 7.7 V at once) with the unprotected
  // integrator topples it either way, with both motors (RobotMotor2Cause below separates the
  // causes). Pinned so that a change of this behaviour is seen; docs/models.md.
  SimOptions o;
  o.duration_s = 5.0;
  const auto run_preset = [&](const char* preset, bool late) {
    auto plant = plant::make_plant("two_wheeled_robot", kPresets / preset);
    auto controller = plant::make_reference_controller(*plant, 0.0, "paper");
    if (late) controller = std::make_unique<OnePeriodLate>(std::move(controller));
    return run_closed_loop(*plant, *controller, o, nullptr);
  };
  for (const char* preset : {"two_wheeled_robot_motor2.toml", "two_wheeled_robot_paper_motor2.toml",
                             "two_wheeled_robot.toml"}) {
    const auto at_once = run_preset(preset, false);
    const auto late = run_preset(preset, true);
    std::printf("%s, 5 s from 2 deg: max |psi| %.4f rad at once, %.4f rad one period late\n",
                preset, at_once.max_abs_balance_angle_rad, late.max_abs_balance_angle_rad);
    EXPECT_GT(at_once.max_abs_balance_angle_rad, 1.0) << preset;
    EXPECT_GT(late.max_abs_balance_angle_rad, 1.0) << preset;
  }
}

// --- Why the motor-2 robot falls (issue 13): the angle the PID is fed, and when its output acts.
//
// The PID of eq. 71 exactly as the reference firmware runs it (6 V clamp, duty = U / battery
// voltage), with its angle from one of two sources: the plant's true psi (which no DUT can read:
// test-only), or the firmware's complementary filter of eq. 60 on the IMU registers.
enum class AngleSource { kTruePsi, kFilter };

class RobotPidOnAngle final : public fw::SingleDutyController {
 public:
  RobotPidOnAngle(const plant::Plant& plant, AngleSource source, double supply_V)
      : SingleDutyController(plant.actuator_count()),
        plant_(plant),
        source_(source),
        supply_V_(supply_V),
        filter_(fw::ComplementaryFilterConfig{}),
        pid_(fw::TustinPidConfig{}) {}
  std::string_view name() const noexcept override { return "PID on a chosen angle"; }
  double tilt_rad() const noexcept override { return filter_.angle_rad(); }
  double control_period_s() const noexcept override { return 0.01; }
  void on_sensor(std::uint32_t seq, std::span<const std::int32_t> c) noexcept override {
    seq_ = seq;
    ax_ = static_cast<std::int16_t>(c[2]);
    az_ = static_cast<std::int16_t>(c[4]);
    gy_ = static_cast<std::int16_t>(c[6]);
    has_sensor_ = true;
  }
  double update() noexcept override {
    if (!has_sensor_) return 0.0;
    const double psi_filter = filter_.update(ax_, az_, gy_);
    const double psi = source_ == AngleSource::kTruePsi ? plant_.state()[1] : psi_filter;
    // The motors' 6 V, unless the supply is raised to take the clamp away.
    const double limit_V = supply_V_ > 8.4 ? supply_V_ : 6.0;
    const double u_V = std::clamp(pid_.update(-psi), -limit_V, limit_V);
    return std::clamp(u_V / supply_V_, -1.0, 1.0);
  }
  void reset() noexcept override {
    filter_.reset();
    pid_.reset();
    has_sensor_ = false;
  }

 private:
  const plant::Plant& plant_;
  AngleSource source_;
  double supply_V_;
  fw::ComplementaryFilter filter_;
  fw::TustinPid pid_;
  std::int16_t ax_ = 0, az_ = 0, gy_ = 0;
};

// A robot preset with some of its lines replaced, written to a scratch file and loaded.
std::unique_ptr<plant::Plant> robot_preset_with(
    const char* preset, const std::vector<std::pair<std::string, std::string>>& replacements) {
  std::ifstream in(kPresets / preset);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (const auto& [from, to] : replacements) {
    const auto at = s.find(from);
    if (at == std::string::npos) throw std::runtime_error(std::string(preset) + ": no " + from);
    s.replace(at, from.size(), to);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("robot-" + std::to_string(::getpid()) + "-" + preset);
  std::ofstream(path) << s;
  auto plant = plant::make_plant("two_wheeled_robot", path);
  std::filesystem::remove(path);
  return plant;
}

struct RobotCase {
  const char* preset;
  double imu_distance_m = 0.08;  // the presets' sensor height
  AngleSource source = AngleSource::kFilter;
  bool late = false;
  double supply_V = 8.4;  // the presets' battery; the PID is clamped to 6 V below 8.4 V
};

double robot_max_abs_psi_rad(const RobotCase& c, double psi0_rad, double duration_s) {
  auto plant = robot_preset_with(
      c.preset, {{"distance_m = 0.08", "distance_m = " + std::to_string(c.imu_distance_m)},
                 {"voltage_V = 8.4", "voltage_V = " + std::to_string(c.supply_V)}});
  std::vector<double> x0(plant->state().size(), 0.0);
  x0[1] = psi0_rad;
  plant->reset(x0);
  std::unique_ptr<fw::Controller> controller =
      std::make_unique<RobotPidOnAngle>(*plant, c.source, c.supply_V);
  if (c.late) controller = std::make_unique<OnePeriodLate>(std::move(controller));
  SimOptions o;
  o.duration_s = duration_s;
  return run_closed_loop(*plant, *controller, o, nullptr).max_abs_balance_angle_rad;
}

// Settles docs/models.md "Why the motor-2 robot falls" on both model structures. Each test would
// fail if the cause were another one: the sampled loop's pole at z = -1.13 when the output acts at
// the sample instant, and the motors' voltage limit when it acts one period late -- not the
// complementary filter, and not the accelerometer at the sensor's height seeing the body's
// acceleration.
constexpr double kFell_rad = 1.0;
constexpr double kFiveDeg_rad = 5.0 * 0.017453292519943295;
constexpr double kNoLimit_V = 100.0;  // a supply (and no 6 V clamp) the PID never reaches
constexpr std::array<const char*, 2> kMotor2Presets = {"two_wheeled_robot_motor2.toml",
                                                       "two_wheeled_robot_paper_motor2.toml"};

const char* source_name(AngleSource s) {
  return s == AngleSource::kTruePsi ? "true psi" : "filter";
}

TEST(RobotMotor2Cause, AtTheSampleInstantItFallsFromAnySmallAngleEvenWithTheTrueAngle) {
  for (const char* preset : kMotor2Presets) {
    for (const auto source : {AngleSource::kTruePsi, AngleSource::kFilter}) {
      const double m = robot_max_abs_psi_rad({preset, 0.08, source, false, kNoLimit_V}, 0.001, 5.0);
      std::printf("%s, output at once, %s, no voltage limit, from 0.001 rad: max |psi| %.4f rad\n",
                  preset, source_name(source), m);
      EXPECT_GT(m, kFell_rad) << preset;  // neither the filter nor the clamp: the sampled PID
    }
  }
}

TEST(RobotMotor2Cause, OnePeriodLateWithoutAVoltageLimitItHoldsWithTheFilterAtTheSensorHeight) {
  for (const char* preset : kMotor2Presets) {
    for (const auto source : {AngleSource::kTruePsi, AngleSource::kFilter}) {
      const double m =
          robot_max_abs_psi_rad({preset, 0.08, source, true, kNoLimit_V}, kFiveDeg_rad, 5.0);
      std::printf(
          "%s, one period late, %s at 0.08 m, no voltage limit, from 5 deg: max |psi| "
          "%.4f rad\n",
          preset, source_name(source), m);
      EXPECT_LT(m, kFiveDeg_rad + 0.005) << preset;  // never leaned further than it started
    }
  }
}

TEST(RobotMotor2Cause, OnePeriodLateTheMotorsVoltageLimitTopplesItFromAboveAboutHalfADegree) {
  // 5 deg asks for 221 V/rad x 0.087 rad = 19 V at the first sample; the motors take 6 V and the
  // integrator (no anti-windup in eq. 71) winds up. 0.003 rad stays linear.
  for (const char* preset : kMotor2Presets) {
    const double small =
        robot_max_abs_psi_rad({preset, 0.08, AngleSource::kFilter, true}, 0.003, 5.0);
    const double larger =
        robot_max_abs_psi_rad({preset, 0.08, AngleSource::kFilter, true}, 0.03, 5.0);
    const double true_psi =
        robot_max_abs_psi_rad({preset, 0.08, AngleSource::kTruePsi, true}, kFiveDeg_rad, 5.0);
    std::printf(
        "%s, one period late, 6 V: filter from 0.003 rad %.4f rad, from 0.03 rad %.4f "
        "rad; true psi from 5 deg %.4f rad\n",
        preset, small, larger, true_psi);
    EXPECT_LT(small, 0.005) << preset;
    EXPECT_GT(larger, kFell_rad) << preset;
    EXPECT_GT(true_psi, kFell_rad) << preset;  // the true angle does not save it
  }
}

TEST(RobotMotor2Cause, TheAccelerometerAtTheSensorHeightEstimatesBetterThanAtTheAxle) {
  // At the axle the accelerometer sees the wheels accelerating the whole robot, and atan2(a_x, a_z)
  // swings with the drive; 0.08 m up, the body's angular acceleration cancels much of it. Both hold
  // without a voltage limit; at the axle the lean overshoots to several times its start.
  for (const char* preset : kMotor2Presets) {
    const double axle =
        robot_max_abs_psi_rad({preset, 0.0, AngleSource::kFilter, true, kNoLimit_V}, 0.01, 5.0);
    const double sensor =
        robot_max_abs_psi_rad({preset, 0.08, AngleSource::kFilter, true, kNoLimit_V}, 0.01, 5.0);
    std::printf(
        "%s, one period late, no voltage limit, from 0.01 rad: max |psi| %.4f rad with "
        "the IMU at 0 m, %.4f rad at 0.08 m\n",
        preset, axle, sensor);
    EXPECT_GT(axle, 0.03) << preset;
    EXPECT_LT(sensor, 0.0105) << preset;
  }
}

// --- The corrected controller (--controller lqr, the robot's default) ---

double run_from(plant::Plant& plant, fw::Controller& controller, double psi0_rad,
                double duration_s) {
  std::vector<double> x0(plant.state().size(), 0.0);
  x0[1] = psi0_rad;
  plant.reset(x0);
  SimOptions o;
  o.duration_s = duration_s;
  return run_closed_loop(plant, controller, o, nullptr).max_abs_balance_angle_rad;
}

TEST(ClosedLoopSim, RobotCorrectedLqrBalancesMotor2From5Degrees) {
  for (const char* preset : kMotor2Presets) {
    auto plant = plant::make_plant("two_wheeled_robot", kPresets / preset);
    auto controller = plant::make_reference_controller(*plant);  // the default: lqr
    ASSERT_EQ(controller->name(), "RobotLqrController");
    const double max_psi = run_from(*plant, *controller, kFiveDeg_rad, 5.0);
    const double final_psi = plant->state()[1], final_theta = plant->state()[0];
    std::printf("%s, lqr from 5 deg: max |psi| %.4f rad, final psi %.5f rad, wheel %.3f rad\n",
                preset, max_psi, final_psi, final_theta);
    EXPECT_LT(max_psi, kFiveDeg_rad + 0.001) << preset;  // caught at once
    EXPECT_LT(std::abs(final_psi), 0.5 * 0.017453292519943295) << preset;
    EXPECT_LT(std::abs(final_theta), 0.5) << preset;  // the wheels end within 1 cm
  }
}

// The same catch with the MPU6050's datasheet noise (400 ug/sqrt(Hz), 0.005 (deg/s)/sqrt(Hz)) and
// biases a sensor has out of the box (0.02 g on the forward axis, 1 deg/s on the pitch axis): the
// filter's estimate is off by a fraction of a degree, and the robot leans on it and holds. The
// physical model's preset two_wheeled_robot_motor2_noisy_imu.toml has them (and battery ADC
// noise); the paper-structure preset gets the same IMU lines here.
TEST(ClosedLoopSim, RobotCorrectedLqrBalancesMotor2WithImuNoiseAndBias) {
  std::vector<std::pair<std::string, std::unique_ptr<plant::Plant>>> plants;
  plants.emplace_back(
      "two_wheeled_robot_motor2_noisy_imu.toml",
      plant::make_plant("two_wheeled_robot", kPresets / "two_wheeled_robot_motor2_noisy_imu.toml"));
  plants.emplace_back(
      "two_wheeled_robot_paper_motor2.toml + the same IMU",
      robot_preset_with("two_wheeled_robot_paper_motor2.toml",
                        {{"accel_noise_density_g_rtHz = 0.0",
                          "accel_noise_density_g_rtHz = 0.0004\naccel_bias_x_g = 0.02"},
                         {"gyro_noise_density_dps_rtHz = 0.0",
                          "gyro_noise_density_dps_rtHz = 0.005\ngyro_bias_y_dps = 1.0"}}));
  for (auto& [name, plant] : plants) {
    const char* preset = name.c_str();
    auto controller = plant::make_reference_controller(*plant);
    const double max_psi = run_from(*plant, *controller, kFiveDeg_rad, 10.0);
    const double final_psi = plant->state()[1], final_theta = plant->state()[0];
    std::printf(
        "%s, lqr, noisy biased IMU, from 5 deg: max |psi| %.4f rad, final psi %.5f rad, "
        "wheel %.3f rad\n",
        preset, max_psi, final_psi, final_theta);
    EXPECT_LT(max_psi, kFiveDeg_rad + 0.002) << preset;
    EXPECT_LT(std::abs(final_psi), 1.0 * 0.017453292519943295) << preset;
  }
}

// The recoverable lean. Below the back-emf mode the paper's motor-2 model is
// psi'' - lambda^2 psi = k U' (k = 4566.13 / 34284.7 = 0.1332 rad/(V s), lambda = 9.386 1/s);
// its unstable mode m = lambda psi + psi' - k U obeys m' = lambda (m + k U), so from rest at psi0
// (m = lambda psi0) no |U| <= U_max brings it back once psi0 > k U_max / lambda: 4.88 deg at the
// paper's 6 V, 6.83 deg at the full 8.4 V. The LQR, clamped at each, is caught on either side.
TEST(RobotMotor2Cause, AtThePapers6VNoControllerCatches5DegreesOnThePaperModel) {
  constexpr double kDeg = 0.017453292519943295;
  const auto max_psi = [](double limit_V, double psi0_rad) {
    auto plant =
        plant::make_plant("two_wheeled_robot", kPresets / "two_wheeled_robot_paper_motor2.toml");
    fw::RobotLqrControllerConfig c = plant::robot_lqr_controller_config(*plant);
    c.max_voltage_V = limit_V;
    fw::RobotLqrController lqr(c);
    return run_from(*plant, lqr, psi0_rad, 5.0);
  };
  for (const auto& [limit_V, bound_deg] : {std::pair{6.0, 4.88}, std::pair{8.4, 6.83}}) {
    const double inside = max_psi(limit_V, (bound_deg - 0.4) * kDeg);
    const double outside = max_psi(limit_V, (bound_deg + 0.4) * kDeg);
    std::printf(
        "paper model motor 2, lqr clamped at %.1f V: from %.2f deg max |psi| %.4f rad, "
        "from %.2f deg %.4f rad\n",
        limit_V, bound_deg - 0.4, inside, bound_deg + 0.4, outside);
    EXPECT_LT(inside, bound_deg * kDeg) << limit_V;
    EXPECT_GT(outside, kFell_rad) << limit_V;
  }
}

}  // namespace
}  // namespace hil::model
