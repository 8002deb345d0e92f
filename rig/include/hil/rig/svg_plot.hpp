#pragma once
// Plots as inline SVG for the HTML report, drawn here so the report needs no script and no fetch:
// line plots over time (with dashed limits and event markers) and log-scaled histograms.
// Non-finite values are skipped (never written), long series are reduced to the min and max of
// each pixel column (at most two points per column, peaks kept).
#include <string>
#include <vector>

namespace hil::rig::svg {

struct Series {
  std::string label;
  std::vector<double> y;  // one per LinePlot::x; NaN/inf leave a gap
  std::string color;      // CSS colour; empty: the palette's next
};

struct Limit {  // a horizontal dashed line
  double y = 0;
  std::string label;
};

struct Marker {  // a timeline event: a vertical line, or a shaded span when end_s > time_s
  double time_s = 0;
  double end_s = -1;
  std::string label;        // short, written on the plot
  std::string description;  // the hover title
};

struct LinePlot {
  std::string title, x_label = "time (s)", y_label;
  std::vector<double> x;
  std::vector<Series> series;
  std::vector<Limit> limits;
  std::vector<Marker> markers;
  int width_px = 900, height_px = 220;
};

struct Bar {  // one histogram bucket [lo, hi] holding n samples
  double lo = 0, hi = 0, n = 0;
};

struct HistogramPlot {
  std::string title, x_label;  // x is drawn on a log scale (latencies span decades)
  std::vector<Bar> bars;
  int width_px = 900, height_px = 220;
};

std::string line_plot(const LinePlot& plot);
std::string histogram_plot(const HistogramPlot& plot);

// Axis ticks on "nice" numbers (1, 2, 5 times a power of ten) covering [lo, hi] with at most
// about max_ticks ticks; lo/hi widened to the ticks around them. A degenerate or non-finite range
// gets a unit range around its value.
struct Axis {
  double lo = 0, hi = 1, step = 1;
  std::vector<double> ticks;
};
Axis nice_axis(double lo, double hi, int max_ticks = 6);
// A tick value printed with as many decimals as the step needs ("0.25", "100"), never "-0".
std::string tick_label(double value, double step);

// The plot area's pixel columns a series is reduced to: points[i] = (x, y) kept; a gap (a column
// whose samples are all non-finite) starts a new run. Exposed for the tests.
std::vector<std::vector<std::pair<double, double>>> reduce_to_columns(const std::vector<double>& x,
                                                                      const std::vector<double>& y,
                                                                      double x_lo, double x_hi,
                                                                      int columns);

}  // namespace hil::rig::svg
