#!/usr/bin/env bash
# The deployable runtime, built and tested three ways; part of scripts/test.sh.
#  1. The runtime-only build (cmake -DAXO_RUNTIME_ONLY=ON): libmodels, libarm, axo-arm without --link sim,
#     the runtime tests; no Ceres, SUNDIALS or NLopt looked for or linked (checked).
#  2. cmake --install into a temporary prefix, then a small consumer built against it with
#     find_package(axo_runtime).
#  3. The same cross-compiled for armhf (the UDOO Neo's Cortex-A9), its tests run under qemu-arm,
#     and the armhf axo-arm driving the simulated ESCON board (x86, build/) through a pty.
# Needs scripts/setup.sh's packages; step 3 needs build/ (scripts/build.sh) for the board.
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
jobs=$(nproc)

echo "== runtime-only build (build-runtime/)"
cmake -S . -B build-runtime "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DAXO_RUNTIME_ONLY=ON \
  -DAXO_WERROR=ON >/dev/null
cmake --build build-runtime --parallel "$jobs" >/dev/null
if grep -q -E '^(Ceres_DIR|SUNDIALS_DIR|NLopt_DIR)' build-runtime/CMakeCache.txt; then
  echo "runtime-only: the build looked for Ceres, SUNDIALS or NLopt" >&2
  exit 1
fi
if ldd build-runtime/axo-arm | grep -q -E 'ceres|sundials|nlopt|glog'; then
  echo "runtime-only: axo-arm links a library of the offline toolchain" >&2
  exit 1
fi
ctest --test-dir build-runtime --output-on-failure --parallel "$jobs"

echo "== install and a consumer of find_package(axo_runtime)"
prefix=$(mktemp -d)
consumer=$(mktemp -d)
trap 'rm -rf "$prefix" "$consumer"' EXIT
cmake --install build-runtime --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$consumer" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$consumer" >/dev/null
out=$("$consumer/consumer" datasets/synthetic/truth.pack.json)
echo "consumer: $out"
[[ "$out" == sha256:*' $1'* ]] || { echo "consumer: unexpected output" >&2; exit 1; }
"$prefix/bin/axo-arm" --version

echo "== armhf cross build (build-armhf/), tests under qemu-arm"
cmake -S . -B build-armhf "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DAXO_RUNTIME_ONLY=ON \
  -DAXO_WERROR=ON -DCMAKE_TOOLCHAIN_FILE=cmake/armhf-toolchain.cmake >/dev/null
cmake --build build-armhf --parallel "$jobs" 2>&1 | grep -v -E "getaddrinfo|^\[" || true
file build-armhf/axo-arm | grep -q 'ARM, EABI5' || { echo "armhf: axo-arm is not an ARM binary" >&2; exit 1; }
ctest --test-dir build-armhf --output-on-failure --parallel "$jobs"

if [ -x build/apps/axo-simulate ]; then
  echo "== armhf axo-arm (qemu-arm) on the simulated board through a pty"
  # One run against a fresh board. Under qemu's emulation a stall of the emulator can outlast the
  # loop's 45 ms silence watchdog, which then stops the run (exit 2) as it must: what this check
  # tests is that the armhf binary speaks the board's protocol and ends on the disabling command,
  # so a run stopped for silence is tried once more, and said; the deadlines themselves are
  # measured natively by tests/apps/arm_e2e_test.cpp.
  armhf_run() {
    work=$(mktemp -d)
    ./build/apps/axo-simulate trajectory --out "$work/traj.csv" >/dev/null
    ./build/apps/axo-simulate board --pty --mass-scale 1.1 --initial 0.2 0.3 \
      --command-log "$work/commands.csv" >"$work/board.out" 2>"$work/board.err" &
    board=$!
    for _ in $(seq 50); do [ -s "$work/board.out" ] && break; sleep 0.1; done
    dev=$(head -1 "$work/board.out")
    status=0
    qemu-arm build-armhf/axo-arm --arm datasets/synthetic/truth.pack.json --link "escon:$dev" \
      --trajectory "$work/traj.csv" --log "$work/log" --quiet 2>"$work/arm.err" || status=$?
    kill "$board"; wait "$board" || true
    cat "$work/arm.err"
    tail -1 "$work/board.err"
    last=$(tail -1 "$work/commands.csv")
    silence=0
    grep -q "stopped: silence" "$work/arm.err" && silence=1
    rm -rf "$work"
    [[ "$last" == *',$0000000000,'* ]] || { echo "armhf axo-arm: last command does not disable the drivers: $last" >&2; exit 1; }
  }
  armhf_run
  if [ "$status" -eq 2 ] && [ "$silence" -eq 1 ]; then
    echo "armhf axo-arm stopped for silence under qemu (the emulator stalled past the watchdog); once more"
    armhf_run
  fi
  [ "$status" -eq 0 ] || { echo "armhf axo-arm exited $status" >&2; exit 1; }
fi
echo "runtime-only, install + consumer, armhf: passed"
