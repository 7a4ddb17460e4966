"""SpaceDyn parity on the golden cases (tests/data/golden/, SpaceDyn v2r1 outputs) through the
Python API, as tests/test_golden_parity.cpp does in C++, and equality with the C++ library bit
for bit: the built `spacedyn eval` on the same file gives exactly the same numbers."""

import json
import subprocess

import pytest

from conftest import GOLDEN_DIR, GOLDEN_FILES
from golden_eval import evaluate

# Relative tolerance on |ours - golden| / max(1, max |golden| over the output array), as in C++.
TOLERANCE = 1e-9
EXACT_KEYS = {"link", "chain"}  # integers


def flatten(value):
    if isinstance(value, list):
        return [x for v in value for x in flatten(v)]
    return [value]


def shape(value):
    if not isinstance(value, list):
        return ()
    return (len(value),) + (shape(value[0]) if value else ())


def compare_scaled(ours, golden, path, worst):
    """The C++ suite's comparison: same keys and shapes, integers exact, numbers scaled."""
    if isinstance(golden, dict):
        assert isinstance(ours, dict), path
        assert set(ours) == set(golden), f"{path}: key sets differ"
        for key in golden:
            compare_scaled(ours[key], golden[key], f"{path}.{key}" if path else key, worst)
        return
    if isinstance(golden, list) and golden and isinstance(golden[0], dict):
        assert len(ours) == len(golden), f"{path}: number of elements"
        for o, g in zip(ours, golden):
            compare_scaled(o, g, path, worst)
        return
    assert shape(ours) == shape(golden), f"{path}: shapes differ"
    if path.rsplit(".", 1)[-1] in EXACT_KEYS:
        assert ours == golden, path
        return
    a, b = flatten(ours), flatten(golden)
    scale = max([1.0] + [abs(v) for v in b])
    for k, (x, y) in enumerate(zip(a, b)):
        error = abs(x - y) / scale
        worst[path] = max(worst.get(path, 0.0), error)
        assert error <= TOLERANCE, f"{path} element {k}: ours {x!r}, golden {y!r} (scale {scale})"


def compare_exact(ours, theirs, path):
    """Every key, integer and float identical (float.hex: the sign of zero counts too)."""
    if isinstance(theirs, dict):
        assert isinstance(ours, dict) and list(ours) == list(theirs), f"{path}: keys differ"
        for key in theirs:
            compare_exact(ours[key], theirs[key], f"{path}.{key}")
    elif isinstance(theirs, list):
        assert isinstance(ours, list) and len(ours) == len(theirs), f"{path}: lengths differ"
        for k, (o, t) in enumerate(zip(ours, theirs)):
            compare_exact(o, t, f"{path}[{k}]")
    elif isinstance(theirs, str):
        assert ours == theirs, f"{path}: ours {ours!r}, C++ {theirs!r}"
    elif isinstance(theirs, int):
        assert ours == theirs and float(ours).is_integer(), f"{path}: ours {ours!r}, C++ {theirs!r}"
    else:
        assert float(ours).hex() == float(theirs).hex(), f"{path}: ours {ours!r}, C++ {theirs!r}"


def test_golden_files_present():
    for name in ("rrc7.json", "tree6_prismatic.json", "two_link.json"):
        assert name in GOLDEN_FILES


@pytest.mark.parametrize("name", GOLDEN_FILES)
def test_every_case_matches_spacedyn(name):
    golden = json.loads((GOLDEN_DIR / name).read_text())
    result = evaluate(golden, name)
    assert [c["name"] for c in result["cases"]] == [c["name"] for c in golden["cases"]]
    worst = {}
    for ours, expected in zip(result["cases"], golden["cases"]):
        compare_scaled(ours["output"], expected["output"], "", worst)
    assert worst  # something was compared


@pytest.mark.parametrize("name", GOLDEN_FILES)
def test_bit_for_bit_with_the_cpp_library(name, cli_path):
    path = GOLDEN_DIR / name
    run = subprocess.run([cli_path, "eval", str(path)], capture_output=True, text=True,
                         timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    cpp = json.loads(run.stdout)
    ours = evaluate(json.loads(path.read_text()), name)
    compare_exact(ours, cpp, name)
