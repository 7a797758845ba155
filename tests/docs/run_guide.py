#!/usr/bin/env python3
"""Runs every command of one guide (docs that run).

Each ```sh block of the guide is run with bash (set -e, pipefail) in one temporary folder per guide,
in order, with build/, datasets/ and configs/ linked in, as a user would run them from the
repository. The HTML comment after each block says what must hold:
    <!-- check: exit N; contains "TEXT" -->     the block's exit code, and a line of its output
    <!-- check: skip: REASON -->                 only for commands the test command runs itself
    ...; figure "REGEX" = V ± T                  (any number of them, after the two above) the
                                                 number REGEX's group 1 reads from the output is
                                                 within T of V
A block without a check, a check without a block, or a skip of anything but `bash scripts/...`
commands fails the test.

Figures the prose quotes cannot drift: each "V ± T" of the prose (outside code and comments) must
be a figure checked after some block, and each checked figure must be quoted; a hedged figure
("about 20 s", "near 1.3", "≈ 0.2") is refused, because it cannot be checked: quote it as V ± T
with a figure check, or not at all.

usage: run_guide.py GUIDE.md SOURCE_DIR BUILD_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"```sh\n(.*?)```\n(<!-- check: (.*?) -->)?", re.S)
NUMBER = r"-?[0-9]+(?:\.[0-9]+)?"
FIGURE = re.compile(f'figure "(.*?)" = ({NUMBER}) ± ({NUMBER})')
QUOTED = re.compile(f"(?<![\\w.])({NUMBER}) ± ({NUMBER})")
HEDGED = re.compile(r"\b(?:about|near|nearly|roughly|around|approximately)\s+[0-9]|[≈~]\s?[0-9]")


def prose(text):
    """The guide without its code blocks, inline code and HTML comments."""
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return re.sub(r"`[^`]*`", "", text)


def quoted_figures(text, checks):
    """Problems with the figures the prose quotes: hedged ones, and quoted and checked ones that
    do not match each other."""
    problems = []
    words = prose(text)
    for m in HEDGED.finditer(words):
        line = words[:m.start()].count("\n") + 1
        problems.append(f"a hedged figure '{m.group(0)}' (prose line {line}): quote V ± T with a "
                        "figure check, or no figure")
    quoted = set(QUOTED.findall(words))
    checked = set()
    for check in checks:
        checked |= {(v, t) for _, v, t in FIGURE.findall(check)}
    for v, t in sorted(quoted - checked):
        problems.append(f"'{v} ± {t}' is quoted but no block checks it (figure \"...\" = {v} ± {t})")
    for v, t in sorted(checked - quoted):
        problems.append(f"the figure {v} ± {t} is checked but the prose does not quote it")
    return problems


def figure_problems(check, output):
    problems = []
    for regex, value, tol in FIGURE.findall(check):
        m = re.search(regex, output)
        if not m:
            problems.append(f'figure "{regex}": not in the output')
            continue
        got = float(m.group(1))
        ok = abs(got - float(value)) <= float(tol)
        print(f'  figure "{regex}": {got} (quoted {value} ± {tol}){"" if ok else ": OUT OF RANGE"}')
        if not ok:
            problems.append(f'figure "{regex}" reads {got}, the guide says {value} ± {tol}')
    return problems


def main():
    guide, source, build = sys.argv[1:4]
    text = open(guide, encoding="utf-8").read()
    blocks = BLOCK.findall(text)
    if not blocks:
        print(f"{guide}: no sh block")
        return 1
    failures = 0
    for problem in quoted_figures(text, [check for _, _, check in blocks]):
        print(f"{guide}: {problem}")
        failures += 1
    with tempfile.TemporaryDirectory(prefix="axo-guide-") as work:
        for name, target in (("build", build), ("datasets", os.path.join(source, "datasets")),
                             ("configs", os.path.join(source, "configs")),
                             ("scripts", os.path.join(source, "scripts"))):
            os.symlink(os.path.abspath(target), os.path.join(work, name))
        for k, (code, _, check) in enumerate(blocks, 1):
            where = f"{guide}, block {k}"
            if not check:
                print(f"{where}: no <!-- check: ... --> after the block")
                failures += 1
                continue
            if check.startswith("skip:"):
                commands = [l for l in code.splitlines() if l.strip() and not l.startswith("#")]
                if not all(re.match(r"bash scripts/[\w.]+\.sh\b", l) for l in commands):
                    print(f"{where}: only the test command's own scripts may be skipped")
                    failures += 1
                continue
            m = re.fullmatch(r'exit (\d+); contains "(.*?)"((?:; figure ".*?" = \S+ ± \S+)*)', check)
            if not m:
                print(f"{where}: cannot read the check '{check}'")
                failures += 1
                continue
            want_code, want_text = int(m.group(1)), m.group(2)
            run = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", code], cwd=work,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 timeout=600)
            ok = run.returncode == want_code and want_text in run.stdout
            print(f"{where}: exit {run.returncode} (want {want_code}), "
                  f"{'found' if want_text in run.stdout else 'MISSING'} \"{want_text}\"")
            figures = figure_problems(m.group(3), run.stdout)
            for problem in figures:
                print(f"{where}: {problem}")
            if not ok or figures:
                print("---- block ----\n" + code + "---- output ----\n" + run.stdout[-4000:])
                failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
