#!/usr/bin/env bash
# The example run report rendered by headless Chromium (tests/support/check_page_in_chromium.sh):
# screenshot in ARTIFACT_DIR/run-report.png, the SVG plots and event markers in the DOM, no
# console error. Fails, never skips, without chromium.
#   check_html_render.sh WRITE_EXAMPLE_REPORT ARTIFACT_DIR
set -euo pipefail
writer=$1 out=$2
mkdir -p "$out"
"$writer" "$out/run-report.html" "$out/render-junit.xml" "$out/suite-report.html"
bash "$(dirname "$0")/../support/check_page_in_chromium.sh" "$out/run-report.html" \
  "$out/run-report.png" 9 events
