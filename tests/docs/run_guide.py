#!/usr/bin/env python3
"""Runs every command of one guide (docs that run).

Each ```sh block of the guide is run with bash (set -e, pipefail) in one temporary folder per guide,
in order, with build/, datasets/ and configs/ linked in, as a user would run them from the
repository. The HTML comment after each block says what must hold:
    <!-- check: exit N; contains "TEXT" -->     the block's exit code, and a line of its output
    <!-- check: skip: REASON -->                 only for commands the test command runs itself
A block without a check, a check without a block, or a skip of anything but `bash scripts/...`
commands fails the test.

usage: run_guide.py GUIDE.md SOURCE_DIR BUILD_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"```sh\n(.*?)```\n(<!-- check: (.*?) -->)?", re.S)


def main():
    guide, source, build = sys.argv[1:4]
    text = open(guide, encoding="utf-8").read()
    blocks = BLOCK.findall(text)
    if not blocks:
        print(f"{guide}: no sh block")
        return 1
    failures = 0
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
            m = re.fullmatch(r'exit (\d+); contains "(.*)"', check)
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
            if not ok:
                print("---- block ----\n" + code + "---- output ----\n" + run.stdout[-4000:])
                failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
