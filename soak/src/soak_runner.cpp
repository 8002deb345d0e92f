#include "hil/soak/soak_runner.hpp"

#include "hil/rt/child_process.hpp"
#include "hil/rt/proc_stat.hpp"

#include <signal.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "hil/rt/stop_signals.hpp"

namespace hil::soak {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kOutputTailLines = 20;
// After a child ended early: how long the monitor may take to finish by itself (it may have seen
// the rig's end_of_run), and the grace of SIGTERM before SIGKILL.
constexpr double kAfterEarlyExitWaitS = 2;
constexpr double kStopGraceS = 10;
// A rig sent SIGTERM (deadline, hil-soak interrupted, the monitor ended early) is killed if it has
// not ended after this long: hil-soak never waits for a child without a bound.
constexpr double kRigTermTimeoutS = 30;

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

// argv with stdout and stderr to `log`; signals unblocked (the parent blocks them). The rig keeps
// the service's ambient capabilities (a --policy deadline drop-in gives it CAP_SYS_NICE); the
// monitor needs none.
enum class Capabilities { kNone, kKeepAmbient };
hil::rt::ChildProcess spawn(const std::vector<std::string>& argv, const fs::path& log,
                            Capabilities caps) {
  hil::rt::ChildSpec spec;
  spec.argv = argv;
  spec.output_path = log.string();
  spec.keep_ambient_capabilities = caps == Capabilities::kKeepAmbient;
  return hil::rt::ChildProcess(spec);
}

std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long long>(s * 1000));
}

// Waits up to timeout_s for the child to exit by itself, then stops it (SIGTERM to its group,
// SIGKILL after grace_s); its exit code either way.
int wait_or_stop(hil::rt::ChildProcess& child, double timeout_s, double grace_s) {
  if (const auto code = child.wait(ms(timeout_s))) return *code;
  return child.stop(ms(grace_s));
}

// The last `n` lines of a child's output file (each cut at 300 characters), for the report of a
// child that ended early: usually the reason is in them (a bad option, a missing file).
std::vector<std::string> tail_lines(const fs::path& p, std::size_t n) {
  std::ifstream in(p);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() > 300) line = line.substr(0, 300) + "...";
    last.push_back(line);
    if (last.size() > n) last.pop_front();
  }
  return {last.begin(), last.end()};
}

// The firmware (the rig's child) outliving the rig, e.g. when the rig was killed: SIGTERM, then
// SIGKILL after 2 s. Only if the pid still is an hil-fw (not a reused pid).
void stop_orphan(std::optional<pid_t> pid, const std::string& comm) {
  const auto alive = [&] {
    const auto st = pid ? hil::rt::read_proc_stat(*pid) : std::nullopt;
    return st && st->comm == comm && !st->gone();
  };
  if (!alive()) return;
  ::kill(*pid, SIGTERM);
  for (int i = 0; i < 400 && alive(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (alive()) ::kill(*pid, SIGKILL);
}

// A child's exit before the planned end, as run.json records it.
nlohmann::json early_exit_json(const std::string& who, const hil::rt::ChildProcess& child,
                               double after_s, double planned_s, const fs::path& output) {
  const int status = hil::rt::exit_code(child.wait_status());
  std::string reason = fmt::format("{} exited early with status {}", who, status);
  if (WIFSIGNALED(child.wait_status())) reason += " (" + child.status_text() + ")";
  return {{"process", who},
          {"status", status},
          {"after_s", after_s},
          {"planned_s", planned_s},
          {"reason", reason},
          {"output_file", output.filename().string()},
          {"output_tail", tail_lines(output, kOutputTailLines)}};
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

namespace {
// hil-rig's link options for the configured link (the same spellings as its command line).
void append_link_args(const SoakRunConfig& run, const std::string& dut_cmd,
                      std::vector<std::string>& argv) {
  argv.insert(argv.end(), {"--link", run.link});
  if (run.link == "serial") argv.insert(argv.end(), {"--device", run.device});
  if (run.link != "can") argv.insert(argv.end(), {"--baud", std::to_string(run.baud)});
  if (run.link == "can") argv.insert(argv.end(), {"--can-iface", run.can_iface});
  if (!dut_cmd.empty()) argv.insert(argv.end(), {"--dut-cmd", dut_cmd});
}
}  // namespace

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
      // soak at the first VM pause longer than that (seen on the development VM). On a serial or
      // CAN link the board is already running: no DUT command unless the config gives one.
      !cfg.run.dut_cmd.empty() || cfg.run.link != "pty"
          ? cfg.run.dut_cmd
          : (bin / "hil-fw").string() + " --device {tty} --rig-timeout 3600";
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
  std::vector<std::string> rig_argv{(bin / "hil-rig").string(), "--rig-name", opt.rig_name};
  append_link_args(cfg.run, dut_cmd, rig_argv);
  rig_argv.insert(rig_argv.end(),
                  {"--duration", fmt::format("{}", duration_s), "--dds-config", dds,
                   "--wait-for-monitor", "20", "--report-json", (out / "rig.json").string()});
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
  hil::rt::ChildProcess mon_child = spawn(mon_argv, out / "monitor.txt", Capabilities::kNone);
  hil::rt::ChildProcess rig_child = spawn(rig_argv, out / "rig.txt", Capabilities::kKeepAmbient);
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
  double term_sent_at = 0;
  std::optional<int> rig_code, mon_code;
  nlohmann::json early_exit;  // null: no child ended before the planned end
  const auto send_term = [&](bool interrupted) {
    if (term_sent) return;
    result.interrupted = result.interrupted || interrupted;
    rig_child.signal(SIGTERM);  // the rig stops at a cycle boundary and writes its report
    term_sent = true;
    term_sent_at = now_s();
  };
  double next_sample = start;
  while (!rig_code) {
    const double t = now_s();
    if (t >= next_sample) {
      if (!fw || !read_process_resources(*fw)) {
        if (const auto f = find_descendant(rig, "hil-fw")) fw = f;
      }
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
      // Wall time since the start is at least the plant time the rig ran, so a rig that ends
      // before duration_s without being told to ended early (failed start-up, crash, ...).
      if (!term_sent && now_s() - start < duration_s && early_exit.is_null()) {
        early_exit =
            early_exit_json("rig", rig_child, now_s() - start, duration_s, out / "rig.txt");
      }
      break;
    }
    if (!mon_code && !mon_child.running()) {
      mon_code = hil::rt::exit_code(mon_child.wait_status());
      // Before the planned end the rig has no monitor to judge it: stop it (it writes its
      // report). After it, the monitor has seen end_of_run while the rig is still writing.
      if (!term_sent && now_s() - start < duration_s) {
        early_exit =
            early_exit_json("monitor", mon_child, now_s() - start, duration_s, out / "monitor.txt");
        send_term(false);
      }
    }
    const double wait_s = std::min(0.2, std::max(0.0, next_sample - now_s()));
    const bool signalled = stop->wait_ns(static_cast<int64_t>(wait_s * 1e9));
    if (signalled || now_s() > deadline) send_term(signalled);
    if (term_sent && now_s() - term_sent_at > kRigTermTimeoutS) {
      // It did not stop on SIGTERM: kill its group (hil-fw is in a group of its own, see below).
      rig_code = rig_child.stop(ms(kStopGraceS));
    }
  }
  result.rig_exit = *rig_code;
  append_line(out / "rig.txt", fmt::format("rig exit {}", result.rig_exit));
  if (!early_exit.is_null() || result.rig_exit != 0) {
    // Nothing more to record (a child ended early, or the rig failed): the monitor gets a moment
    // to finish (it may have seen end_of_run), then it is stopped; no 45 s wait for samples that
    // will not come.
    result.monitor_exit =
        mon_code ? *mon_code : wait_or_stop(mon_child, kAfterEarlyExitWaitS, kStopGraceS);
  } else {
    // The monitor ends by itself on the rig's end_of_run sample (or after its idle timeout).
    result.monitor_exit = mon_code ? *mon_code : wait_or_stop(mon_child, 45, kStopGraceS);
  }
  append_line(out / "monitor.txt", fmt::format("monitor exit {}", result.monitor_exit));
  // hil-fw runs in its own process group under the rig: when the rig did not end cleanly (killed,
  // crashed) it can outlive it.
  stop_orphan(fw, "hil-fw");
  stop.reset();  // the signals as before
  result.early_exit = early_exit.is_null() ? "" : early_exit["reason"].get<std::string>();
  info["early_exit"] = early_exit;

  info["ended_utc"] = utc_now();
  info["wall_time_s"] = now_s() - start;
  info["rig_exit"] = result.rig_exit;
  info["monitor_exit"] = result.monitor_exit;
  info["interrupted"] = result.interrupted;
  std::ofstream(out / "run.json") << info.dump(2) << '\n';
  return result;
}

}  // namespace hil::soak
