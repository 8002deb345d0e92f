#!/usr/bin/env bash
# The example run report rendered by headless Chromium: a non-trivial screenshot (kept in
# ARTIFACT_DIR/run-report.png to look at), the SVG plots in the DOM, no console error. Fails,
# never skips, without chromium.
#   check_html_render.sh WRITE_EXAMPLE_REPORT ARTIFACT_DIR
set -euo pipefail
writer=$1 out=$2
if ! command -v chromium >/dev/null; then
  echo "FAIL: chromium not found (apt-get install chromium fonts-dejavu-core;" \
       "scripts/install-deps.sh)" >&2
  exit 1
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
html=$out/run-report.html png=$out/run-report.png
"$writer" "$html" "$out/render-junit.xml" "$out/suite-report.html"
rm -f "$png"
profile=$(mktemp -d)  # a fresh profile: no state from another run, none left in $HOME
trap 'rm -rf "$profile"' EXIT
chrome=(timeout 120 chromium --headless=new --no-sandbox --disable-gpu --user-data-dir="$profile"
        --no-first-run --hide-scrollbars --run-all-compositor-stages-before-draw
        --virtual-time-budget=5000)

"${chrome[@]}" --screenshot="$png" --window-size=1280,2400 "file://$html" \
  >"$out/chromium-screenshot.log" 2>&1 || { cat "$out/chromium-screenshot.log" >&2; exit 1; }
[ -s "$png" ] || { echo "FAIL: no screenshot at $png" >&2; exit 1; }
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  { echo "FAIL: $png is not a PNG" >&2; exit 1; }
size=$(stat -c %s "$png")
# A blank 1280x2400 page compresses to a few kB; the report with its plots is well over 50 kB.
((size > 50000)) || { echo "FAIL: $png is only $size bytes (blank page?)" >&2; exit 1; }

"${chrome[@]}" --enable-logging=stderr --v=0 --dump-dom "file://$html" \
  >"$out/run-report.dom.html" 2>"$out/chromium-dom.log" ||
  { cat "$out/chromium-dom.log" >&2; exit 1; }
svgs=$(grep -o '<svg' "$out/run-report.dom.html" | wc -l)
expected=$(grep -o '<svg' "$html" | wc -l)
((svgs >= 9 && svgs == expected)) ||
  { echo "FAIL: $svgs <svg> in the DOM, $expected in the page (want >= 9)" >&2; exit 1; }
grep -q '<g class="event">' "$out/run-report.dom.html" ||
  { echo "FAIL: no event markers in the DOM" >&2; exit 1; }
if grep -E "Uncaught|CONSOLE" "$out/chromium-dom.log"; then
  echo "FAIL: console messages while rendering (above; $out/chromium-dom.log)" >&2
  exit 1
fi
echo "rendered: $png ($size bytes), $svgs SVG plots in the DOM, no console errors"
