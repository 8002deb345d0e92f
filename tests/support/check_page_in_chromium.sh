#!/usr/bin/env bash
# One HTML report page in headless Chromium: a non-trivial screenshot (kept to look at), at least
# MIN_SVGS SVG plots in the rendered DOM (as many as in the page), the event markers when asked,
# and no console error. Fails, never skips, without chromium.
#   check_page_in_chromium.sh HTML PNG MIN_SVGS [events]
set -euo pipefail
html=$1 png=$2 min_svgs=$3 want_events=${4:-}
if ! command -v chromium >/dev/null; then
  echo "FAIL: chromium not found (apt-get install chromium fonts-dejavu-core;" \
       "scripts/install-deps.sh)" >&2
  exit 1
fi
html=$(cd "$(dirname "$html")" && pwd)/$(basename "$html")
out=$(dirname "$png") name=$(basename "$png" .png)
rm -f "$png"
profile=$(mktemp -d)  # a fresh profile: no state from another run, none left in $HOME
trap 'rm -rf "$profile"' EXIT
chrome=(timeout 120 chromium --headless=new --no-sandbox --disable-gpu --user-data-dir="$profile"
        --no-first-run --hide-scrollbars --run-all-compositor-stages-before-draw
        --virtual-time-budget=5000)

"${chrome[@]}" --screenshot="$png" --window-size=1280,2400 "file://$html" \
  >"$out/$name-screenshot.log" 2>&1 || { cat "$out/$name-screenshot.log" >&2; exit 1; }
[ -s "$png" ] || { echo "FAIL: no screenshot at $png" >&2; exit 1; }
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  { echo "FAIL: $png is not a PNG" >&2; exit 1; }
size=$(stat -c %s "$png")
# A blank 1280x2400 page compresses to a few kB; a report with its tables is well over 30 kB.
((size > 30000)) || { echo "FAIL: $png is only $size bytes (blank page?)" >&2; exit 1; }

"${chrome[@]}" --enable-logging=stderr --v=0 --dump-dom "file://$html" \
  >"$out/$name.dom.html" 2>"$out/$name-dom.log" || { cat "$out/$name-dom.log" >&2; exit 1; }
# (grep finds nothing on a page without plots: not an error here)
svgs=$({ grep -o '<svg' "$out/$name.dom.html" || true; } | wc -l)
expected=$({ grep -o '<svg' "$html" || true; } | wc -l)
((svgs >= min_svgs && svgs == expected)) ||
  { echo "FAIL: $svgs <svg> in the DOM, $expected in the page (want >= $min_svgs)" >&2; exit 1; }
if [ -n "$want_events" ]; then
  grep -q '<g class="event">' "$out/$name.dom.html" ||
    { echo "FAIL: no event markers in the DOM" >&2; exit 1; }
fi
if grep -E "Uncaught|CONSOLE" "$out/$name-dom.log"; then
  echo "FAIL: console messages while rendering (above; $out/$name-dom.log)" >&2
  exit 1
fi
echo "rendered: $png ($size bytes), $svgs SVG plots in the DOM, no console errors"
