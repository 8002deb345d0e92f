#include "hil/rig/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "hil/rig/markup_escape.hpp"

namespace hil::rig::svg {
namespace {

constexpr std::array<const char*, 8> kPalette = {"#2563eb", "#059669", "#7c3aed", "#db2777",
                                                 "#0891b2", "#65a30d", "#ea580c", "#475569"};
constexpr double kLeftPx = 70, kRightPx = 18, kTopPx = 30, kBottomPx = 42;
constexpr double kCharPx = 6.2;  // average glyph width at 11 px, for placing the legend

// A pixel coordinate: always finite (a NaN never reaches the SVG, even through a bug upstream).
std::string px(double v) {
  if (!std::isfinite(v)) v = 0;
  return fmt::format("{:.1f}", std::clamp(v, -1e6, 1e6) + 0.0);
}

// The plot area and the data range it shows (log plots map log10 of their values).
struct Frame {
  double left = 0, top = 0, width = 1, height = 1;
  Axis x, y;
  double to_x(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
  double to_y(double v) const { return top + height - (v - y.lo) / (y.hi - y.lo) * height; }
};

Frame frame_for(int width_px, int height_px, Axis x, Axis y) {
  Frame f;
  f.left = kLeftPx;
  f.top = kTopPx;
  f.width = std::max(1.0, width_px - kLeftPx - kRightPx);
  f.height = std::max(1.0, height_px - kTopPx - kBottomPx);
  f.x = std::move(x);
  f.y = std::move(y);
  return f;
}

std::string svg_open(int width_px, int height_px, const std::string& title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" role=\"img\" aria-label=\"{2}\" font-family=\"DejaVu Sans, "
      "Helvetica, Arial, sans-serif\" font-size=\"11\">\n<title>{3}</title>\n"
      "<rect width=\"{0}\" height=\"{1}\" fill=\"#ffffff\"/>\n"
      "<text x=\"{4}\" y=\"17\" font-size=\"13\" font-weight=\"bold\" "
      "fill=\"#111827\">{3}</text>\n",
      width_px, height_px, attribute_escape(title), markup_escape(title), px(kLeftPx));
}

// Grid lines, ticks and their labels, the frame and the axis labels. `log_x` / `log_y` print the
// ticks as powers of ten (the frame holds log10 values there).
std::string axes(const Frame& f, const std::string& x_label, const std::string& y_label, bool log_x,
                 bool log_y) {
  std::string s = "<g class=\"axes\" stroke-width=\"1\">\n";
  const double bottom = f.top + f.height;
  for (double t : f.x.ticks) {
    const std::string label =
        log_x ? fmt::format("{:g}", std::pow(10.0, t)) : tick_label(t, f.x.step);
    s += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#e5e7eb\"/>"
        "<text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\" fill=\"#374151\">{4}</text>\n",
        px(f.to_x(t)), px(f.top), px(bottom), px(bottom + 14), markup_escape(label));
  }
  for (double t : f.y.ticks) {
    const std::string label =
        log_y ? fmt::format("{:g}", std::pow(10.0, t)) : tick_label(t, f.y.step);
    s += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#e5e7eb\"/>"
        "<text x=\"{3}\" y=\"{4}\" text-anchor=\"end\" fill=\"#374151\">{5}</text>\n",
        px(f.left), px(f.to_y(t)), px(f.left + f.width), px(f.left - 5), px(f.to_y(t) + 4),
        markup_escape(label));
  }
  s += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"#9ca3af\"/>\n",
      px(f.left), px(f.top), px(f.width), px(f.height));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#111827\">{}</text>\n",
                   px(f.left + f.width / 2), px(bottom + 32), markup_escape(x_label));
  s += fmt::format(
      "<text transform=\"translate(14 {}) rotate(-90)\" text-anchor=\"middle\" "
      "fill=\"#111827\">{}</text>\n",
      px(f.top + f.height / 2), markup_escape(y_label));
  return s + "</g>\n";
}

std::string centred_note(const Frame& f, const std::string& text) {
  return fmt::format(
      "<text class=\"no-data\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" "
      "font-size=\"13\" fill=\"#6b7280\">{}</text>\n",
      px(f.left + f.width / 2), px(f.top + f.height / 2 + 4), markup_escape(text));
}

}  // namespace

Axis nice_axis(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = hi = 0;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= std::abs(hi) * 1e-12 || hi - lo < std::numeric_limits<double>::min()) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;  // a flat line sits mid-plot
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, max_ticks - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude * 10;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (raw <= m * magnitude) {
      step = m * magnitude;
      break;
    }
  }
  Axis a;
  a.step = step;
  a.lo = std::floor(lo / step + 1e-9) * step;
  a.hi = std::ceil(hi / step - 1e-9) * step;
  for (double t = a.lo; t <= a.hi + step * 1e-6 && a.ticks.size() < 64; t += step) {
    a.ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return a;
}

std::string tick_label(double value, double step) {
  step = std::abs(step);
  if (!std::isfinite(value) || !std::isfinite(step) || step == 0) return "?";
  if (std::abs(value) < step * 1e-6) return "0";  // a tick at zero, never "-0" or "0.0"
  if (std::abs(value) >= 1e6 || step < 1e-4) return fmt::format("{:.3g}", value);
  // As many decimals as make the step a whole number (0.25 -> 2, 2.5 -> 1, 50 -> 0).
  int decimals = 0;
  for (double scaled = step; decimals < 9; ++decimals, scaled *= 10) {
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
  }
  return fmt::format("{:.{}f}", value, decimals);
}

namespace {

// One pixel column's samples while they come in: the first finite min and max (by index).
struct Column {
  int index = -1;
  bool any_finite = false;
  std::size_t min_i = 0, max_i = 0;
};

void flush_column(const Column& c, const std::vector<double>& x, const std::vector<double>& y,
                  std::vector<std::vector<std::pair<double, double>>>& runs) {
  if (c.index < 0) return;
  if (!c.any_finite) {  // a column of NaN only: a visible gap
    if (!runs.back().empty()) runs.emplace_back();
    return;
  }
  const std::size_t a = std::min(c.min_i, c.max_i), b = std::max(c.min_i, c.max_i);
  runs.back().emplace_back(x[a], y[a]);
  if (b != a) runs.back().emplace_back(x[b], y[b]);
}

}  // namespace

std::vector<std::vector<std::pair<double, double>>> reduce_to_columns(const std::vector<double>& x,
                                                                      const std::vector<double>& y,
                                                                      double x_lo, double x_hi,
                                                                      int columns) {
  std::vector<std::vector<std::pair<double, double>>> runs(1);
  const std::size_t n = std::min(x.size(), y.size());
  const double span = x_hi > x_lo ? x_hi - x_lo : 1.0;
  columns = std::max(columns, 1);
  Column c;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) continue;  // no place on the axis
    const int col = std::clamp(static_cast<int>((x[i] - x_lo) / span * columns), 0, columns - 1);
    if (col != c.index) {
      flush_column(c, x, y, runs);
      c = Column{col, false, 0, 0};
    }
    if (!std::isfinite(y[i])) continue;
    if (!c.any_finite) {
      c.any_finite = true;
      c.min_i = c.max_i = i;
    }
    if (y[i] < y[c.min_i]) c.min_i = i;
    if (y[i] > y[c.max_i]) c.max_i = i;
  }
  flush_column(c, x, y, runs);
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

namespace {

// One series as a path (runs joined by lines; a run of one point drawn as a dot).
std::string series_path(const Frame& f, const std::vector<double>& x, const Series& s,
                        const std::string& color) {
  const auto runs = reduce_to_columns(x, s.y, f.x.lo, f.x.hi, static_cast<int>(f.width));
  std::string d, dots;
  for (const auto& run : runs) {
    if (run.size() == 1) {
      dots += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"2.5\" fill=\"{}\"/>\n",
                          px(f.to_x(run[0].first)), px(f.to_y(run[0].second)), color);
      continue;
    }
    for (std::size_t i = 0; i < run.size(); ++i) {
      d += fmt::format("{}{} {} ", i == 0 ? 'M' : 'L', px(f.to_x(run[i].first)),
                       px(f.to_y(run[i].second)));
    }
  }
  std::string out = fmt::format("<g class=\"series\"><title>{}</title>\n", markup_escape(s.label));
  if (!d.empty()) {
    d.pop_back();
    out += fmt::format(
        "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" "
        "stroke-linejoin=\"round\"/>\n",
        d, color);
  }
  return out + dots + "</g>\n";
}

std::string limit_lines(const Frame& f, const std::vector<Limit>& limits) {
  std::string s;
  for (const auto& l : limits) {
    if (!std::isfinite(l.y)) continue;
    const double y = f.to_y(l.y);
    s += fmt::format(
        "<g class=\"limit\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
        "stroke=\"#dc2626\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"/>"
        "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#dc2626\">{}</text></g>\n",
        px(f.left), px(y), px(f.left + f.width), px(y), px(f.left + f.width - 4), px(y - 3),
        markup_escape(l.label));
  }
  return s;
}

// Every marker: a span (shaded) or a line, with its label near the top; labels step down over
// three rows so neighbours do not print over each other.
std::string event_markers(const Frame& f, const std::vector<Marker>& markers) {
  std::string s;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const Marker& m = markers[i];
    if (!std::isfinite(m.time_s)) continue;
    const double x0 = f.to_x(m.time_s);
    s += fmt::format("<g class=\"event\"><title>{}</title>", markup_escape(m.description));
    if (std::isfinite(m.end_s) && m.end_s > m.time_s) {
      const double w = std::max(1.0, f.to_x(m.end_s) - x0);
      s += fmt::format(
          "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#f59e0b\" "
          "fill-opacity=\"0.18\"/>",
          px(x0), px(f.top), px(w), px(f.height));
    }
    s += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#d97706\" "
        "stroke-width=\"1\"/>",
        px(x0), px(f.top), px(f.top + f.height));
    const bool right_half = x0 > f.left + f.width * 0.8;  // keep the label inside the frame
    s += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"{}\" font-size=\"10\" "
        "fill=\"#92400e\">{}</text></g>\n",
        px(x0 + (right_half ? -3 : 3)), px(f.top + 11 + static_cast<double>(i % 3) * 11),
        right_half ? "end" : "start", markup_escape(m.label));
  }
  return s;
}

std::string legend(const Frame& f, const std::vector<std::string>& labels,
                   const std::vector<std::string>& colors) {
  std::string s;
  double x = f.left + f.width;
  for (std::size_t i = labels.size(); i-- > 0;) {
    x -= static_cast<double>(labels[i].size()) * kCharPx + 30;
    s += fmt::format(
        "<line x1=\"{0}\" y1=\"13\" x2=\"{1}\" y2=\"13\" stroke=\"{2}\" "
        "stroke-width=\"2\"/><text x=\"{3}\" y=\"17\" fill=\"#374151\">{4}</text>\n",
        px(x), px(x + 16), colors[i], px(x + 20), markup_escape(labels[i]));
  }
  return s;
}

void widen(double v, double& lo, double& hi) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

// The data range over the finite values, the limits and the markers (so every event shows).
std::pair<Axis, Axis> line_plot_axes(const LinePlot& p, bool& any_point) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  any_point = false;
  for (const auto& s : p.series) {
    for (std::size_t i = 0; i < std::min(p.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(p.x[i]) || !std::isfinite(s.y[i])) continue;
      any_point = true;
      widen(p.x[i], x_lo, x_hi);
      widen(s.y[i], y_lo, y_hi);
    }
  }
  for (const auto& l : p.limits) widen(l.y, y_lo, y_hi);
  for (const auto& m : p.markers) {
    widen(m.time_s, x_lo, x_hi);
    if (m.end_s > m.time_s) widen(m.end_s, x_lo, x_hi);
  }
  if (x_lo > x_hi) x_lo = x_hi = 0;
  if (y_lo > y_hi) y_lo = y_hi = 0;
  Axis x = nice_axis(x_lo, x_hi, 10);
  if (x_hi > x_lo) {  // time starts and ends where the data does, ticks inside it
    x.lo = x_lo;
    x.hi = x_hi;
    std::erase_if(x.ticks, [&](double t) { return t < x_lo - 1e-9 || t > x_hi + 1e-9; });
  }
  return {x, nice_axis(y_lo, y_hi, 5)};
}

}  // namespace

std::string line_plot(const LinePlot& p) {
  bool any_point = false;
  auto [x_axis, y_axis] = line_plot_axes(p, any_point);
  const Frame f = frame_for(p.width_px, p.height_px, std::move(x_axis), std::move(y_axis));
  std::string s = svg_open(p.width_px, p.height_px, p.title);
  s += axes(f, p.x_label, p.y_label, false, false);
  s += event_markers(f, p.markers);
  s += limit_lines(f, p.limits);
  std::vector<std::string> labels, colors;
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const auto& series = p.series[i];
    const std::string color =
        series.color.empty() ? std::string(kPalette[i % kPalette.size()]) : series.color;
    s += series_path(f, p.x, series, color);
    labels.push_back(series.label);
    colors.push_back(color);
  }
  if (!any_point) s += centred_note(f, "no samples");
  if (p.series.size() > 1) s += legend(f, labels, colors);
  return s + "</svg>\n";
}

namespace {

// Decades (log10 values) covering [lo, hi] (both > 0); every second one past 6 decades.
Axis log_axis(double lo, double hi) {
  Axis a;
  a.lo = std::floor(std::log10(lo));
  a.hi = std::max(a.lo + 1, std::ceil(std::log10(hi)));
  a.step = a.hi - a.lo > 6 ? 2 : 1;
  const bool few = a.hi - a.lo <= 2;  // over one or two decades 2 and 5 get ticks too
  for (double t = a.lo; t <= a.hi + 1e-9; t += a.step) {
    a.ticks.push_back(t);
    if (few && t < a.hi) {
      a.ticks.push_back(t + std::log10(2.0));
      a.ticks.push_back(t + std::log10(5.0));
    }
  }
  return a;
}

// A bucket from 0 (it holds the values <= 0) has no place on a log axis: a narrow bar at its
// upper edge.
double bar_lo(const Bar& b) {
  return b.lo > 0 ? b.lo : b.hi / 1.25;
}

std::vector<Bar> drawable_bars(const std::vector<Bar>& bars) {
  std::vector<Bar> out;
  for (const auto& b : bars) {
    if (std::isfinite(b.lo) && std::isfinite(b.hi) && std::isfinite(b.n) && b.n > 0 && b.hi > 0 &&
        b.hi >= b.lo) {
      out.push_back(b);
    }
  }
  return out;
}

}  // namespace

std::string histogram_plot(const HistogramPlot& p) {
  const std::vector<Bar> bars = drawable_bars(p.bars);
  double lo = std::numeric_limits<double>::infinity(), hi = 0, n_max = 1;
  for (const auto& b : bars) {
    lo = std::min(lo, bar_lo(b));
    hi = std::max(hi, b.hi);
    n_max = std::max(n_max, b.n);
  }
  if (bars.empty()) lo = 1, hi = 1000;
  // Counts on a log scale shifted by one decade, so a bucket of 1 sample is still a bar.
  Axis y = log_axis(1, n_max);
  y.lo = -1;
  const Frame f = frame_for(p.width_px, p.height_px, log_axis(lo, hi), y);
  std::string s = svg_open(p.width_px, p.height_px, p.title);
  s += axes(f, p.x_label, "samples (log)", true, true);
  s += "<g class=\"bars\" fill=\"#2563eb\" fill-opacity=\"0.85\">\n";
  for (const auto& b : bars) {
    const double x0 = f.to_x(std::log10(bar_lo(b)));
    const double x1 = f.to_x(std::log10(b.hi));
    const double top = f.to_y(std::log10(b.n));
    s += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"><title>{:.4g} .. {:.4g}: "
        "{:.0f}</title></rect>\n",
        px(x0), px(top), px(std::max(1.5, x1 - x0)), px(f.top + f.height - top), b.lo, b.hi, b.n);
  }
  s += "</g>\n";
  if (bars.empty()) s += centred_note(f, "no samples");
  return s + "</svg>\n";
}

}  // namespace hil::rig::svg
