#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install dependencies, build, and run the toolchain on
# the bundled dataset (datasets/synthetic).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh main-job   # the commands and the Python module (scripts/test.sh builds the rest)
bash scripts/python_path.sh   # `python3 -c "import axo"` works from here on
echo "== Bundled dataset: every log through the strict readers"
./build/apps/axo-inspect datasets/synthetic/truth.pack.json datasets/synthetic/*/*.log
out=reports/bundled
mkdir -p "$out"
d=datasets/synthetic
echo "== axo-fit-motor joint: elbow (bench logs; truth in $d/truth.pack.json)"
./build/apps/axo-fit-motor joint --joint elbow \
  --fit $d/elbow/motor1_rs_60_0.1.log $d/elbow/motor1_rs_60_0.2.log $d/elbow/motor1_rs_60_0.3.log \
        $d/elbow/motor1_sw_60_0.2.log $d/elbow/motor1_sw_60_0.3.log \
  --validate $d/elbow/motor1_rs_60_0.15.log $d/elbow/motor1_sw_60_0.25.log \
  --out "$out/elbow.pack.json"
echo "== axo-fit-motor joint: shoulder"
./build/apps/axo-fit-motor joint --joint shoulder \
  --fit $d/shoulder/motor1_rs_60_0.1.log $d/shoulder/motor1_rs_60_0.3.log $d/shoulder/motor1_rs_60_0.5.log \
        $d/shoulder/motor1_sw_60_0.3.log $d/shoulder/motor1_sw_60_0.5.log \
  --validate $d/shoulder/motor1_rs_60_0.2.log $d/shoulder/motor1_sw_60_0.4.log \
  --out "$out/shoulder.pack.json"
echo "== axo-fit-motor arm: full-arm refit on the two-joint logs (motor2 = shoulder, motor1 = elbow)"
./build/apps/axo-fit-motor arm --shoulder "$out/shoulder.pack.json" --elbow "$out/elbow.pack.json" \
  --fit $d/both/motor2_both_square.log:$d/both/motor1_both_square.log \
        $d/both/motor2_both_sine.log:$d/both/motor1_both_sine.log \
  --validate $d/both/motor2_both_square_2.log:$d/both/motor1_both_square_2.log \
             $d/both/motor2_both_sine_2.log:$d/both/motor1_both_sine_2.log \
  --out "$out/arm.pack.json"
echo "packs written to $out/ (elbow, shoulder, arm)"
echo "== axo-fit-muscle: 2-muscle calibration of the bundled wearer (default cmaes-lm: CMA-ES, then LM polish)"
rm -f "$out/wearer-2muscle.pack.json.checkpoint.json"  # a fresh calibration every run
# The 2-muscle model cannot make this wearer's flexion torque (the wearer was simulated with four
# muscles), and several parameters end on a bound: the pack is poor, and is written, marked poor
# (the arm refuses it), only because it is asked for here, to be scored below.
./build/apps/axo-fit-muscle --session $d/wearer/session.json --model 2-muscle --seed 1 \
  --accept-poor --out "$out/wearer-2muscle.pack.json"
echo "== axo-validate: the packs on held-out data (elbow logs, two-joint logs, the wearer's validation exercises)"
# Exit code 3 means the run went through and a verdict fails: the report says which (the 2-muscle
# pack fails one of the wearer's held-out exercises). Anything else is an error.
verdict=0
./build/apps/axo-validate --pack "$out/elbow.pack.json" "$out/arm.pack.json" \
  "$out/wearer-2muscle.pack.json" $d/wearer/truth.pack.json \
  --motor-log $d/elbow/motor1_rs_60_0.15.log $d/elbow/motor1_sw_60_0.25.log \
  --arm-log $d/both/motor2_both_square_2.log:$d/both/motor1_both_square_2.log \
            $d/both/motor2_both_sine_2.log:$d/both/motor1_both_sine_2.log \
  --session $d/wearer/session.json \
  --out "$out/report" || verdict=$?
if [ "$verdict" -eq 3 ]; then
  echo "(a verdict fails: the FAIL lines above and the report say which; the job itself succeeded)"
elif [ "$verdict" -ne 0 ]; then
  exit "$verdict"
fi
echo "== Regenerating the dataset from its ground truth (must match the committed files)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
./build/apps/axo-simulate dataset --out "$tmp/synthetic" 2>/dev/null
# The truth packs record when and by what command they were made: compared without that.
same_pack() {
  python3 -c 'import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for p in (a, b):
    for k in ("created", "checksum"): p.pop(k, None)
    p["tool"].pop("command", None)
sys.exit(a != b)' "$1" "$2"
}
if diff -r -q -x truth.pack.json datasets/synthetic "$tmp/synthetic" &&
   same_pack datasets/synthetic/truth.pack.json "$tmp/synthetic/truth.pack.json" &&
   same_pack datasets/synthetic/wearer/truth.pack.json "$tmp/synthetic/wearer/truth.pack.json"; then
  echo "regenerated dataset matches datasets/synthetic"
else
  echo "regenerated dataset differs from datasets/synthetic" >&2
  exit 1
fi
echo
echo "Open the report: $(pwd)/$out/report/report.html"
