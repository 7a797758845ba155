"""MkDocs hooks of the documentation site (docs/mkdocs.yml.in).

on_files: the site holds documentation only (the pages and their images, the theme's files) and
the C++ API that Doxygen wrote (extra.api_dir/api), so that MkDocs' strict link check covers links
into the API as well.
on_post_build: the search index as a script (search/search_index.js), which docs/theme/search/
main.js reads: a page opened from disk (file://) may load a script but not fetch a JSON file.
"""
import json
import os

from mkdocs.structure.files import File

_DOC_TYPES = (".md", ".png", ".svg", ".jpg")
_NOT_PAGES = ("theme/", "doxygen/")


def _is_documentation(f, docs_dir):
    if os.path.normpath(f.abs_src_path) == os.path.normpath(os.path.join(docs_dir, f.src_uri)):
        return f.src_uri.endswith(_DOC_TYPES) and not f.src_uri.startswith(_NOT_PAGES)
    # The theme's own files (docs/theme is a theme folder inside docs/), but for MkDocs' search
    # worker, which search/main.js replaces.
    return f.src_uri != "search/worker.js"


def on_files(files, config):
    for f in [f for f in files if not _is_documentation(f, config["docs_dir"])]:
        files.remove(f)
    api_root = config["extra"]["api_dir"]
    for folder, _, names in os.walk(os.path.join(api_root, "api")):
        for name in names:
            path = os.path.relpath(os.path.join(folder, name), api_root)
            files.append(File(path, api_root, config["site_dir"], config["use_directory_urls"]))
    return files


def on_post_build(config):
    folder = os.path.join(config["site_dir"], "search")
    with open(os.path.join(folder, "search_index.json"), encoding="utf-8") as f:
        index = json.load(f)
    with open(os.path.join(folder, "search_index.js"), "w", encoding="utf-8") as f:
        f.write("var axoSearchIndex = " + json.dumps(index) + ";\n")
