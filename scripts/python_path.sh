#!/usr/bin/env bash
# Makes `import axo` work for this checkout's build (build/python) in Debian's python3 and in the
# python3 first on PATH when it is another interpreter of the same version (a pyenv or a venv): a
# one-line axo-ident.pth in each one's site-packages, as an editable install would. Run by
# scripts/run.sh after the build; `cmake --install` is the route for an installed copy.
set -euo pipefail
cd "$(dirname "$0")/.."
build_python="$(pwd)/build/python"
[ -d "$build_python/axo" ] || { echo "python_path: $build_python/axo not built" >&2; exit 1; }
want=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
declare -A done_dirs=()
for py in /usr/bin/python3 "$(command -v python3)"; do
  [ -x "$py" ] || continue
  [ "$("$py" -c 'import sys; print("%d.%d" % sys.version_info[:2])')" = "$want" ] || continue
  dir=$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  [ -n "${done_dirs[$dir]:-}" ] && continue
  done_dirs[$dir]=1
  mkdir -p "$dir"
  echo "$build_python" >"$dir/axo-ident.pth"
  echo "python_path: $py imports axo from $build_python ($dir/axo-ident.pth)"
done
