"""Shared fixtures of the axo Python tests: where the sources, the bundled dataset and ../shared
are. Run by CTest (tests/CMakeLists.txt) with PYTHONPATH=build/python."""
import json
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("AXO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DATA = SOURCE / "datasets" / "synthetic"
SHARED = pathlib.Path(os.environ.get("AXO_SHARED_DIR", SOURCE.parent / "shared"))


@pytest.fixture
def data():
    return DATA


@pytest.fixture
def vectors():
    d = SHARED / "spec" / "vectors"
    if not d.is_dir():
        pytest.skip(f"{d} absent: the golden vectors live in ../shared, outside the repository")
    return d


def truth_joint(joint):
    """The parameters the bundled logs were simulated with (datasets/synthetic/truth.pack.json)."""
    return json.loads((DATA / "truth.pack.json").read_text())["parameters"]["joints"][joint]
