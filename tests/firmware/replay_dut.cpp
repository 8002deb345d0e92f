// replay_dut: drives a DUT (hil-fw or a firmware image under hil-mcu) frame by frame over a pty,
// one sensor frame and then its answer, so that two builds of the controller core can be compared
// on the same sensor frames (tests/firmware/check_mcu_replay.sh). The DUT must answer every sensor
// frame (hil-fw --trigger sensor --sensor-frames-per-control 1, or a *_sensor_trigger image).
//   replay_dut record PLANT PRESET INITIAL_ANGLE_DEG PERIODS OUT.csv DUT-COMMAND
//       the plant emulator (PRESET a plant TOML, or - for the plant's default) in lock step with
//       the DUT (one control period per frame), recorded
//   replay_dut replay FRAMES.csv OUT.csv DUT-COMMAND
//       the recorded sensor frames sent again; the answers written in the same format
// {tty} in DUT-COMMAND becomes the pty's path. The CSV has seq, the sensor codes and the duties
// (Q15, as on the wire): equal files are bit-for-bit equal actuator sequences. Exit 0 done, 2
// usage, 5 the DUT did not answer within 10 s, 6 a rig-side error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hil/link/frame_visit.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/dut_process.hpp"
#include "hil/rt/clock.hpp"

namespace {

struct Row {
  uint32_t seq = 0;
  std::vector<int32_t> codes;
  std::vector<int16_t> duty;
};

constexpr int64_t kAnswerTimeoutNs = 10'000'000'000;

class PtyRig {
 public:
  explicit PtyRig(const std::string& command_template)
      : link_(hil::link::SerialPort::create_pty_master(921600)) {
    dut_.start(command_template, link_.port().path());  // as the rig starts its DUT
    // The DUT's first heartbeat: before it opened the tty, the bytes would be flushed.
    const int64_t deadline = hil::rt::monotonic_ns() + kAnswerTimeoutNs;
    while (link_.poll([](const hil::link::Frame&) {}) == 0) {
      if (hil::rt::monotonic_ns() > deadline) throw std::out_of_range("no heartbeat");
      hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + 1'000'000);
    }
  }
  // The DUT runs 1.2 s more before it is stopped: a firmware image prints its counters on its
  // console once a second.
  ~PtyRig() {
    hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + 1'200'000'000);
    (void)dut_.stop(500);
  }
  PtyRig(const PtyRig&) = delete;
  PtyRig& operator=(const PtyRig&) = delete;

  // Sends one sensor frame and waits for the actuator frame computed from it.
  std::vector<int16_t> exchange(uint32_t seq, const std::vector<int32_t>& codes) {
    hil::link::SensorFrame s;
    s.seq = seq;
    s.rig_time_ns = hil::rt::monotonic_ns();
    s.channel_count = static_cast<uint8_t>(codes.size());
    for (std::size_t i = 0; i < codes.size(); ++i) s.counts[i] = codes[i];
    if (!link_.send(s)) throw std::runtime_error("the pty refused a sensor frame");
    const int64_t deadline = hil::rt::monotonic_ns() + kAnswerTimeoutNs;
    std::optional<hil::link::ActuatorFrame> answer;
    while (!answer) {
      if (hil::rt::monotonic_ns() > deadline)
        throw std::out_of_range("no answer to frame " + std::to_string(seq));
      link_.poll([&](const hil::link::Frame& f) {
        hil::link::visit_frame(f, hil::link::Overloaded{
                                      [&](const hil::link::ActuatorFrame& a) {
                                        if (a.sensor_seq == seq) answer = a;
                                      },
                                      [](const hil::link::SensorFrame&) {},
                                      [](const hil::link::Heartbeat&) {},
                                  });
      });
      if (!answer) hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + 50'000);
    }
    return {answer->duty_q15.begin(), answer->duty_q15.begin() + answer->channel_count};
  }

 private:
  hil::link::FramedLink link_;
  hil::rig::DutProcess dut_;
};

void write_rows(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  for (const Row& r : rows) {
    out << r.seq;
    for (const int32_t c : r.codes) out << ",c" << c;
    for (const int16_t d : r.duty) out << ",d" << d;
    out << "\n";
  }
  if (!out.flush()) throw std::runtime_error(path + ": cannot write");
}

std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    Row r;
    std::istringstream fields(line);
    std::string field;
    std::getline(fields, field, ',');
    r.seq = static_cast<uint32_t>(std::stoul(field));
    while (std::getline(fields, field, ',')) {
      if (field[0] == 'c') r.codes.push_back(std::stoi(field.substr(1)));
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<Row> record(const std::string& plant_name, const std::string& preset, double angle_deg,
                        int periods, const std::string& cmd) {
  const auto& entry = hil::plant::find_plant(plant_name);
  auto plant = entry.make(preset == "-" ? hil::plant::find_default_preset(entry)
                                        : std::filesystem::path(preset));
  const auto controller = entry.controllers.front().make(*plant, 0.0);
  std::vector<double> x0(plant->state().begin(), plant->state().end());
  x0[entry.initial_angle_state] = angle_deg * std::numbers::pi / 180.0;
  plant->reset(x0);
  const double dt = plant->nominal_step_s();
  const int steps = static_cast<int>(std::lround(controller->control_period_s() / dt));
  PtyRig rig(cmd);
  std::vector<Row> rows;
  std::vector<double> duty(plant->actuator_count());
  for (int k = 0; k < periods; ++k) {
    Row r;
    r.seq = static_cast<uint32_t>(k);
    r.codes.resize(plant->sensor_count());
    plant->read_sensors(r.codes);
    r.duty = rig.exchange(r.seq, r.codes);
    for (std::size_t i = 0; i < duty.size() && i < r.duty.size(); ++i)
      duty[i] = hil::link::duty_from_q15(r.duty[i]);
    plant->set_actuators(duty);
    for (int s = 0; s < steps; ++s) plant->step(dt);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<Row> replay(const std::string& frames, const std::string& cmd) {
  std::vector<Row> rows = read_rows(frames);
  PtyRig rig(cmd);
  for (Row& r : rows) r.duty = rig.exchange(r.seq, r.codes);
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 7 && a[0] == "record") {
      write_rows(a[5], record(a[1], a[2], std::stod(a[3]), std::stoi(a[4]), a[6]));
      return 0;
    }
    if (a.size() == 4 && a[0] == "replay") {
      write_rows(a[2], replay(a[1], a[3]));
      return 0;
    }
  } catch (const std::out_of_range& e) {
    std::cerr << "replay_dut: the DUT did not answer: " << e.what() << "\n";
    return 5;
  } catch (const std::exception& e) {
    std::cerr << "replay_dut: " << e.what() << "\n";
    return 6;
  }
  std::cerr
      << "usage: replay_dut record PLANT PRESET INITIAL_ANGLE_DEG PERIODS OUT.csv DUT-COMMAND\n"
         "       replay_dut replay FRAMES.csv OUT.csv DUT-COMMAND\n";
  return 2;
}
