#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install dependencies, build, run CTest, the
# runtime-only / install / armhf checks (scripts/runtime_only.sh), then a short run of every fuzz
# target.
# Tests that need ../shared (the specification's golden vectors and the thesis logs) skip, saying
# why, when that folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
# The installed package: find_package(axo) and pkg-config consumers, --version, man pages, bash
# completion, the Python module from the prefix.
bash scripts/install_check.sh
# The deployable runtime alone, installed, and cross-built for armhf with its tests under qemu-arm.
bash scripts/runtime_only.sh
# Every fuzz target briefly (20 s each), so a reader regression that crashes is caught;
# the long campaign is `scripts/fuzz.sh 600`.
AXO_FUZZ_SEED=1 bash scripts/fuzz.sh 20
