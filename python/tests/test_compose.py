"""Composition from Python (docs/composition.md): the dual-arm assembly read by the module equals
the model `spacedyn compose` writes, text for text and HH bit for bit; append_model and
with_base_mass check their arguments as the C++ library does."""

import re
import subprocess

import numpy as np
import pytest

import spacedyn as sd
from conftest import DATA_DIR

ASSEMBLY = DATA_DIR / "assembly" / "dual_arm.json"


def urdf_mass(path):
    """The sum of a URDF's <mass> values: an independent parse."""
    return sum(float(v) for v in re.findall(r'<mass value="([^"]+)"', path.read_text()))


def test_dual_arm_equals_the_composed_file(cli_path, tmp_path):
    assembly = sd.read_assembly_file(str(ASSEMBLY))
    assert len(assembly.notes) == 2
    model = sd.Model(assembly.parameters)
    assert model.num_q == 12 and model.num_endpoints == 2
    total = sum(model.parameters.m) + model.parameters.m0
    assert total == pytest.approx(800 + 2 * urdf_mass(DATA_DIR / "urdf" / "arm6.urdf"), rel=1e-12)

    out = tmp_path / "dual.json"
    run = subprocess.run([cli_path, "compose", str(ASSEMBLY), str(out)], capture_output=True,
                         text=True, timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    written = sd.read_link_parameters(str(out))
    assert sd.link_parameters_to_json(written) == sd.link_parameters_to_json(assembly.parameters)

    other = sd.Model(written)
    data_a, data_b = sd.Data(model), sd.Data(other)
    state_a, state_b = sd.State(model), sd.State(other)
    state_a.q = state_b.q = np.linspace(-1.0, 1.0, 12)
    assert np.array_equal(sd.inertia_matrix(model, data_a, state_a),
                          sd.inertia_matrix(other, data_b, state_b))


def test_append_model_and_with_base_mass():
    host, arm = sd.rrc7_parameters(), sd.rrc7_parameters()
    mount = sd.Mount()
    mount.parent, mount.prefix = "link7", "b_"
    mount.p_PM = [0.0, 0.0, 0.1]
    both = sd.append_model(host, arm, mount)
    assert both.num_q == 14
    assert list(both.BB)[7] == 7
    sd.Model(both)
    mount.R_PM = 2.0 * np.eye(3)
    with pytest.raises(sd.ModelError, match="R_PM is not a rotation"):
        sd.append_model(host, arm, mount)
    with pytest.raises(ValueError, match="Mount.p_AM"):
        mount.p_AM = [1.0, 2.0]
    mount.R_PM = np.eye(3)
    mount.parent = "nowhere"
    with pytest.raises(sd.ModelError, match='parent "nowhere" is not a body or frame'):
        sd.append_model(host, arm, mount)
    with pytest.raises(sd.ModelError, match="mass is not finite"):
        sd.with_base_mass(host, float("nan"), [0, 0, 0], np.eye(3))
    moved = sd.with_base_mass(host, 3000.0, [0.1, 0.0, 0.0], np.eye(3) * 1000.0)
    assert moved.m0 == 3000.0
    assert np.allclose(np.asarray(moved.c0)[0], np.asarray(host.c0)[0] - [0.1, 0.0, 0.0])


def test_a_broken_assembly_is_one_model_error():
    with pytest.raises(sd.ModelError, match=r"x\.json: arms: expected an array of at least one"):
        sd.assembly_from_json('{"bus": {"mass": 1, "inertia": [[1,0,0],[0,1,0],[0,0,1]]}, '
                              '"arms": []}', "x.json")
