#pragma once
// Runs one soak: hil-monitor, then hil-rig (which starts hil-fw on a pty), samples the RSS and
// open fds of all three every sample_interval_s, and leaves the record (see soak_record.hpp) in
// the run directory. SIGINT/SIGTERM to hil-soak stop the rig early (it still writes its report).
// When the rig or the monitor exits before the planned end (a bad rig option, a crash), the other
// is stopped at once and run.json records the early exit, which fails the verdict.
#include <sys/types.h>
#include <optional>
#include <string>

#include "hil/soak/soak_config.hpp"

namespace hil::soak {

struct SoakRunOptions {
  std::string out_dir;  // the run directory; created
  std::string bin_dir;  // holds hil-rig, hil-fw, hil-monitor
  std::string rig_name = "soak";
  std::optional<double> duration_s;  // overrides run.duration_s of the config
};

struct SoakRunResult {
  int rig_exit = -1;
  int monitor_exit = -1;
  bool interrupted = false;
  // "rig exited early with status 2" when a child ended before the planned end (then the other
  // was stopped at once); "" otherwise. run.json "early_exit" has it with the child's output tail.
  std::string early_exit;
};

SoakRunResult run_soak(const SoakConfig& config, const SoakRunOptions& options);

// Resource use of one process, read from /proc; nullopt if it is gone.
struct ProcessResources {
  double rss_kib = 0;
  double fds = 0;
};
std::optional<ProcessResources> read_process_resources(pid_t pid);

// The first descendant of `ancestor` (children, grandchildren, ...) whose command name is `comm`.
std::optional<pid_t> find_descendant(pid_t ancestor, const std::string& comm);

// A file shipped in config/: looked up beside the installed binaries
// (<bin_dir>/../share/hil-rig/<name>) and in the source tree of a build (<bin_dir>/../../config).
std::string find_shipped_file(const std::string& bin_dir, const std::string& name);

}  // namespace hil::soak
