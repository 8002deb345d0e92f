#include "hil/rig/bench_timing.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/dut_process.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/rig_loop_wiring.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/cyclictest_format.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace hil::rig {
namespace {

using Histogram = rt::LatencyHistogram;

// The CPU for everything that is not the loop (firmware, queue drain): given, or with --dut-cpu
// auto (-2) the first allowed CPU other than the loop's, as isolcpus would leave it on a real
// host. -1: not pinned.
int resolve_dut_cpu(const BenchTimingOptions& o) {
  if (o.dut_cpu != -2) return o.dut_cpu;
  if (o.cpu < 0) return -1;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (c != o.cpu && CPU_ISSET(c, &set)) return c;
  }
  return -1;
}

// One segment of the rig's loop with every feature on; adds its wake-up latencies to `into`.
void run_rig_segment(const BenchTimingOptions& o, double seconds, Histogram& into,
                     uint64_t& overruns, uint64_t& skipped_periods) {
  // The loop steps the plant at the bench's rate (a preset's rate_hz is only its preference).
  const std::unique_ptr<plant::Plant> plant_owner = plant::make_plant(o.plant, o.plant_config);
  plant::Plant& plant = *plant_owner;
  link::FramedLink link(link::SerialPort::create_pty_master(921600));
  RigLoopConfig lc;
  lc.plant_step_s = 1.0 / o.rate_hz;
  lc.sensor_divider = static_cast<uint32_t>(std::max(1.0, std::round(o.rate_hz / 1000.0)));
  lc.telemetry_divider = lc.sensor_divider;
  lc.judged = plant::find_plant(plant.name()).judged.value;  // judged every cycle, as in hil-rig
  RigLoopWiring wiring(lc, plant, link);
  rt::LoopConfig cfg;
  cfg.period_ns = static_cast<int64_t>(std::llround(1e9 / o.rate_hz));
  cfg.thread.priority = o.priority;
  cfg.thread.cpu = o.cpu;
  cfg.overrun_policy = o.overrun_policy;
  rt::PeriodicLoop* loop = &wiring.make_loop(cfg);
  DutProcess dut;
  std::atomic<bool> stop{false};
  // Drain the queues as the rig's telemetry thread would (no DDS here: the loop is what is
  // measured).
  const int side_cpu = resolve_dut_cpu(o);
  std::thread drain([&] {
    if (side_cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(side_cpu, &set);
      pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    }
    monitor::TelemetrySample s;
    RigEvent e;
    while (!stop.load()) {
      while (wiring.telemetry_queue().try_pop(s)) {
      }
      while (wiring.event_queue().try_pop(e)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  loop->start();
  // On a bench the DUT is another board; here it is a process, kept off the loop's CPU.
  const std::string pin = side_cpu >= 0 ? fmt::format("taskset -c {} ", side_cpu) : "";
  dut.start(pin + o.fw_path + " --device {tty} --quiet", std::string(link.name()));
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  loop->stop();
  stop.store(true);
  drain.join();
  dut.stop(500);
  const auto& h = loop->stats().wakeup_latency;
  into.merge(h);
  overruns += loop->stats().overruns;
  skipped_periods += loop->stats().skipped_periods;
}

// cyclictest with the same priority, interval and CPU; parses its --histfile (1 µs bins).
void run_cyclictest_segment(const BenchTimingOptions& o, double seconds, Histogram& into) {
  const std::string hist = fmt::format("/tmp/hil-bench-cyclictest-{}.hist", getpid());
  const int interval_us = static_cast<int>(std::lround(1e6 / o.rate_hz));
  std::string cmd = fmt::format(
      "{} -m -q -t 1 -p {} -i {} -D {}s -h {} --histfile={}", o.cyclictest, o.priority, interval_us,
      static_cast<int>(std::lround(seconds)), rt::kCyclictestBins - 1, hist);
  if (o.cpu >= 0) cmd += fmt::format(" -a {}", o.cpu);
  cmd += " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("cyclictest failed (" + cmd +
                             "); install rt-tests and run as root (SCHED_FIFO, mlockall)");
  }
  std::ifstream in(hist);
  const rt::ParsedHistogram parsed = rt::read_cyclictest_histogram(in, hist);
  rt::add_parsed_histogram(parsed, into);
  std::remove(hist.c_str());
}

nlohmann::json table(const Histogram& h) {
  return {{"samples", h.count()},
          {"min_us", static_cast<double>(h.min_ns()) / 1e3},
          {"avg_us", h.mean_ns() / 1e3},
          {"p50_us", static_cast<double>(h.percentile_ns(0.5)) / 1e3},
          {"p99_us", static_cast<double>(h.percentile_ns(0.99)) / 1e3},
          {"p999_us", static_cast<double>(h.percentile_ns(0.999)) / 1e3},
          {"max_us", static_cast<double>(h.max_ns()) / 1e3}};
}

}  // namespace

nlohmann::json run_bench_timing(const BenchTimingOptions& o, std::ostream* histogram_out) {
  if (o.rounds < 1 || o.seconds <= 0 || o.rate_hz <= 0) {
    throw std::runtime_error("bench-timing: --rounds >= 1, --seconds > 0, --rate-hz > 0");
  }
  auto rig = std::make_unique<Histogram>();
  auto cyc = std::make_unique<Histogram>();
  uint64_t overruns = 0, skipped_periods = 0;
  // cyclictest takes whole seconds; both sides get the same segment length.
  const double segment = std::max(1.0, std::round(o.seconds / (2.0 * o.rounds)));
  for (int r = 0; r < o.rounds; ++r) {
    run_rig_segment(o, segment, *rig, overruns, skipped_periods);
    run_cyclictest_segment(o, segment, *cyc);
  }
  nlohmann::json j;
  j["config"] = {{"rate_hz", o.rate_hz},
                 {"cpu", o.cpu},
                 {"dut_cpu", resolve_dut_cpu(o)},
                 {"seconds", 2 * segment * o.rounds},
                 {"rounds", o.rounds},
                 {"priority", o.priority},
                 {"rig_overrun_policy", rt::to_string(o.overrun_policy)}};
  j["rig"] = table(*rig);
  j["rig"]["overruns"] = overruns;
  j["rig"]["skipped_periods"] = skipped_periods;
  j["cyclictest"] = table(*cyc);
  for (const char* k : {"p50_us", "p99_us", "p999_us", "max_us"}) {
    const double c = j["cyclictest"][k].get<double>();
    j["ratio"][k] = c > 0 ? j["rig"][k].get<double>() / c : 0.0;
  }
  if (histogram_out != nullptr) {
    // Column 0: the rig's loop, column 1: cyclictest; both in cyclictest's own format.
    const std::array columns = {rt::histogram_column(*rig), rt::histogram_column(*cyc)};
    rt::write_cyclictest_histogram(*histogram_out, columns);
  }
  return j;
}

std::string bench_timing_to_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "bench-timing: {:.0f} Hz, priority {}, cpu {} (firmware and drain on cpu {}), {} rounds, "
      "{:.1f} s in all (rig and cyclictest alternating); rig overrun policy {}\n",
      j["config"]["rate_hz"].get<double>(), j["config"]["priority"].get<int>(),
      j["config"]["cpu"].get<int>(), j["config"]["dut_cpu"].get<int>(),
      j["config"]["rounds"].get<int>(), j["config"]["seconds"].get<double>(),
      j["config"]["rig_overrun_policy"].get<std::string>());
  s += fmt::format("  {:<12} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "wake-up [us]",
                   "samples", "min", "avg", "p50", "p99", "p99.9", "max");
  for (const char* who : {"rig", "cyclictest"}) {
    const auto& t = j[who];
    s +=
        fmt::format("  {:<12} {:>10} {:>8.1f} {:>8.1f} {:>8.0f} {:>8.0f} {:>8.0f} {:>8.0f}\n", who,
                    t["samples"].get<uint64_t>(), t["min_us"].get<double>(),
                    t["avg_us"].get<double>(), t["p50_us"].get<double>(), t["p99_us"].get<double>(),
                    t["p999_us"].get<double>(), t["max_us"].get<double>());
  }
  s += fmt::format("  rig: {} overruns, {} periods skipped\n", j["rig"]["overruns"].get<uint64_t>(),
                   j["rig"]["skipped_periods"].get<uint64_t>());
  s += fmt::format("  ratio rig/cyclictest: p50 {:.2f}, p99 {:.2f}, p99.9 {:.2f}, max {:.2f}\n",
                   j["ratio"]["p50_us"].get<double>(), j["ratio"]["p99_us"].get<double>(),
                   j["ratio"]["p999_us"].get<double>(), j["ratio"]["max_us"].get<double>());
  return s;
}

}  // namespace hil::rig
