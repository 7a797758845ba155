#!/usr/bin/env bash
# No function outside the tests is longer than the limit of .clang-tidy
# (readability-function-size: 80 statements; docs/design/architecture.md#function-size): clang-tidy
# over every translation unit of the compile database of BUILD_DIR under apps/, bench/, libarm/,
# libident/, libmodels/ and python/. A function that exceeds it fails the check; a few carry a
# NOLINT(readability-function-size) that names them, listed with their size in the architecture
# page. Part of the test suite (tests/CMakeLists.txt).
# Usage: check_function_size.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
build=$2
tidy=$(command -v run-clang-tidy || command -v run-clang-tidy-14 || true)
if [[ -z "$tidy" ]]; then
  echo "check_function_size: run-clang-tidy not found (Debian: clang-tidy); scripts/setup.sh installs it" >&2
  exit 1
fi
out=$(mktemp)
trap 'rm -f "$out"' EXIT
status=0
# GCC's own warning flags in the database are unknown to clang: not a finding.
"$tidy" -p "$build" -j "$(nproc)" -quiet -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-ignored-optimization-argument \
  "^$src/(apps|bench|libarm|libident|libmodels|python)/" > "$out" 2>&1 || status=$?
sed 's/\x1b\[[0-9;]*m//g' "$out" | grep -E "error:|note: [0-9]+ statements" | sort -u >&2 || true
if [[ $status -ne 0 ]]; then
  echo "check_function_size: clang-tidy found functions over the limit (or could not read a file)" >&2
  exit 1
fi
echo "check_function_size: every function within the limit of .clang-tidy"
