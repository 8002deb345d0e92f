#!/usr/bin/env bash
# Seed 001's identification experiment, as the paper ran it, on the rig (docs/identification.md):
#   1. the cart in closed loop with its firmware, a PRBS on its duty, traced at 100 Hz for 30 s
#      (config/scenarios/cart_pendulum/identification_prbs.toml);
#   2. the tip position y = x + L sin(theta) (the paper's output) added to the trace;
#   3. hil-model identify with the paper's choices: 1000 samples to estimate, the next 500 to
#      validate, means removed; ARX221, ARMAX2211, ARMAX3311 (the paper's) and the ARX orders
#      1..4 that AIC picks; from the duty (the paper's input, the servo's command) and from the
#      cart position x (the pendulum Gp alone) to y;
#   4. the models against the emulator's true discrete linearisation (scripts/seed001_compare.py):
#      DIR/duty-comparison.md and DIR/x_m-comparison.md, .json, -bode.svg.
# With --trace FILE the run is skipped: FILE is a recording (from a real Bytronics rig too) with
# the columns time_s, cart_position_reference_duty, x_m, theta_rad.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${HIL_BIN:-$here/build/bin}
out=seed001-identification
trace=""
length_m=0.258984  # L = 0.0264 g: the manufacturer's Gp(s) = 1/(1 - 0.0264 s^2)
usage() {
  cat <<USAGE
usage: $0 [--out DIR] [--trace FILE] [--length-m L]
  --out DIR      results here (default: $out; made if missing, never emptied)
  --trace FILE   identify this recording instead of running the rig
  --length-m L   the pendulum's length for y = x + L sin(theta) (default: $length_m)
  HIL_BIN        where hil-rig and hil-model are (default: $bin)
USAGE
}
while (($#)); do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --trace) trace=${2:?--trace needs a file}; shift 2 ;;
    --length-m) length_m=${2:?--length-m needs a length}; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "$0: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
if ! awk -v l="$length_m" 'BEGIN { exit !(l + 0 == l && l > 0 && l < 10) }'; then
  echo "$0: --length-m $length_m: out of range; allowed (0, 10) m" >&2
  exit 2
fi
mkdir -p "$out"
if [[ -z $trace ]]; then
  trace=$out/trace.csv
  "$bin/hil-rig" --scenario "$here/config/scenarios/cart_pendulum/identification_prbs.toml" \
    --trace-csv "$trace" --report-json "$out/run.json" --quiet
fi
# From the excitation's start (t >= 0.5 s): time, input, output; columns found by name.
awk -F, -v l="$length_m" '
  NR == 1 {
    for (i = 1; i <= NF; i++) col[$i] = i
    if (!("time_s" in col) || !("cart_position_reference_duty" in col) || !("x_m" in col) ||
        !("theta_rad" in col)) {
      print "the trace needs time_s, cart_position_reference_duty, x_m, theta_rad" > "/dev/stderr"
      exit 2
    }
    print "time_s,duty,x_m,y_tip_m"
    next
  }
  $col["time_s"] >= 0.5 {
    printf "%s,%s,%s,%.12g\n", $col["time_s"], $col["cart_position_reference_duty"],
           $col["x_m"], $col["x_m"] + l * sin($col["theta_rad"])
  }' "$trace" >"$out/seed001.csv"
identify() {
  local input=$1
  shift
  "$bin/hil-model" identify --data "$out/seed001.csv" --input "$input" --output y_tip_m \
    --time time_s --ts 0.01 --estimation 1000 --validation 500 --remove-mean "$@"
}
# The paper's input, the servo's command (the duty), and the pendulum's alone, the cart position.
for input in duty x_m; do
  identify $input --na 2 --nb 2 --nk 1 --json >"$out/$input-arx221.json"
  identify $input --model armax --na 2 --nb 2 --nc 1 --nk 1 --json >"$out/$input-armax2211.json"
  identify $input --model armax --na 3 --nb 3 --nc 1 --nk 1 --json >"$out/$input-armax3311.json"
  identify $input --na 1:4 --nb 1:4 --nk 1 | tee "$out/$input-arx-sweep.txt"
  identify $input --na 1:4 --nb 1:4 --nk 1 --json >"$out/$input-arx-sweep.json"
  best=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["best_by_aic"])' \
    "$out/$input-arx-sweep.json")
  identify $input --na "${best:3:1}" --nb "${best:4:1}" --nk 1 --json >"$out/$input-best-aic.json"
done
# The true models, ZOH at 10 ms: the pendulum Gp(s) = 1/(1 - 0.0264 s^2) from x, and the servo
# loop G(s) = 1/(0.00027 s^2 + 0.023 s + 1) times Gp, 0.25 m per duty, from the duty (the
# emulator's linearisation is exactly this: TransferFunctionBytronics.ModelLinearisationIs...).
"$bin/hil-model" c2d --num 1 --den "-0.0264,0,1" --ts 0.01 --json >"$out/x_m-true.json"
"$bin/hil-model" c2d --num 0.25 --den "-7.128e-06,-0.0006072,-0.02613,0.023,1" --ts 0.01 --json \
  >"$out/duty-true.json"
compare() {
  local input=$1 title=$2
  /usr/bin/python3 "$here/scripts/seed001_compare.py" "$out" "$input-comparison" "$title" \
    "$out/$input-true.json" "$out/$input-arx221.json" "$out/$input-armax2211.json" \
    "$out/$input-armax3311.json" "$out/$input-best-aic.json"
}
compare duty "seed 001: duty to tip position, identified vs true (100 Hz)"
compare x_m "seed 001: cart position to tip position (Gp), identified vs true (100 Hz)"
