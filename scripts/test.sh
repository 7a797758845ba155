#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install dependencies, build, run CTest.
# Tests that need ../shared (the specification's golden vectors and the thesis logs) skip, saying
# why, when that folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
