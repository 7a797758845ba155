#!/usr/bin/env bash
# The repository speaks of the code, not of how it was made: no tracked file (code, docs, tests,
# scripts, configs) names a work session, a stop or an issue number. History lives in `git log`,
# measured results in docs/results. Part of the test suite (tests/CMakeLists.txt).
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
pattern='(session|issue|stop) [0-9]'
if ! git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "check_history_words: $(pwd) is not a git checkout; nothing to check" >&2
  exit 0
fi
hits=$(git grep -I -n -i -E "$pattern" -- . || true)
if [[ -n "$hits" ]]; then
  echo "Tracked files name a session, a stop or an issue number (say what the code does and why;" >&2
  echo "history belongs in git log):" >&2
  echo "$hits" >&2
  exit 1
fi
echo "check_history_words: no session, stop or issue numbers in $(git ls-files | wc -l) tracked files"
