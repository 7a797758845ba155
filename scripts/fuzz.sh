#!/usr/bin/env bash
# Runs every fuzz target (fuzz/, libFuzzer + ASan + UBSan, clang) for SECONDS each (default 600)
# and prints executions, coverage and crashes per target. Exit status 1 when any target crashed.
#   scripts/fuzz.sh [SECONDS]        (AXO_FUZZ_TARGETS="pack myo_emg" to run some only)
# Seed corpora: the bundled datasets and, when present, ../shared/data/exo-arm-logs.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
fuzz_seed="${AXO_FUZZ_SEED:-0}"  # 0: libFuzzer picks one; the test command fixes it
bash scripts/setup.sh
build=build-fuzz
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DAXO_FUZZ=ON -DAXO_WERROR=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
fi
cmake --build "$build" > "$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 1; }

# Seeds: a few real files per format, cut to 4 KiB (inputs up to 8 KiB: small inputs keep the
# executions fast, and every code path of a reader is reached within a few hundred lines).
seed() {  # target, files...
  local dir="$build/corpus/$1"; shift
  mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && head -c 4096 "$f" > "$dir/$(basename "$f")"; done
}
d=datasets/synthetic
shared=../shared/data/exo-arm-logs
seed motor_log $(ls $d/elbow/motor*.log | head -3) $(ls $shared/*/motor* 2>/dev/null | head -3)
seed input_log $(ls $d/elbow/input*.log | head -3) $(ls $shared/*/input* 2>/dev/null | head -2)
seed controller_log $(ls $shared/controller/*.log 2>/dev/null | head -2)
seed myo_emg $(ls $d/wearer/*_emg*.csv | head -3)
seed myo_imu $(ls $d/wearer/*_imu*.csv | head -3)
seed kincom_export $(ls $d/wearer/*_kincom.txt | head -3)
seed session_manifest $d/wearer/session.json
seed pack $d/wearer/truth.pack.json $(ls reports/*/*.pack.json 2>/dev/null | head -3)
seed link_config configs/arm-link.json
seed emg_row $(ls $d/wearer/*_emg0.csv | head -1)
# axo-arm's inputs that no file in the repository holds: a few lines of each, written here.
mkdir -p "$build/corpus/escon_stream" "$build/corpus/trajectory" "$build/corpus/controller_log"
printf 'Scheduler running\r\n$\r\n,1,2496,300,509,512\r\n$\r\n,2,2496,400,520,600\r\n$1104601025$0000000000$10460025' \
  > "$build/corpus/escon_stream/blocks"
printf 'time_s,shoulder_rad,elbow_rad\n0,0.2,0.3\n0.5,0.25,0.5\n1,0.3,0.9\n1.5,0.3,1.0\n' \
  > "$build/corpus/trajectory/traj.csv"
printf '# axo-arm-log 2\n%s\n0.01,1,hold,none,1,0,0,1.5%s\n' \
  "$(printf 't_s,tick,mode,fault,enabled,stale_emg,human_torque_Nm,tick_us'; for j in shoulder elbow; do for f in theta_rad dtheta_rad_s current_meas_A angle_counts velocity_counts current_counts theta_ref_rad dtheta_ref_rad_s ddtheta_ref_rad_s2 integral_error_rad_s current_cmd_A pwm dir on; do printf ',%s.%s' $j $f; done; done)" \
  "$(for k in $(seq 28); do printf ',0'; done)" > "$build/corpus/controller_log/arm.log"

status=0
printf '%-18s %12s %10s %8s %8s\n' target executions exec/s coverage crashes
targets="${AXO_FUZZ_TARGETS:-motor_log input_log controller_log myo_emg myo_imu kincom_export session_manifest pack escon_stream link_config trajectory emg_row}"
for t in $targets; do
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  log="$build/fuzz_$t.log"
  # fast-cpp-csv-parser allocates a 48 MiB buffer per file, which AddressSanitizer poisons on
  # every allocation (about 40 executions/s): the CSV targets fuzz with heap poisoning off
  # (stack, globals, UBSan and leaks still checked, about 5000/s), then replay their whole corpus
  # once with full poisoning, so every input found is also checked for heap errors.
  csv=1
  case "$t" in session_manifest | pack | escon_stream | link_config | trajectory | emg_row) csv=0 ;; esac
  set +e
  (cd "$build/findings/$t" &&
    ASAN_OPTIONS="poison_heap=$((1 - csv))" "../../fuzz/fuzz_$t" -max_total_time="$seconds" \
      -max_len=8192 -timeout=10 -rss_limit_mb=2048 -seed="$fuzz_seed" -print_final_stats=1 \
      "../../corpus/$t") \
    > "$log" 2>&1
  rc=$?
  if [ "$rc" -eq 0 ] && [ "$csv" -eq 1 ]; then
    (cd "$build/findings/$t" && "../../fuzz/fuzz_$t" -runs=0 -max_len=8192 -timeout=10 \
      "../../corpus/$t") > "$log.replay" 2>&1
    rc=$?
    [ "$rc" -ne 0 ] && cat "$log.replay" >> "$log"
  fi
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  crashes=$(ls "$build/findings/$t" | grep -c -E '^(crash|leak|timeout|oom)-' || true)
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    crashes=$((crashes > 0 ? crashes : 1))
    echo "--- $t: exit $rc; see $log" >&2
    grep -m5 -E 'ERROR|SUMMARY|terminate|uncaught' "$log" >&2 || true
  fi
  printf '%-18s %12s %10s %8s %8s\n' "$t" "$execs" "$rate" "$cov" "$crashes"
done
exit $status
