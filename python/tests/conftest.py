"""Shared fixtures of the Python tests: paths from the environment ctest sets
(python/CMakeLists.txt), with fallbacks for running pytest by hand from the source tree."""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("SPACEDYN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA_DIR = pathlib.Path(os.environ.get("SPACEDYN_TEST_DATA_DIR", SOURCE_DIR / "tests" / "data"))
GOLDEN_DIR = DATA_DIR / "golden"
# The golden files in the case format (the paper-quantities file has another format).
GOLDEN_FILES = sorted(p.name for p in GOLDEN_DIR.glob("*.json")
                      if p.name != "rrc7_paper_quantities.json")


@pytest.fixture
def cli_path():
    """The built `spacedyn` tool (SPACEDYN_CLI_PATH, set by ctest)."""
    path = os.environ.get("SPACEDYN_CLI_PATH")
    if not path or not os.path.exists(path):
        pytest.skip("SPACEDYN_CLI_PATH is not set to the built spacedyn tool (ctest sets it)")
    return path
