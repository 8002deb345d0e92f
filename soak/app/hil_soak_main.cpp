// hil-soak: long runs of rig + firmware + monitor that show whether anything leaks or drifts.
//   hil-soak run    --config soak.toml --out DIR      run, record, report
//   hil-soak report --from DIR --out DIR              report from a recorded run directory
// Exit: 0 PASS, 1 FAIL (a check failed, a child exited early), 2 bad input (option,
// configuration, malformed record), 3 NOT JUDGED (a configured check had no data).
// See docs/soak.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "hil/rt/cli_parse.hpp"
#include "hil/soak/soak_analysis.hpp"
#include "hil/soak/soak_config.hpp"
#include "hil/soak/soak_record.hpp"
#include "hil/soak/soak_runner.hpp"
#include "hil/soak/trend_plot.hpp"

namespace fs = std::filesystem;

namespace {

std::string own_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// Analyses `from`, writes soak-report.{md,json} and trends.svg into `out`; returns the exit code.
int write_report(const std::string& from, const std::string& out, const hil::soak::SoakConfig& cfg,
                 const std::string& rig_name, double until_s = -1) {
  const auto record = hil::soak::load_soak_record(from, rig_name, until_s);
  auto analysis = hil::soak::analyse_soak(record, cfg);
  fs::create_directories(out);
  const auto plot = hil::soak::write_trend_plot(record, analysis, out);
  analysis["plot"] = plot.drawn ? nlohmann::json("trends.svg") : nlohmann::json(nullptr);
  if (!plot.drawn) std::cerr << "hil-soak: no plot: " << plot.message << "\n";
  std::ofstream(fs::path(out) / "soak-report.json") << analysis.dump(2) << '\n';
  const std::string md = hil::soak::report_markdown(analysis, plot.drawn ? "trends.svg" : "");
  std::ofstream(fs::path(out) / "soak-report.md") << md;
  std::cout << "hil-soak: " << hil::soak::verdict_label(analysis) << ", report in "
            << (fs::path(out) / "soak-report.md").string() << "\n";
  for (const auto& reason : analysis["verdict_reasons"]) {
    std::cout << "  " << reason.get<std::string>() << "\n";
  }
  return hil::soak::soak_exit_code(analysis);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-soak: soak runs of the HIL rig (RSS / fd trends, timing, errors, logs)"};
  app.footer(hil::rt::exit_code_table());
  app.option_defaults()->always_capture_default();
  app.require_subcommand(1);
  std::string config_path, out_dir, out_root, from_dir, bin_dir = own_dir();
  // Unique per run: two soaks (or a soak and a rig) with one name on one DDS domain would mix
  // their telemetry, and a monitor would stop on the other's end_of_run.
  std::string rig_name = "soak-" + std::to_string(getpid());
  std::string title, note;
  double duration_s = 0;

  CLI::App* run = app.add_subcommand("run", "run rig + firmware + monitor, then write the report");
  run->add_option("--config", config_path, "soak configuration (TOML)")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "run directory (record and report)");
  run->add_option("--out-root", out_root, "create the run directory as ROOT/<UTC start time>");
  run->add_option("--duration", duration_s, "override run.duration_s, s")
      ->check(hil::rt::finite_range(10.0, 1e7, "seconds"));
  run->add_option("--bin-dir", bin_dir,
                  "where hil-rig, hil-fw and hil-monitor are (default: beside hil-soak)")
      ->check(CLI::ExistingDirectory);
  run->add_option("--rig-name", rig_name,
                  "rig name on the DDS domain (default soak-<pid>; must be unique)");

  CLI::App* report = app.add_subcommand("report", "write the report of a recorded run directory");
  report->add_option("--from", from_dir, "recorded run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  report->add_option("--out", out_dir, "report directory (default: the run directory)");
  report->add_option("--config", config_path, "soak configuration with the thresholds (TOML)")
      ->check(CLI::ExistingFile);
  report->add_option("--rig-name", rig_name,
                     "rig whose monitor lines to read (default: the first seen)");
  double until_s = -1;
  report
      ->add_option("--until", until_s,
                   "use only the first S seconds of the record (drops monitor.json)")
      ->check(hil::rt::finite_positive(1e9, "seconds"));
  for (CLI::App* sub : {run, report}) {
    sub->add_option("--title", title, "report title (overrides analysis.title)");
    sub->add_option("--note", note,
                    "note printed at the top of the report (overrides analysis.note)");
  }
  if (const int rc = hil::rt::parse_command_line(app, argc, argv); rc >= 0) return rc;

  try {
    hil::soak::SoakConfig cfg;
    if (!config_path.empty()) cfg = hil::soak::load_soak_config(config_path);
    if (!title.empty()) cfg.analysis.title = title;
    if (!note.empty()) cfg.analysis.note = note;
    if (*run) {
      if (out_dir.empty() == out_root.empty()) {
        std::cerr << "hil-soak run: give exactly one of --out DIR and --out-root ROOT\n";
        return 2;
      }
      if (out_dir.empty()) out_dir = (fs::path(out_root) / utc_stamp()).string();
      hil::soak::SoakRunOptions o;
      o.out_dir = out_dir;
      o.bin_dir = bin_dir;
      o.rig_name = rig_name;
      if (duration_s > 0) o.duration_s = duration_s;
      std::cout << "hil-soak: running " << o.duration_s.value_or(cfg.run.duration_s) << " s into "
                << out_dir << std::endl;
      const auto r = hil::soak::run_soak(cfg, o);
      std::cout << "hil-soak: rig exit " << r.rig_exit << ", monitor exit " << r.monitor_exit
                << (r.interrupted ? " (interrupted)" : "") << std::endl;
      if (!r.early_exit.empty()) {
        std::cout << "hil-soak: " << r.early_exit << "; the other processes were stopped"
                  << std::endl;
      }
      return write_report(out_dir, out_dir, cfg, rig_name);
    }
    return write_report(from_dir, out_dir.empty() ? from_dir : out_dir, cfg,
                        report->count("--rig-name") == 0 ? "" : rig_name, until_s);
  } catch (const std::exception& e) {
    std::cerr << "hil-soak: " << e.what() << "\n";
    return 2;
  }
}
