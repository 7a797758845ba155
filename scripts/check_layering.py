#!/usr/bin/env python3
"""Floors only point down: every #include of a project header ("axo/..." or a library's private
"folder/x.hpp") names a folder on a
lower floor than the including file's folder, or that folder itself. The floors are the table
under "## Floors" in docs/design/architecture.md, read here, so the document and the check
cannot disagree.

A table folder is an include prefix (`axo/ident/io`) or a repository folder (`bench`). A file
belongs to the longest table folder that holds it: lib/include/axo/... by its include path,
lib/src/<sub>/ to the library's folder named <sub> (libident/src/io -> axo/ident/io), a library's
src/ itself to the library's root folder (libarm/src -> axo/arm), anything else by its path.

Usage: check_layering.py SOURCE_DIR. Exit 0 when every include points down; 1, listing each
offending include with its file and line, when one does not; 2 when the table cannot be read."""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
ROW = re.compile(r"^\|\s*(\d+)\s*\|([^|]+)\|")
CODE_SPAN = re.compile(r"`([^`]+)`")
SKIP = ("build", ".git")


def read_floors(doc):
    text = doc.read_text(encoding="utf-8")
    parts = text.split("\n## Floors", 1)
    if len(parts) != 2:
        print(f"{doc}: no '## Floors' section", file=sys.stderr)
        sys.exit(2)
    floors = {}
    for line in parts[1].splitlines()[1:]:
        if line.startswith("## "):
            break
        m = ROW.match(line)
        if m:
            for folder in CODE_SPAN.findall(m.group(2)):
                floors[folder.rstrip("/")] = int(m.group(1))
    if not floors:
        print(f"{doc}: the '## Floors' table has no rows", file=sys.stderr)
        sys.exit(2)
    return floors


def longest_prefix(path, floors):
    best = None
    for folder in floors:
        if (path == folder or path.startswith(folder + "/")) and (best is None or len(folder) > len(best)):
            best = folder
    return best


def file_folder(root, rel, floors):
    if "/include/axo/" in rel:
        return longest_prefix("axo/" + rel.split("/include/axo/", 1)[1], floors)
    m = re.match(r"^(.*?)/src/(.*)$", rel)
    if m and (root / m.group(1) / "include" / "axo").is_dir():
        lib, rest = m.group(1), m.group(2)
        own = [f for f in floors if f.startswith("axo/") and (root / lib / "include" / f).is_dir()]
        sub = rest.split("/")[0] if "/" in rest else None
        if sub is not None:
            named = [f for f in own if f.split("/")[-1] == sub]
            return max(named, key=len) if named else None
        return min(own, key=len) if own else None
    return longest_prefix(rel, floors)


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    floors = read_floors(root / "docs" / "design" / "architecture.md")
    problems, checked, files = [], 0, 0
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root).as_posix()
        if rel.split("/")[0].startswith(SKIP) or not path.is_file():
            continue
        if not rel.endswith((".cpp", ".hpp", ".cpp.in", ".hpp.in")):
            continue
        own = file_folder(root, rel, floors)
        if own is None:
            problems.append(f"{rel}: in no folder of the floors table")
            continue
        files += 1
        for line_no, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            included = m.group(1)
            lib = re.match(r"^(.*?)/src/", rel)
            if included.startswith("axo/"):
                target = longest_prefix(included, floors)
            elif lib and (root / lib.group(1) / "src" / included).is_file():
                # A library's private header (libident/src/optim/x.hpp as "optim/x.hpp").
                target = file_folder(root, f"{lib.group(1)}/src/{included}", floors)
            else:
                continue  # a header beside the file, generated, or of a test's support folder
            if target is None:
                problems.append(f"{rel}:{line_no}: {m.group(1)}: in no folder of the floors table")
                continue
            checked += 1
            if target != own and floors[target] >= floors[own]:
                problems.append(f"{rel}:{line_no}: {own} (floor {floors[own]}) includes {m.group(1)} "
                                f"of {target} (floor {floors[target]})")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"check_layering: {len(problems)} problem(s) against docs/design/architecture.md#floors",
              file=sys.stderr)
        return 1
    print(f"check_layering: {checked} includes in {files} files, every one points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
