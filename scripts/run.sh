#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install dependencies, build, and run the toolchain on
# the bundled dataset (datasets/synthetic).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
echo "== Bundled dataset: every log through the strict readers"
./build/apps/axo-inspect datasets/synthetic/truth.pack.json datasets/synthetic/*/*.log
echo "== Regenerating the dataset from its ground truth (must match the committed files)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
./build/apps/axo-simulate dataset --out "$tmp/synthetic" 2>/dev/null
if diff -r -q -x truth.pack.json datasets/synthetic "$tmp/synthetic"; then
  echo "regenerated dataset matches datasets/synthetic"
else
  echo "regenerated dataset differs from datasets/synthetic" >&2
  exit 1
fi
