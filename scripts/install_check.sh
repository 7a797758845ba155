#!/usr/bin/env bash
# The installed package, from the main build (scripts/build.sh): `cmake --install` into
# a temporary prefix, then
#   1. a consumer built against find_package(axo) and one against pkg-config (axo.pc), both run;
#   2. `axo-fit-motor --version` and `man axo-fit-motor` from the prefix;
#   3. the bash completion of axo-fit-motor completes its subcommands and options;
#   4. `import axo` from the prefix's Python path;
#   5. no installed executable or library has an empty or relative RUNPATH (check_runpath.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
prefix=$(mktemp -d)
consumer=$(mktemp -d)
trap 'rm -rf "$prefix" "$consumer"' EXIT
d=datasets/synthetic
echo "== cmake --install into $prefix"
cmake --install build --prefix "$prefix" >/dev/null

echo "== a consumer of find_package(axo)"
cmake -S tests/package_consumer -B "$consumer/cmake" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$consumer/cmake" >/dev/null
out=$("$consumer/cmake/package_consumer" $d/elbow/motor1_rs_60_0.1.log $d/truth.pack.json)
echo "consumer: $out"
[[ "$out" == *" samples; elbow friction at 100 rad/s "* ]] || { echo "consumer: unexpected output" >&2; exit 1; }

echo "== a consumer of pkg-config axo"
pc=$(find "$prefix" -name axo.pc)
flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs axo)
g++ -std=c++20 tests/package_consumer/package_consumer.cpp -o "$consumer/pc_consumer" $flags
out_pc=$("$consumer/pc_consumer" $d/elbow/motor1_rs_60_0.1.log $d/truth.pack.json)
[[ "$out_pc" == "$out" ]] || { echo "pkg-config consumer: '$out_pc' differs from '$out'" >&2; exit 1; }

echo "== --version and the man page from the prefix"
version=$("$prefix/bin/axo-fit-motor" --version)
echo "$version"
[[ "$version" == "axo-fit-motor $(sed -n 's/^project(axo-ident VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt) (git "* ]] ||
  { echo "--version: unexpected '$version'" >&2; exit 1; }
page=$(MANPATH="$prefix/share/man" MANWIDTH=100 man axo-fit-motor 2>/dev/null | col -b)
grep -q "fit friction and motor constants" <<<"$page" || { echo "man axo-fit-motor: no page" >&2; exit 1; }
grep -q -- "--version" <<<"$page" || { echo "man axo-fit-motor: no options" >&2; exit 1; }

echo "== bash completion"
completion="$prefix/share/bash-completion/completions/axo-fit-motor"
words=$(bash -c 'source /usr/share/bash-completion/bash_completion; source "$1";
  COMP_WORDS=(axo-fit-motor jo); COMP_CWORD=1; COMP_LINE="axo-fit-motor jo"; COMP_POINT=${#COMP_LINE};
  _axo_fit_motor; echo "${COMPREPLY[*]}";
  COMP_WORDS=(axo-fit-motor joint --joi); COMP_CWORD=2; COMP_LINE="axo-fit-motor joint --joi"; COMP_POINT=${#COMP_LINE};
  _axo_fit_motor; echo "${COMPREPLY[*]}"' _ "$completion")
echo "completes: $(tr '\n' '|' <<<"$words")"
[[ "$words" == "joint"$'\n'"--joint" ]] || { echo "completion: unexpected '$words'" >&2; exit 1; }

echo "== import axo from the prefix"
pydir=$(dirname "$(find "$prefix" -name __init__.py -path '*axo*' | head -1)")
PYTHONPATH=$(dirname "$pydir") /usr/bin/python3 -c "import axo; print('axo', axo.__version__, axo.git_revision)"

echo "== no RUNPATH of the installed tree reaches the working directory"
bash scripts/check_runpath.sh readelf "$prefix"
echo "install checks: passed"
