#!/usr/bin/env bash
# Fails when a binary's RUNPATH or RPATH has an empty entry (the loader reads it as the working
# directory) or a relative one: a library planted where a command runs would be loaded.
# Usage: check_runpath.sh READELF PATH...   (a PATH that is a folder: every ELF file under it)
set -euo pipefail
readelf=$1
shift
files=()
for p in "$@"; do
  if [ -d "$p" ]; then
    while IFS= read -r -d '' f; do
      [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = '177ELF' ] && files+=("$f")
    done < <(find "$p" -type f \( -perm -u+x -o -name '*.so*' \) -print0)
  else
    files+=("$p")
  fi
done
[ ${#files[@]} -gt 0 ] || { echo "no ELF file under $*" >&2; exit 1; }
status=0
for bin in "${files[@]}"; do
  paths=$("$readelf" -d "$bin" 2>/dev/null | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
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
[ "$status" -eq 0 ] && echo "no RUNPATH reaches the working directory (${#files[@]} ELF files checked)"
exit "$status"
