#!/usr/bin/env bash
# Fails when a binary's RUNPATH or RPATH has an empty entry (the loader reads it as the working
# directory) or a relative one: a library planted where a command runs would be loaded.
# Usage: check_runpath.sh READELF BINARY...
set -euo pipefail
readelf=$1
shift
status=0
for bin in "$@"; do
  paths=$("$readelf" -d "$bin" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
  [ -z "$paths" ] && continue
  IFS=: read -r -a entries <<< "$paths:"  # read drops one trailing empty field: the added ":" keeps a real one
  for ((k = 0; k < ${#entries[@]}; ++k)); do
    e=${entries[$k]}
    if [ -z "$e" ] || [[ "$e" != /* && "$e" != '$ORIGIN'* ]]; then
      echo "$bin: RUNPATH '$paths' has the entry '$e' (empty or relative: the working directory)" >&2
      status=1
    fi
  done
done
[ "$status" -eq 0 ] && echo "no command's RUNPATH reaches the working directory ($# checked)"
exit "$status"
