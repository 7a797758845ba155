#!/usr/bin/env python3
"""Checks that the documentation cannot point nowhere.

  check_docs.py links SOURCE_DIR             every link of docs/*.md and the READMEs: the page
                                             exists, and so does the heading its #anchor names
  check_docs.py help SOURCE_DIR BUILD_DIR    every command's --help (and each subcommand's), and
                                             every string literal of the sources: each *.md file
                                             named exists in the repository, with its #anchor
  check_docs.py site SITE_DIR                the built site: every page of the navigation, the C++
                                             API, nothing fetched from the network, nothing but
                                             documentation
  check_docs.py browser SITE_DIR             the site in headless Chromium, opened from disk as
                                             users open it: a search returns results, the API is
                                             in the navigation and links back (exit 77: no
                                             chromium)
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unicodedata

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
API_PAGE = re.compile(r"(\.\./)*api/[\w.-]+\.html$")
REF = re.compile(r"((?:docs/)?[\w./-]*\w\.md)(#[\w-]+)?")


def slug(heading):
    """Python-Markdown's toc slug, as MkDocs makes the anchors."""
    value = unicodedata.normalize("NFKD", heading).encode("ascii", "ignore").decode("ascii")
    value = re.sub(r"[^\w\s-]", "", value).strip().lower()
    return re.sub(r"[-\s]+", "-", value)


def anchors(path):
    out, fence = set(), False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fence = not fence
        elif not fence and re.match(r"#{1,6} ", line):
            out.add(slug(line.lstrip("#").strip()))
    return out


def check_ref(source, base, target, anchor, where, problems):
    path = os.path.normpath(os.path.join(base, target))
    if not os.path.isfile(path):
        problems.append(f"{where}: {target} does not exist ({os.path.relpath(path, source)})")
    elif anchor and anchor[1:] not in anchors(path):
        problems.append(f"{where}: {target} has no heading for {anchor}")


README_LINES = 150  # the README orients; results and recipes live in docs/


def links(source):
    problems = []
    with open(os.path.join(source, "README.md"), encoding="utf-8") as f:
        n = sum(1 for _ in f)
    if n > README_LINES:
        problems.append(f"README.md: {n} lines, over {README_LINES}: move detail into docs/")
    # Doxygen's main page (docs/doxygen) links from the site's api/ folder: the site check reads it.
    pages = sorted(p for p in glob.glob(os.path.join(source, "docs", "**", "*.md"), recursive=True)
                   if f"{os.sep}doxygen{os.sep}" not in p)
    for page in pages + [os.path.join(source, "README.md"), os.path.join(source, "configs", "README.md")]:
        fence = False
        for n, line in enumerate(open(page, encoding="utf-8"), 1):
            if line.startswith("```"):
                fence = not fence
            if fence:
                continue
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    problems.append(f"{page}:{n}: a link off the site: {target}")
                    continue
                file, _, anchor = target.partition("#")
                if API_PAGE.match(file):
                    continue  # the built API: MkDocs' strict build checks these (docs_site)
                where = f"{os.path.relpath(page, source)}:{n}"
                if not file:
                    if anchor not in anchors(page):
                        problems.append(f"{where}: no heading for #{anchor}")
                    continue
                check_ref(source, os.path.dirname(page), file, "#" + anchor if anchor else "",
                          where, problems)
    return problems


def helps(build):
    tools = sorted(glob.glob(os.path.join(build, "apps", "axo-*"))) + [
        os.path.join(build, "bench", "axo-bench")]
    texts = {}
    for tool in tools:
        if not os.access(tool, os.X_OK) or os.path.isdir(tool):
            continue
        out = subprocess.run([tool, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True).stdout
        texts[os.path.basename(tool)] = out
        subs = re.search(r"\nSubcommands:\n(.*?)(\n\n|\Z)", out, re.S)
        if subs:
            for name in re.findall(r"^  (\S+)", subs.group(1), re.M):
                texts[f"{os.path.basename(tool)} {name}"] = subprocess.run(
                    [tool, name, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                    text=True).stdout
    return texts


def help_refs(source, build):
    problems = []
    texts = helps(build)
    if len(texts) < 9:
        problems.append(f"only {len(texts)} help texts found under {build}")
    for name, text in texts.items():
        for target, anchor in REF.findall(text):
            check_ref(source, source, target, anchor, f"{name} --help", problems)
    # Every string literal of the sources (error messages, notes written into packs and reports).
    for path in sorted(glob.glob(os.path.join(source, "apps", "*.cpp")) +
                       glob.glob(os.path.join(source, "bench", "*.cpp")) +
                       glob.glob(os.path.join(source, "lib*", "src", "**", "*.cpp"), recursive=True) +
                       glob.glob(os.path.join(source, "lib*", "src", "**", "*.in"), recursive=True)):
        for n, line in enumerate(open(path, encoding="utf-8"), 1):
            if line.lstrip().startswith("//"):
                continue
            for literal in re.findall(r'"((?:[^"\\]|\\.)*)"', line):
                for target, anchor in REF.findall(literal):
                    if target in ("README.md",):  # the file the dataset writer itself writes
                        continue
                    check_ref(source, source, target, anchor,
                              f"{os.path.relpath(path, source)}:{n}", problems)
    return problems


def site(site_dir):
    problems = []
    pages = sorted(glob.glob(os.path.join(site_dir, "**", "*.html"), recursive=True))
    index = os.path.join(site_dir, "index.html")
    if not os.path.isfile(index):
        return [f"{index} missing"]
    if not os.path.isfile(os.path.join(site_dir, "api", "index.html")):
        problems.append("the C++ API (api/index.html) is missing")
    if 'href="reference/api.html"' not in open(index, encoding="utf-8").read():
        problems.append("the index does not link the C++ API's page (reference/api.html)")
    api_main = os.path.join(site_dir, "api", "index.html")
    if os.path.isfile(api_main):
        text = open(api_main, encoding="utf-8").read()
        if 'href="../index.html"' not in text:
            problems.append("the API's main page has no way back to the site (../index.html)")
        for target in re.findall(r'href="(\.\./[\w/.-]+\.html)"', text):
            if not os.path.isfile(os.path.normpath(os.path.join(site_dir, "api", target))):
                problems.append(f"api/index.html links {target}, which the site lacks")
    for path in glob.glob(os.path.join(site_dir, "**", "*"), recursive=True):
        if os.path.isfile(path) and not re.search(DOC_FILE, os.path.basename(path)):
            problems.append(f"the site ships {os.path.relpath(path, site_dir)}, which is not documentation")
    external = re.compile(r"<(?:script|img|iframe)[^>]*\ssrc=\"(https?:[^\"]+)\"|"
                          r"<link[^>]*\shref=\"(https?:[^\"]+)\"")
    for page in pages:
        if f"{os.sep}api{os.sep}" in page:
            continue
        text = open(page, encoding="utf-8", errors="replace").read()
        for m in external.finditer(text):
            problems.append(f"{os.path.relpath(page, site_dir)} fetches {m.group(1) or m.group(2)}")
    nav = re.findall(r'href="([\w/.-]+\.html)"', open(index, encoding="utf-8").read())
    for target in nav:
        if not os.path.isfile(os.path.join(site_dir, target)):
            problems.append(f"the index links {target}, which the site lacks")
    if len([p for p in pages if f"{os.sep}api{os.sep}" not in p]) < 20:
        problems.append(f"only {len(pages)} pages built")
    return problems


# What a documentation site may hold: pages, styles, scripts, images, fonts and the sitemap.
DOC_FILE = r"\.(html|css|js|png|svg|ico|woff2?|ttf|eot|otf|map|xml|xml\.gz|json|md5)$"


def chromium_dom(url, profile):
    """The page's DOM after its scripts ran, from headless Chromium, and its console messages."""
    run = subprocess.run(
        ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-logging=stderr", "--user-data-dir=" + profile, "--virtual-time-budget=5000",
         "--window-size=1280,900", "--dump-dom", url],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    console = [l for l in run.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
    return run.stdout, console


def browser(site_dir):
    """The site as users open it: from disk, in a browser."""
    problems = []
    site_dir = os.path.abspath(site_dir)
    with tempfile.TemporaryDirectory(prefix="axo-site-") as profile:
        # A search as the theme runs it for a typed word (the search box's text, here from ?q=).
        for word, expect in (("calibration", "calibrate-a-wearer.html"),
                             ("friction", None), ("zzqxv", "No results found")):
            dom, console = chromium_dom(f"file://{site_dir}/index.html?q={word}", profile)
            box = re.search(r'<div id="mkdocs-search-results"[^>]*>(.*?)</div>', dom, re.S)
            results = re.findall(r"<article>", box.group(1)) if box else []
            print(f"search '{word}': {len(results)} result(s)")
            if expect and expect != "No results found" and expect not in (box.group(1) if box else ""):
                problems.append(f"search '{word}' does not find {expect}")
            if expect is None and not results:
                problems.append(f"search '{word}' returns nothing")
            if expect == "No results found" and (results or not box or expect not in box.group(1)):
                problems.append(f"search '{word}' does not say it found nothing")
            problems += [f"index.html?q={word}: console: {c}" for c in console]
        dom, console = chromium_dom(f"file://{site_dir}/reference/api.html", profile)
        # The navigation bar (from every page; here the home page) names the API's page.
        dom, _ = chromium_dom(f"file://{site_dir}/index.html", profile)
        bar = re.search(r'id="navbar-collapse".*?<div class="container">', dom, re.S)
        if not bar or not re.search(r'href="reference/api\.html"[^>]*>C\+\+ API</a>', bar.group(0)):
            problems.append("the navigation bar has no C++ API entry")
        problems += [f"reference/api.html: console: {c}" for c in console]
        dom, _ = chromium_dom(f"file://{site_dir}/api/index.html", profile)
        if "axo-ident docs" not in dom or "../index.html" not in dom:
            problems.append("the API's pages have no tab back to the site")
    return problems


def main():
    mode = sys.argv[1]
    if mode == "links":
        problems = links(sys.argv[2])
    elif mode == "help":
        problems = help_refs(sys.argv[2], sys.argv[3])
    elif mode == "site":
        problems = site(sys.argv[2])
    elif mode == "browser":
        if not shutil.which("chromium"):
            print("chromium not installed (scripts/setup.sh installs it): browser checks skipped")
            return 77
        problems = browser(sys.argv[2])
    else:
        print(__doc__)
        return 2
    for p in problems:
        print(p)
    print(f"{mode}: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
