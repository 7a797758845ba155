#!/usr/bin/env bash
# Configures and builds axo-ident (Release, warnings as errors) into build/: everything, or only
# the targets named (`bash scripts/build.sh main-job`: what scripts/run.sh needs).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DAXO_WERROR=ON >/dev/null
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build --parallel "$(nproc)" "${targets[@]}"
