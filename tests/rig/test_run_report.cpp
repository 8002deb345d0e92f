// The report renderers (issue 14): histogram buckets as JSON, JUnit XML and the HTML pages with
// their SVG plots, from run reports built here (example_run_reports.hpp) and variants of them:
// pass, fail, not judged, missing keys, NaN in a trace, 1 and 0 samples, hostile names.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "example_run_reports.hpp"
#include "hil/rig/histogram_json.hpp"
#include "hil/rig/html_report.hpp"
#include "hil/rig/junit_report.hpp"
#include "hil/rig/markup_escape.hpp"
#include "hil/rig/run_report_view.hpp"
#include "hil/rig/svg_plot.hpp"
#include "hil/rt/latency_histogram.hpp"

namespace {

using nlohmann::json;
namespace t = hil::rig::test;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const hil::rig::JunitContext kContext{"2024-05-01T12:00:00", "rig-host"};

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<std::string> svgs_of(const std::string& html) {
  std::vector<std::string> out;
  for (auto at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) {
    const auto end = html.find("</svg>", at);
    out.push_back(html.substr(at, end == std::string::npos ? end : end + 6 - at));
  }
  return out;
}

// "nan" / "inf" as a word (any case): what printf makes of a non-finite double.
bool has_non_finite_text(const std::string& svg) {
  static const std::regex word("(^|[^a-z])(nan|inf)([^a-z]|$)", std::regex::icase);
  return std::regex_search(svg, word);
}

// The points of every path in an SVG ("M x y L x y ..." pairs).
std::size_t path_points(const std::string& svg) {
  std::size_t n = 0;
  for (auto at = svg.find(" d=\""); at != std::string::npos; at = svg.find(" d=\"", at + 1)) {
    const auto end = svg.find('"', at + 4);
    const std::string d = svg.substr(at + 4, end - at - 4);
    n += count_of(d, "M") + count_of(d, "L");
  }
  return n;
}

std::string attribute_of(const std::string& xml, const std::string& element,
                         const std::string& name) {
  const auto at = xml.find("<" + element + " ");
  if (at == std::string::npos) return "<no element>";
  const auto end = xml.find('>', at);
  const std::regex re(" " + name + "=\"([^\"]*)\"");
  std::smatch m;
  const std::string tag = xml.substr(at, end - at);
  return std::regex_search(tag, m, re) ? m[1].str() : "<no attribute>";
}

}  // namespace

// --- histogram_buckets_json ------------------------------------------------------------------

TEST(HistogramBucketsJson, EmptyHistogramHasNoBuckets) {
  const json j = hil::rig::histogram_buckets_json(hil::rt::LatencyHistogram{});
  EXPECT_EQ(j["count"], 0);
  EXPECT_EQ(j["unit"], "us");
  EXPECT_TRUE(j["buckets"].empty());
}

TEST(HistogramBucketsJson, FewValuesAreExactBucketsHoldingTheirValues) {
  hil::rt::LatencyHistogram h;
  const std::vector<int64_t> values_ns = {100, 12'000, 12'010, 250'000, 3'000'000};
  for (int64_t v : values_ns) h.record(v);
  const json j = hil::rig::histogram_buckets_json(h);
  ASSERT_EQ(j["buckets"].size(), 4u);  // 12.000 and 12.010 us share a 62.5 ns bucket
  uint64_t sum = 0;
  for (const auto& b : j["buckets"]) sum += b["n"].get<uint64_t>();
  EXPECT_EQ(sum, h.count());
  for (int64_t v : values_ns) {
    const double us = static_cast<double>(v) / 1e3;
    int holders = 0;
    for (const auto& b : j["buckets"]) holders += b["lo_us"] <= us && us <= b["hi_us"] ? 1 : 0;
    EXPECT_EQ(holders, 1) << v;
  }
}

TEST(HistogramBucketsJson, WideSpreadIsCoalescedToAtMost200WithExactCounts) {
  hil::rt::LatencyHistogram h;
  // Every bucket from 1 ns to ~17 min: thousands of non-empty buckets.
  for (double v = 1; v < 1e12; v *= 1.001) h.record(static_cast<int64_t>(v));
  h.add_overflow(7, 2'000'000'000'000);
  const json j = hil::rig::histogram_buckets_json(h);
  const auto& buckets = j["buckets"];
  EXPECT_LE(buckets.size(), 200u);
  EXPECT_GT(buckets.size(), 50u);  // merged, not collapsed
  uint64_t sum = 0;
  double previous_hi = -1;
  for (const auto& b : buckets) {
    sum += b["n"].get<uint64_t>();
    EXPECT_LE(b["lo_us"].get<double>(), b["hi_us"].get<double>());
    EXPECT_GT(b["lo_us"].get<double>(), previous_hi);  // ordered, no overlap
    previous_hi = b["hi_us"].get<double>();
  }
  EXPECT_EQ(j["overflow"], 7);
  EXPECT_EQ(sum + 7, h.count());
  EXPECT_EQ(j["count"], h.count());
}

TEST(HistogramBucketsJson, ExampleReportHistogramsSumToTheirCounts) {
  const json r = t::example_run_report();
  for (const char* key : {"dut_latency", "dut_period", "wakeup_latency"}) {
    const auto& h = r["histograms"][key];
    uint64_t sum = 0;
    for (const auto& b : h["buckets"]) sum += b["n"].get<uint64_t>();
    EXPECT_EQ(sum + h["overflow"].get<uint64_t>(), h["count"].get<uint64_t>()) << key;
    EXPECT_LE(h["buckets"].size(), 200u) << key;
  }
}

// --- escaping ----------------------------------------------------------------------------------

TEST(MarkupEscape, EscapesMarkupDropsControlsAndRepairsUtf8) {
  using hil::rig::attribute_escape;
  using hil::rig::markup_escape;
  EXPECT_EQ(markup_escape("<&\"'>"), "&lt;&amp;&quot;&#39;&gt;");
  EXPECT_EQ(markup_escape("a\x01\x1f\rb\x7f"), "ab\x7f");
  EXPECT_EQ(markup_escape("tab\tnl\n"), "tab\tnl\n");
  EXPECT_EQ(attribute_escape("tab\tnl\n"), "tab&#9;nl&#10;");
  EXPECT_EQ(markup_escape("\xff x \xc3"), "\xEF\xBF\xBD x \xEF\xBF\xBD");
  EXPECT_EQ(markup_escape("\xed\xa0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // surrogate
  EXPECT_EQ(markup_escape("µs °C ✓"), "µs °C ✓");
}

// --- JUnit -------------------------------------------------------------------------------------

TEST(JunitXml, CountsAndAttributes) {
  const std::vector<json> runs = {t::passing_run_report(), t::example_run_report(),
                                  t::unjudged_run_report(), t::rig_only_report()};
  const std::string xml = hil::rig::junit_xml("campaign", runs, kContext);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ", 0), 0u) << xml;
  EXPECT_EQ(count_of(xml, "<testsuite "), 1u);
  EXPECT_EQ(attribute_of(xml, "testsuite", "name"), "campaign");
  EXPECT_EQ(attribute_of(xml, "testsuite", "tests"), "4");
  EXPECT_EQ(attribute_of(xml, "testsuite", "failures"), "1");
  EXPECT_EQ(attribute_of(xml, "testsuite", "errors"), "2");  // exit 3, and no verdict at all
  EXPECT_EQ(attribute_of(xml, "testsuite", "skipped"), "0");
  EXPECT_EQ(attribute_of(xml, "testsuite", "time"), "22.600");
  EXPECT_EQ(attribute_of(xml, "testsuite", "timestamp"), "2024-05-01T12:00:00");
  EXPECT_EQ(attribute_of(xml, "testsuite", "hostname"), "rig-host");
  EXPECT_EQ(count_of(xml, "<testcase "), 4u);
  EXPECT_EQ(attribute_of(xml, "testcase", "classname"), "campaign.rwp");
  EXPECT_EQ(attribute_of(xml, "testcase", "name"), "rwp_lqr_passing");
  EXPECT_EQ(attribute_of(xml, "testcase", "time"), "10.200");
  EXPECT_NE(xml.find("classname=\"campaign.cart\" name=\"cart_swing_up\" time=\"2.000\""),
            std::string::npos);
  EXPECT_EQ(count_of(xml, "<failure "), 1u);
  EXPECT_EQ(count_of(xml, "<error "), 2u);
  EXPECT_EQ(count_of(xml, "<system-out>"), 4u);
}

TEST(JunitXml, FailureNamesEachFailedCriterionWithFigureLimitAndTime) {
  json r = t::example_run_report();
  r["criteria"][1]["passed"] = false;
  r["criteria"][1]["measured"] = 17.25;
  r["criteria"][1]["first_violation_s"] = 4.5;
  const std::string xml = hil::rig::junit_xml("s", {r}, kContext);
  const std::string message = attribute_of(xml, "failure", "message");
  EXPECT_NE(message.find("settle: measured 2.46 deg &gt; limit 0.5 deg, first violation at "
                         "t=2.340 s"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("never_fall: measured 17.25 deg &gt; limit 15 deg, first violation at "
                         "t=4.500 s"),
            std::string::npos)
      << message;
  EXPECT_EQ(attribute_of(xml, "failure", "type"), "settle,max_abs");
  EXPECT_NE(xml.find("still swinging at 2.5 deg"), std::string::npos);  // the criterion's message
}

TEST(JunitXml, CriterionNamingItsQuantityReadsLikeTheSpec) {
  json c = t::example_run_report()["criteria"][0];
  c["quantity"] = "max |angle from upright|";
  c["measured"] = 12.3;
  EXPECT_EQ(hil::rig::criterion_failure_line(c),
            "settle: max |angle from upright| 12.3 deg > 0.5 deg, first violation at t=2.340 s");
}

TEST(JunitXml, UnjudgedRunIsAnErrorWithTheReasonAndListsUnjudgedCriteria) {
  const std::string xml = hil::rig::junit_xml("s", {t::unjudged_run_report()}, kContext);
  EXPECT_EQ(attribute_of(xml, "error", "type"), "dut never answered");
  EXPECT_EQ(attribute_of(xml, "error", "message"), "dut never answered (exit code 3)");
  EXPECT_NE(xml.find("not judged: settle (the plant never started)"), std::string::npos) << xml;
  EXPECT_NE(xml.find("criterion kind"), std::string::npos);  // the criteria table as text
}

TEST(JunitXml, MissingKeysNeverThrow) {
  for (const json& r : {json::object(), json(42), json::array(), t::rig_only_report(),
                        json{{"verdict", nullptr}, {"criteria", "x"}, {"scenario", 7}}}) {
    std::string xml;
    ASSERT_NO_THROW(xml = hil::rig::junit_xml("s", {r}, kContext)) << r.dump();
    EXPECT_EQ(attribute_of(xml, "error", "type"), "verdict not recorded");
    EXPECT_EQ(attribute_of(xml, "testcase", "name"), "unnamed run");
  }
  EXPECT_NO_THROW(hil::rig::junit_xml("s", {}));  // the real clock and host name
}

TEST(JunitXml, EscapesEverything) {
  const std::string xml =
      hil::rig::junit_xml("suite<&\"'>", {t::hostile_names_run_report()}, kContext);
  EXPECT_EQ(attribute_of(xml, "testsuite", "name"), "suite&lt;&amp;&quot;&#39;&gt;");
  EXPECT_EQ(attribute_of(xml, "testcase", "name"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(attribute_of(xml, "testcase", "classname"),
            "suite&lt;&amp;&quot;&#39;&gt;.rwp&lt;&amp;&quot;&#39;&gt;");
  EXPECT_EQ(attribute_of(xml, "failure", "type"), "settle&quot;kind&#39;");
  EXPECT_EQ(xml.find("<script>"), std::string::npos);
  EXPECT_EQ(xml.find("</system-out> <"), std::string::npos);
  for (char c = 1; c < 0x20; ++c) {
    if (c != '\n' && c != '\t') {
      EXPECT_EQ(xml.find(c), std::string::npos) << static_cast<int>(c);
    }
  }
  EXPECT_EQ(xml.find('\xff'), std::string::npos);
  EXPECT_NE(xml.find("bad byte \xEF\xBF\xBD, bell , tab\tok"), std::string::npos);
}

// --- HTML run page -----------------------------------------------------------------------------

TEST(HtmlRunReport, OneSvgPerPlotWithEveryEventMarkedAndNoNonFiniteText) {
  const json r = t::example_run_report();
  const std::string html = hil::rig::html_run_report(r);
  const auto svgs = svgs_of(html);
  // judged + duty + 4 state components + 3 histograms
  ASSERT_EQ(svgs.size(), 9u);
  for (std::size_t i = 0; i < svgs.size(); ++i) {
    EXPECT_FALSE(has_non_finite_text(svgs[i])) << i;
    if (i < 6) {  // the line plots
      EXPECT_EQ(count_of(svgs[i], "<g class=\"event\">"), 2u) << i;
    }
  }
  EXPECT_EQ(count_of(svgs[0], "<g class=\"limit\">"), 4u);  // 2 deg limits, mirrored below 0
  EXPECT_NE(html.find("<div class=\"banner fail\">FAIL"), std::string::npos);
  EXPECT_NE(html.find("<title>rwp_lqr_5deg_impulse"), std::string::npos);
  EXPECT_NE(html.find("<h1>rwp_lqr_5deg_impulse</h1>"), std::string::npos);
  EXPECT_NE(html.find("t=2.340 s"), std::string::npos);
  EXPECT_NE(html.find("torque_impulse"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // nothing fetched
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(count_of(html, "<td class=\"fail\">fail</td>"), 1u);
  EXPECT_EQ(count_of(html, "<td class=\"pass\">pass</td>"), 2u);
  for (const char* table : {"Loop wake-up latency", "Link", "DUT latency", "Rig events"}) {
    EXPECT_NE(html.find(std::string("<h3>") + table + "</h3>"), std::string::npos) << table;
  }
}

TEST(HtmlRunReport, VerdictBannerColours) {
  EXPECT_NE(hil::rig::html_run_report(t::passing_run_report()).find("banner pass\">PASS"),
            std::string::npos);
  const std::string other = hil::rig::html_run_report(t::unjudged_run_report());
  EXPECT_NE(other.find("banner other\">ERROR<small>dut never answered (exit code 3)"),
            std::string::npos);
  EXPECT_NE(other.find("<td class=\"other\">not judged</td>"), std::string::npos);
}

TEST(HtmlRunReport, NanAndInfInATraceAreSkipped) {
  json r = t::example_run_report();
  auto& values = r["trace"]["judged"]["values"];
  values[10] = kNaN;
  values[11] = kInf;
  values[500] = nullptr;  // a NaN that went through a JSON file
  r["trace"]["time_s"][20] = -kInf;
  r["trace"]["state"]["values"][0] = json::array({kNaN, kNaN});  // shorter than time, all NaN
  r["criteria"][0]["limit"] = kNaN;
  r["criteria"][1]["measured"] = kInf;
  r["timeline"].push_back({{"time_s", kNaN}, {"kind", "broken"}});
  std::string html;
  ASSERT_NO_THROW(html = hil::rig::html_run_report(r));
  const auto svgs = svgs_of(html);
  ASSERT_EQ(svgs.size(), 9u);
  for (const auto& svg : svgs) EXPECT_FALSE(has_non_finite_text(svg)) << svg.substr(0, 2000);
  EXPECT_GT(path_points(svgs[0]), 100u);  // the rest of the trace is still drawn
  EXPECT_NE(svgs[2].find("no samples"), std::string::npos);
}

TEST(HtmlRunReport, OnePointAndNoPointTraces) {
  json r = t::example_run_report();
  r["trace"] = {{"time_s", {1.5}},
                {"judged", {{"name", "angle"}, {"unit", "deg"}, {"values", {0.7}}}},
                {"duty", {{"names", {"motor_duty"}}, {"values", {{0.1}}}}},
                {"state", {{"names", json::array()}, {"values", json::array()}}}};
  std::string html = hil::rig::html_run_report(r);
  auto svgs = svgs_of(html);
  ASSERT_EQ(svgs.size(), 5u);  // judged, duty, 3 histograms
  EXPECT_NE(svgs[0].find("<circle"), std::string::npos);
  for (const auto& svg : svgs) EXPECT_FALSE(has_non_finite_text(svg));
  r["trace"] = {{"time_s", json::array()},
                {"judged", {{"name", "angle"}, {"values", json::array()}}}};
  html = hil::rig::html_run_report(r);
  svgs = svgs_of(html);
  ASSERT_EQ(svgs.size(), 4u);
  EXPECT_NE(svgs[0].find("no samples"), std::string::npos);
  EXPECT_EQ(count_of(svgs[0], "<g class=\"event\">"), 2u);  // the events still show
  EXPECT_NE(html.find("duty trace: not recorded"), std::string::npos);
  for (const auto& svg : svgs) EXPECT_FALSE(has_non_finite_text(svg));
}

TEST(HtmlRunReport, MissingKeysSayNotRecorded) {
  for (const json& r : {json::object(), json(nullptr), t::rig_only_report(),
                        json{{"trace", 3}, {"histograms", {{"dut_latency", "x"}}}}}) {
    std::string html;
    ASSERT_NO_THROW(html = hil::rig::html_run_report(r)) << r.dump().substr(0, 200);
    EXPECT_NE(html.find("not recorded"), std::string::npos);
    EXPECT_NE(html.find("</html>"), std::string::npos);
  }
  const std::string html = hil::rig::html_run_report(t::rig_only_report());
  EXPECT_NE(html.find("trace: not recorded"), std::string::npos);
  EXPECT_NE(html.find("criteria: not recorded"), std::string::npos);
  EXPECT_EQ(svgs_of(html).size(), 3u);  // the histograms are there
  const std::string empty = hil::rig::html_run_report(json::object());
  EXPECT_NE(empty.find("Loop: not recorded"), std::string::npos);
  EXPECT_NE(empty.find("banner other\">ERROR<small>verdict not recorded"), std::string::npos);
}

TEST(HtmlRunReport, EmptyHistogramSaysNoSamples) {
  json r = t::example_run_report();
  r["histograms"]["dut_period"] = hil::rig::histogram_buckets_json(hil::rt::LatencyHistogram{});
  const auto svgs = svgs_of(hil::rig::html_run_report(r));
  ASSERT_EQ(svgs.size(), 9u);
  EXPECT_NE(svgs[7].find("no samples"), std::string::npos);
  EXPECT_EQ(svgs[6].find("no samples"), std::string::npos);
}

TEST(HtmlRunReport, HostileNamesAreEscaped) {
  const std::string html = hil::rig::html_run_report(t::hostile_names_run_report());
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_EQ(html.find("a<b"), std::string::npos);
  EXPECT_EQ(html.find("theta<"), std::string::npos);
  EXPECT_EQ(html.find("impulse<"), std::string::npos);
  EXPECT_NE(html.find("a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"), std::string::npos);
  EXPECT_NE(html.find("State: theta&lt;&amp;&quot;&#39;&gt;"), std::string::npos);
  EXPECT_EQ(html.find('\x01'), std::string::npos);
  EXPECT_EQ(html.find('\xff'), std::string::npos);
}

// --- HTML suite page ---------------------------------------------------------------------------

TEST(HtmlSuiteReport, TableOfRunsWithLinksAndTotals) {
  const std::vector<json> runs = {t::passing_run_report(), t::example_run_report(),
                                  t::unjudged_run_report()};
  const std::string html = hil::rig::html_suite_report(
      "nightly<&>", runs, {"runs/pass.html", "runs/fail&1.html"});  // no href for the third
  EXPECT_NE(html.find("<h1>Suite nightly&lt;&amp;&gt;</h1>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"runs/pass.html\">"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"runs/fail&amp;1.html\">"), std::string::npos);
  EXPECT_EQ(count_of(html, "<a href="), 2u);
  EXPECT_NE(html.find("banner fail\">1 of 3 runs passed"), std::string::npos);
  EXPECT_NE(html.find("<td>settle</td>"), std::string::npos);              // failed criterion
  EXPECT_NE(html.find("<td>dut never answered</td>"), std::string::npos);  // reason
  EXPECT_NE(html.find("total: 3 runs</th><th>1 pass, 1 fail, 1 error"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">22.6</td>"), std::string::npos);
  EXPECT_NO_THROW(hil::rig::html_suite_report("empty", {}, {}));
  EXPECT_NO_THROW(hil::rig::html_suite_report("junk", {json(1), json::object()}, {"a"}));
}

// --- SVG plotting ------------------------------------------------------------------------------

TEST(SvgPlot, NiceAxisTicks) {
  const auto a = hil::rig::svg::nice_axis(0.13, 9.7, 6);
  EXPECT_DOUBLE_EQ(a.step, 2.0);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 10.0);
  EXPECT_EQ(a.ticks, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto b = hil::rig::svg::nice_axis(-0.26, 0.49, 5);
  EXPECT_DOUBLE_EQ(b.step, 0.2);
  ASSERT_EQ(b.ticks.size(), 6u);  // -0.4 .. 0.6
  EXPECT_EQ(b.ticks[2], 0.0);
  EXPECT_EQ(hil::rig::svg::tick_label(b.ticks[2], b.step), "0");
  EXPECT_EQ(hil::rig::svg::tick_label(-1e-17, b.step), "0");  // never "-0"
  EXPECT_EQ(hil::rig::svg::tick_label(-0.25, 0.25), "-0.25");
  EXPECT_EQ(hil::rig::svg::tick_label(2.5, 2.5), "2.5");
  EXPECT_EQ(hil::rig::svg::tick_label(100, 50), "100");
  const auto flat = hil::rig::svg::nice_axis(3, 3);  // one value: a range around it
  EXPECT_LT(flat.lo, 3);
  EXPECT_GT(flat.hi, 3);
  const auto bad = hil::rig::svg::nice_axis(kNaN, kInf);
  EXPECT_TRUE(std::isfinite(bad.lo) && std::isfinite(bad.hi) && bad.hi > bad.lo);
}

TEST(SvgPlot, LongSeriesIsDecimatedToAtMost2000PointsKeepingPeaks) {
  hil::rig::svg::LinePlot p;
  p.title = "long";
  std::vector<double> y;
  for (int i = 0; i < 200'000; ++i) {
    p.x.push_back(i * 1e-4);
    y.push_back(i == 123'457 ? 50.0 : std::sin(i * 1e-3));
  }
  p.series.push_back({"y", y, ""});
  const std::string svg = hil::rig::svg::line_plot(p);
  EXPECT_LE(path_points(svg), 2000u);
  EXPECT_GT(path_points(svg), 500u);
  EXPECT_NE(svg.find(">60<"), std::string::npos) << "the peak sets the axis";
  const auto runs = hil::rig::svg::reduce_to_columns(p.x, y, 0, 20, 800);
  double peak = 0;
  for (const auto& run : runs) {
    for (const auto& [x, v] : run) peak = std::max(peak, v);
  }
  EXPECT_EQ(peak, 50.0);
}

TEST(SvgPlot, GapsAtNonFiniteColumnsAndDotsForSinglePoints) {
  const std::vector<double> x = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> y = {1, 2, kNaN, 4, kInf, 6, 7};
  const auto runs = hil::rig::svg::reduce_to_columns(x, y, 0, 6, 7);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].size(), 2u);
  EXPECT_EQ(runs[1].size(), 1u);
  EXPECT_EQ(runs[2].size(), 2u);
  hil::rig::svg::LinePlot p;
  p.x = x;
  p.series.push_back({"y", y, ""});
  const std::string svg = hil::rig::svg::line_plot(p);
  EXPECT_EQ(count_of(svg, "<circle"), 1u);
  EXPECT_EQ(count_of(svg, "M"), 2u + count_of(p.title, "M"));
  EXPECT_TRUE(hil::rig::svg::reduce_to_columns({}, {}, 0, 1, 10).empty());
}

TEST(SvgPlot, HistogramOfNothingSaysNoSamples) {
  hil::rig::svg::HistogramPlot p;
  p.title = "empty";
  EXPECT_NE(hil::rig::svg::histogram_plot(p).find("no samples"), std::string::npos);
  p.bars = {{0, 0.5, 3}, {kNaN, 1, 2}, {1, 2, kInf}, {10, 11, 1e9}};
  const std::string svg = hil::rig::svg::histogram_plot(p);
  EXPECT_FALSE(has_non_finite_text(svg));
  EXPECT_EQ(count_of(svg, "</title></rect>"), 2u) << svg;  // the two drawable bars
}
