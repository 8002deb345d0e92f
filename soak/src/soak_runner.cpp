#include "hil/soak/soak_runner.hpp"

#include "hil/rt/child_process.hpp"
#include "hil/rt/proc_stat.hpp"

#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hil/rt/stop_signals.hpp"

namespace hil::soak {
namespace fs = std::filesystem;
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// argv with stdout and stderr to `log`; signals unblocked (the parent blocks them).
hil::rt::ChildProcess spawn(const std::vector<std::string>& argv, const fs::path& log) {
  hil::rt::ChildSpec spec;
  spec.argv = argv;
  spec.output_path = log.string();
  return hil::rt::ChildProcess(spec);
}

std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long long>(s * 1000));
}

// Waits up to timeout_s for the child; its exit code, or -1.
int wait_or_stop(hil::rt::ChildProcess& child, double timeout_s, double grace_s) {
  if (const auto code = child.wait(ms(timeout_s))) return *code;
  return child.stop(ms(grace_s));
}

void append_line(const fs::path& p, const std::string& line) {
  std::ofstream out(p, std::ios::app);
  out << line << '\n';
}

double load1() {
  std::ifstream in("/proc/loadavg");
  double l = 0;
  in >> l;
  return l;
}

std::string csv_pair(const std::optional<ProcessResources>& r) {
  return r ? fmt::format(",{:.0f},{:.0f}", r->rss_kib, r->fds) : std::string(",0,0");
}

}  // namespace

std::optional<ProcessResources> read_process_resources(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  if (!status) return std::nullopt;
  ProcessResources r;
  std::string line;
  bool found = false;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      r.rss_kib = std::stod(line.substr(6));
      found = true;
    }
  }
  if (!found) return std::nullopt;  // a zombie has no VmRSS
  std::error_code ec;
  for (fs::directory_iterator it(fmt::format("/proc/{}/fd", pid), ec), end; !ec && it != end;
       it.increment(ec)) {
    r.fds += 1;
  }
  return r;
}

std::optional<pid_t> find_descendant(pid_t ancestor, const std::string& comm) {
  std::map<pid_t, std::vector<pid_t>> children;
  std::map<pid_t, std::string> names;
  for (const hil::rt::ProcStat& p : hil::rt::list_processes()) {
    names[p.pid] = p.comm;
    children[p.ppid].push_back(p.pid);
  }
  std::vector<pid_t> todo{ancestor};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (pid_t c : children[p]) {
      if (names[c] == comm) return c;
      todo.push_back(c);
    }
  }
  return std::nullopt;
}

std::string find_shipped_file(const std::string& bin_dir, const std::string& name) {
  const fs::path b(bin_dir);
  for (const fs::path& c :
       {b / ".." / "share" / "hil-rig" / name, b / ".." / ".." / "config" / name}) {
    if (fs::exists(c)) return fs::weakly_canonical(c).string();
  }
  throw std::runtime_error(
      fmt::format("cannot find {} beside {} (looked in ../share/hil-rig and "
                  "../../config); set run.dds_config in the soak config",
                  name, bin_dir));
}

SoakRunResult run_soak(const SoakConfig& cfg, const SoakRunOptions& opt) {
  const fs::path out(opt.out_dir);
  fs::create_directories(out);
  const fs::path bin(opt.bin_dir);
  for (const char* p : {"hil-rig", "hil-fw", "hil-monitor"}) {
    if (!fs::exists(bin / p)) throw std::runtime_error(fmt::format("no {} in {}", p, opt.bin_dir));
  }
  const double duration_s = opt.duration_s.value_or(cfg.run.duration_s);
  const std::string dds = cfg.run.dds_config.empty()
                              ? find_shipped_file(opt.bin_dir, "dds-loopback.xml")
                              : cfg.run.dds_config;
  std::string dut_cmd =
      // A real board never gives up on a silent rig; the host firmware's 2 s default would end a
      // soak at the first VM pause longer than that (seen on the development VM).
      cfg.run.dut_cmd.empty() ? (bin / "hil-fw").string() + " --device {tty} --rig-timeout 3600"
                              : cfg.run.dut_cmd;
  if (const auto at = dut_cmd.find("{bindir}"); at != std::string::npos)
    dut_cmd.replace(at, 8, opt.bin_dir);

  std::vector<std::string> mon_argv{(bin / "hil-monitor").string(),
                                    "--dds-config",
                                    dds,
                                    "--rig",
                                    opt.rig_name,
                                    "--exit-on-end-of-run",
                                    "--idle-timeout",
                                    "30",
                                    "--report-json",
                                    (out / "monitor.json").string()};
  mon_argv.insert(mon_argv.end(), cfg.run.monitor_args.begin(), cfg.run.monitor_args.end());
  std::vector<std::string> rig_argv{(bin / "hil-rig").string(),
                                    "--rig-name",
                                    opt.rig_name,
                                    "--link",
                                    "pty",
                                    "--dut-cmd",
                                    dut_cmd,
                                    "--duration",
                                    fmt::format("{}", duration_s),
                                    "--dds-config",
                                    dds,
                                    "--wait-for-monitor",
                                    "20",
                                    "--report-json",
                                    (out / "rig.json").string()};
  rig_argv.insert(rig_argv.end(), cfg.run.rig_args.begin(), cfg.run.rig_args.end());

  // The reports exist only once the processes finish: empty files mean "still running".
  std::ofstream(out / "rig.json").close();
  std::ofstream(out / "monitor.json").close();

  // SIGINT/SIGTERM stop the rig early; a second one kills hil-soak at once.
  std::optional<rt::StopSignals> stop(std::in_place);

  nlohmann::json info{{"started_utc", utc_now()},
                      {"duration_s", duration_s},
                      {"sample_interval_s", cfg.run.sample_interval_s},
                      {"rig_name", opt.rig_name},
                      {"config", cfg.path},
                      {"rig_command", rig_argv},
                      {"monitor_command", mon_argv}};
  utsname u{};
  if (uname(&u) == 0)
    info["host"] = {{"kernel", std::string(u.release)}, {"machine", std::string(u.machine)}};
  info["cpus"] = sysconf(_SC_NPROCESSORS_ONLN);

  SoakRunResult result;
  hil::rt::ChildProcess mon_child = spawn(mon_argv, out / "monitor.txt");
  hil::rt::ChildProcess rig_child = spawn(rig_argv, out / "rig.txt");
  const pid_t mon = mon_child.pid();
  const pid_t rig = rig_child.pid();
  const double start = now_s();
  // Waiting for the monitor and the DUT comes before the plant runs; allow for it and for
  // a plant that runs slower than real time, then stop the rig.
  const double deadline = start + duration_s * 1.1 + 120;
  std::ofstream csv(out / "resources.csv");
  csv << "t_s,rig_rss_kib,rig_fds,mon_rss_kib,mon_fds,fw_rss_kib,fw_fds,load1\n";
  std::optional<pid_t> fw;
  bool term_sent = false;
  std::optional<int> rig_code;
  double next_sample = start;
  while (!rig_code) {
    const double t = now_s();
    if (t >= next_sample) {
      if (!fw || !read_process_resources(*fw)) fw = find_descendant(rig, "hil-fw");
      const auto r = read_process_resources(rig);
      const auto m = read_process_resources(mon);
      const auto f = fw ? read_process_resources(*fw) : std::nullopt;
      csv << fmt::format("{:.1f}", t - start) << csv_pair(r) << csv_pair(m) << csv_pair(f)
          << fmt::format(",{:.2f}", load1()) << '\n';
      csv.flush();
      next_sample += cfg.run.sample_interval_s;
    }
    if (!rig_child.running()) {
      rig_code = hil::rt::exit_code(rig_child.wait_status());
      break;
    }
    const double wait_s = std::min(0.2, std::max(0.0, next_sample - now_s()));
    const bool signalled = stop->wait_ns(static_cast<int64_t>(wait_s * 1e9));
    if ((signalled || now_s() > deadline) && !term_sent) {
      result.interrupted = signalled;
      rig_child.signal(SIGTERM);  // the rig stops at a cycle boundary and writes its report
      term_sent = true;
    }
  }
  result.rig_exit = *rig_code;
  append_line(out / "rig.txt", fmt::format("rig exit {}", result.rig_exit));
  // The monitor ends by itself on the rig's end_of_run sample (or after its idle timeout).
  result.monitor_exit = wait_or_stop(mon_child, 45, 10);
  append_line(out / "monitor.txt", fmt::format("monitor exit {}", result.monitor_exit));
  stop.reset();  // the signals as before

  info["ended_utc"] = utc_now();
  info["wall_time_s"] = now_s() - start;
  info["rig_exit"] = result.rig_exit;
  info["monitor_exit"] = result.monitor_exit;
  info["interrupted"] = result.interrupted;
  std::ofstream(out / "run.json") << info.dump(2) << '\n';
  return result;
}

}  // namespace hil::soak
