"""`spacedyn info --json` on every published URDF of ../shared/urdf-corpus*/ (skipped when
absent) against an independent parse with xml.etree: the total mass is the sum of every <mass>,
the links are the revolute, continuous and prismatic joints, the coordinates (num_q) those
without a <mimic>, and each mimic names the joint it follows. A refused file exits 2 with one
line naming the file and the rule."""

import json
import pathlib
import subprocess
import xml.etree.ElementTree as ET

import pytest

from conftest import SOURCE_DIR

CORPORA = [SOURCE_DIR.parent / "shared" / "urdf-corpus", SOURCE_DIR.parent / "shared" / "urdf-corpus-2"]
FILES = sorted(p for d in CORPORA if d.is_dir() for p in d.glob("*.urdf"))
MOVING = {"revolute", "continuous", "prismatic"}
# refused for reasons the files carry: no mass at all; what urdfdom refuses
REFUSED = {
    "panda.urdf": "the system has no mass",
    "rby1a.urdf": "<limit> has no effort attribute",
    "rby1_master_arm.urdf": "ends with a space",
}
# a massless base on its only joint: refused free-floating, loaded with a fixed base
FIXED_ONLY = {"piper_description.urdf": "the free-floating base has a motion that no inertia resists"}


def independent_parse(path):
    root = ET.parse(path).getroot()
    mass = sum(float(m.get("value")) for m in root.iter("mass"))
    joints = [j for j in root.iter("joint") if j.get("type") in MOVING]
    mimics = {j.get("name"): j.find("mimic").get("joint") for j in joints
              if j.find("mimic") is not None}
    return mass, len(joints), mimics


@pytest.mark.skipif(not FILES, reason="the URDF corpora under ../shared are absent")
@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_info_json_agrees_with_an_independent_parse(cli_path, path):
    command = [cli_path, "info", str(path), "--json"]
    run = subprocess.run(command, capture_output=True, text=True)
    fixed = path.name in FIXED_ONLY
    if fixed:
        assert run.returncode == 2 and FIXED_ONLY[path.name] in run.stderr
        run = subprocess.run(command + ["--fixed-base"], capture_output=True, text=True)
    if path.name in REFUSED:
        assert run.returncode == 2
        lines = run.stderr.strip().split("\n")
        assert len(lines) == 1
        assert path.name in lines[0] and REFUSED[path.name] in lines[0]
        return
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout)
    mass, joints, mimics = independent_parse(path)
    assert info["total_mass"] == pytest.approx(mass, rel=1e-9)
    assert len(info["links"]) == joints
    assert info["num_q"] == joints - len(mimics)
    assert info["num_v"] == info["num_q"] + (0 if fixed else 6)
    got = {link["joint"]: link["mimic"]["joint"] for link in info["links"] if link["mimic"]}
    assert got == mimics
