#!/usr/bin/env bash
# Installs everything axo-ident needs on Debian 12, from Debian's own packages.
# Idempotent: packages already present are skipped by apt-get. Quiet unless it fails.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libceres-dev libnlopt-cxx-dev libnlopt-dev libeigen3-dev
  libsundials-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpagmo-dev
  libsodium-dev libfccp-dev libvalijson-dev
  libtbb-dev                        # oneTBB: the calibration's persistent worker pool
  libopenmpi-dev openmpi-bin        # axo-fit-muscle's multistart across processes (mpirun); optional
  clang-format clang-tidy             # formatting and the function-size check (scripts/check_function_size.sh)
  clang libclang-rt-14-dev          # the fuzz targets (scripts/fuzz.sh): libFuzzer, ASan, UBSan
  gnuplot-nox                       # axo-validate's plots (SVG)
  mkdocs doxygen python3            # the documentation site and its tests (docs/)
  python3-dev pybind11-dev python3-pybind11 python3-numpy   # the axo Python module (python/)
  python3-pytest python3-matplotlib # its tests and examples/
  help2man bash-completion man-db bsdextrautils   # man pages from --help (and man, col to check them); completion
  chromium fonts-dejavu-core        # the report test opens report.html headless
  crossbuild-essential-armhf qemu-user file   # the runtime for the arm's board (scripts/runtime_only.sh)
  libsodium-dev:armhf libgtest-dev:armhf
)

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi

# The armhf packages need Debian's armhf architecture beside the machine's own (multiarch); the
# apt-get update below then fetches its package lists.
if ! dpkg --print-foreign-architectures | grep -qx armhf; then
  $SUDO dpkg --add-architecture armhf
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp)
if ! { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  echo "setup: apt-get failed; its output follows" >&2
  cat "$log" >&2
  rm -f "$log"
  exit 1
fi
rm -f "$log"
echo "setup: done"
