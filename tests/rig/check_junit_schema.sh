#!/usr/bin/env bash
# The campaign's JUnit file against the vendored schema (data/junit.xsd): the example suite
# (failed, passed, not judged, no verdict, hostile names) must validate, and a broken copy must
# not (so the check cannot pass by accepting anything). Fails, never skips, without xmllint.
#   check_junit_schema.sh WRITE_EXAMPLE_REPORT JUNIT_XSD ARTIFACT_DIR
set -euo pipefail
writer=$1 xsd=$2 out=$3
if ! command -v xmllint >/dev/null; then
  echo "FAIL: xmllint not found (apt-get install libxml2-utils; scripts/install-deps.sh)" >&2
  exit 1
fi
mkdir -p "$out"
junit=$out/junit.xml
"$writer" "$out/junit-run-report.html" "$junit"
xmllint --noout --schema "$xsd" "$junit"

# A missing required attribute and an element the format does not have: both must be refused.
broken=$out/junit-broken.xml
sed -e '0,/<testsuite name="[^"]*" tests="[0-9]*"/s// <testsuite name="x"/' \
    -e '0,/<system-out>/s//<bogus\/><system-out>/' "$junit" >"$broken"
if xmllint --noout --schema "$xsd" "$broken" 2>"$out/junit-broken.log"; then
  echo "FAIL: the schema accepted a broken JUnit file ($broken)" >&2
  exit 1
fi
grep -q "tests" "$out/junit-broken.log" || { echo "FAIL: missing 'tests' not reported" >&2; exit 1; }
grep -q "bogus" "$out/junit-broken.log" || { echo "FAIL: <bogus> not reported" >&2; exit 1; }
echo "junit.xml validates against $(basename "$xsd"); the broken copy does not"
