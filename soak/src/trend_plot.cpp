#include "hil/soak/trend_plot.hpp"

#include <fmt/format.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "hil/rt/child_process.hpp"

namespace hil::soak {
namespace fs = std::filesystem;

namespace {

// gnuplot's exit code; 127 when it is not installed.
int run_gnuplot(const fs::path& dir, const std::string& log) {
  hil::rt::ChildSpec spec;
  spec.argv = {"gnuplot", "trends.gp"};
  spec.search_path = true;
  spec.working_dir = dir.string();
  spec.output_path = log;
  try {
    hil::rt::ChildProcess gnuplot(spec);
    // A plot of a long soak takes seconds; a gnuplot that hangs must not hang the report.
    if (const auto code = gnuplot.wait(std::chrono::minutes(5))) return *code;
    return gnuplot.stop(std::chrono::seconds(2));
  } catch (const std::runtime_error&) {
    return 127;  // not found on PATH (or not executable)
  }
}

}  // namespace

PlotResult write_trend_plot(const SoakRecord& rec, const nlohmann::json& analysis,
                            const std::string& out_dir) {
  PlotResult result;
  const fs::path dir(out_dir);
  const fs::path data = dir / "trends-data";
  fs::create_directories(data);
  const double warmup_s = analysis["run"]["warmup_s"].get<double>();
  const bool hours = rec.duration_s > 2 * 3600.0;
  const double scale = hours ? 3600.0 : 60.0;
  const std::string unit = hours ? "h" : "min";

  // RSS relative to the first sample after the warm-up: all three processes on one axis.
  std::string rss_plot, fd_plot;
  for (std::size_t k = 0; k < rec.processes.size(); ++k) {
    const auto& p = rec.processes[k];
    const auto& trend = analysis["processes"][k];
    std::ofstream out(data / (p.name + ".dat"));
    out << "# t_" << unit << " rss_delta_kib fds\n";
    double base = 0;
    for (std::size_t i = 0; i < p.t_s.size(); ++i) {
      if (p.t_s[i] >= warmup_s) {
        base = p.rss_kib[i];
        break;
      }
    }
    for (std::size_t i = 0; i < p.t_s.size(); ++i) {
      out << p.t_s[i] / scale << ' ' << p.rss_kib[i] - base << ' ' << p.fds[i] << '\n';
    }
    if (p.t_s.empty()) continue;
    const std::string sep = rss_plot.empty() ? "" : ", \\\n     ";
    std::string fit;
    if (trend.value("fitted", false)) {
      // Fitted line, shifted by the same base: slope is per hour.
      const double a = trend["rss_intercept_kib"].get<double>() - base;
      const double b = trend["rss_slope_kib_per_h"].get<double>() * scale / 3600.0;
      fit = fmt::format(
          ", \\\n     (x >= {} ? {} + {} * x : 1/0) lc {} dt 2 title '{} fit {:+.0f} KiB/h'",
          warmup_s / scale, a, b, k + 1, p.name, trend["rss_slope_kib_per_h"].get<double>());
    }
    rss_plot +=
        sep + fmt::format("'trends-data/{}.dat' using 1:2 with lines lc {} lw 1.5 title '{}'{}",
                          p.name, k + 1, p.name, fit);
    fd_plot += (fd_plot.empty() ? "" : ", \\\n     ") +
               fmt::format("'trends-data/{}.dat' using 1:3 with steps lc {} title '{}'", p.name,
                           k + 1, p.name);
  }
  {
    std::ofstream out(data / "seconds.dat");
    out << "# t_" << unit << " wake_max_us overruns_in_second dut_latency_us\n";
    double prev = 0;
    for (const auto& s : rec.seconds) {
      out << s.t_s / scale << ' ' << (s.wakeup_max_us > 0 ? s.wakeup_max_us : 0.1) << ' '
          << s.overruns_total - prev << ' ' << (s.dut_latency_us > 0 ? s.dut_latency_us : 0.1)
          << '\n';
      prev = s.overruns_total;
    }
  }
  if (rss_plot.empty()) {
    result.message = "no resource samples to plot";
    return result;
  }
  {
    std::ofstream gp(dir / "trends.gp");
    gp << "# gnuplot script written by hil-soak; run `gnuplot trends.gp` in this directory.\n"
       << "set terminal svg size 1000,1000 dynamic font 'sans,11'\n"
       << "set output 'trends.svg'\n"
       << "set multiplot layout 3,1 title '" << analysis["run"]["title"].get<std::string>() << "'\n"
       << "set grid\nset key outside right\n"
       << "set xlabel 'time (" << unit << ")'\n"
       << "set title 'RSS change since the end of the warm-up (dashed: least-squares fit)'\n"
       << "set ylabel 'KiB'\n"
       << "plot " << rss_plot << "\n"
       << "set title 'open file descriptors'\nset ylabel 'fds'\n"
       << "plot " << fd_plot << "\n"
       << "set title 'loop timing per second (from the monitor)'\n"
       << "set ylabel 'wake-up max / DUT latency (us)'\nset logscale y\n"
       << "set y2label 'overruns per second'\nset y2tics\nset ytics nomirror\n"
       << "plot 'trends-data/seconds.dat' using 1:2 with lines lc 1 title 'wake-up max', \\\n"
       << "     'trends-data/seconds.dat' using 1:4 with lines lc 3 title 'DUT latency', \\\n"
       << "     'trends-data/seconds.dat' using 1:3 axes x1y2 with lines lc 7 title 'overruns/s'\n"
       << "unset multiplot\n";
  }
  const int rc = run_gnuplot(dir, (dir / "trends-data" / "gnuplot.log").string());
  if (rc != 0) {
    result.message = rc == 127
                         ? "gnuplot not found (install gnuplot-nox); script left in trends.gp"
                         : fmt::format("gnuplot failed ({}): see trends-data/gnuplot.log", rc);
    return result;
  }
  result.drawn = true;
  result.svg_path = (dir / "trends.svg").string();
  return result;
}

}  // namespace hil::soak
