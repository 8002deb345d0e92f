// Renders the example run report (example_run_reports.hpp) for the checks that need files: the
// headless Chromium render of the HTML page and the xmllint schema check of the JUnit file.
//   write_example_report RUN_HTML [JUNIT_XML [SUITE_HTML]]
// The JUnit file holds every kind of run: failed, passed, not judged, no verdict, hostile names.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "example_run_reports.hpp"
#include "hil/rig/html_report.hpp"
#include "hil/rig/junit_report.hpp"
#include "hil/rt/output_file.hpp"

namespace {

void write(const std::string& option, const std::string& path, const std::string& text) {
  hil::rt::OutputFile out(option, path);
  out.stream() << text;
  out.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: write_example_report RUN_HTML [JUNIT_XML [SUITE_HTML]]\n";
    return 2;
  }
  namespace t = hil::rig::test;
  try {
    write("RUN_HTML", argv[1], hil::rig::html_run_report(t::example_run_report()));
    nlohmann::json nameless = t::rig_only_report();
    nameless["scenario"] = {{"name", "\x01"}};  // nothing left after escaping
    const std::vector<nlohmann::json> runs = {
        t::example_run_report(), t::passing_run_report(),       t::unjudged_run_report(),
        t::rig_only_report(),    t::hostile_names_run_report(), nameless};
    if (argc > 2) write("JUNIT_XML", argv[2], hil::rig::junit_xml("hil.example", runs));
    if (argc > 3) {
      const std::vector<std::string> hrefs = {"run-report.html", "", "", "", "a&b.html", ""};
      write("SUITE_HTML", argv[3], hil::rig::html_suite_report("example", runs, hrefs));
    }
  } catch (const std::exception& e) {
    std::cerr << "write_example_report: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
