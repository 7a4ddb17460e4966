"""Writing model files from Python: write_link_parameters and write_urdf_file give, byte for
byte, the files `spacedyn convert` writes (with with_end_points for --end-point and
export_options for a URDF import); Rrc7Assumptions move the end point as forward kinematics
predicts; failed writes are OutputError."""

import subprocess

import numpy as np
import pytest

import spacedyn as sd
from conftest import DATA_DIR, SOURCE_DIR


def convert(cli_path, tmp_path, source, name, *options):
    out = tmp_path / name
    run = subprocess.run([cli_path, "convert", str(source), str(out), *options],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    return out.read_bytes()


def test_rrc7_json_and_urdf(cli_path, tmp_path):
    p = sd.rrc7_parameters()
    sd.write_link_parameters(p, tmp_path / "py.json")  # a path-like
    assert (tmp_path / "py.json").read_bytes() == convert(cli_path, tmp_path, "rrc7", "cli.json")
    sd.write_urdf_file(p, str(tmp_path / "py.urdf"))
    assert (tmp_path / "py.urdf").read_bytes() == convert(cli_path, tmp_path, "rrc7", "cli.urdf")
    assert sd.export_urdf(p).encode() == (tmp_path / "py.urdf").read_bytes()


def test_with_end_points(cli_path, tmp_path):
    p = sd.with_end_points(sd.rrc7_parameters(), ["link3", "link7"])
    assert sd.Model(p).num_endpoints == 2 and p.SE == [0, 0, 1, 0, 0, 0, 1]
    sd.write_link_parameters(p, tmp_path / "py.json")
    expected = convert(cli_path, tmp_path, "rrc7", "cli.json", "--end-point", "link3",
                       "--end-point", "link7")
    assert (tmp_path / "py.json").read_bytes() == expected
    with pytest.raises(sd.ModelError, match=r'end point "nowhere": no frame or link of that name'):
        sd.with_end_points(sd.rrc7_parameters(), ["nowhere"])


@pytest.mark.parametrize("source", [SOURCE_DIR / "models" / "rrc7.urdf",
                                    DATA_DIR / "urdf" / "two_arm_satellite.urdf"])
def test_urdf_round_trip_with_export_options(cli_path, tmp_path, source):
    imported = sd.import_urdf_file(str(source))
    options = sd.export_options(imported)
    assert options.robot_name == imported.robot_name
    sd.write_urdf_file(imported.parameters, tmp_path / "py.urdf", options)
    assert (tmp_path / "py.urdf").read_bytes() == convert(cli_path, tmp_path, source, "cli.urdf")
    assert sd.export_urdf(imported.parameters, options).encode() == (
        tmp_path / "py.urdf").read_bytes()


def test_urdf_export_options_names():
    options = sd.UrdfExportOptions(robot_name="orbiter", end_point_names=["tool"])
    text = sd.export_urdf(sd.rrc7_parameters(), options)
    assert '<robot name="orbiter">' in text and '<link name="tool"' in text
    default = sd.UrdfExportOptions()
    assert default.robot_name == "" and default.end_point_names == []


def test_failed_writes_are_output_errors(tmp_path):
    missing = tmp_path / "no" / "such" / "dir"
    with pytest.raises(sd.OutputError, match="dir"):
        sd.write_link_parameters(sd.rrc7_parameters(), missing / "m.json")
    with pytest.raises(sd.OutputError, match="dir"):
        sd.write_urdf_file(sd.rrc7_parameters(), str(missing / "m.urdf"))
    assert not missing.exists()
    with pytest.raises(TypeError):
        sd.write_link_parameters(sd.rrc7_parameters(), None)


def test_rrc7_assumptions():
    a = sd.Rrc7Assumptions()
    np.testing.assert_array_equal(a.c0, [1.0, 2.6, 1.0])
    np.testing.assert_array_equal(a.ce, [0.0, 0.0, -0.15])
    assert sd.link_parameters_to_json(sd.rrc7_parameters(a)) == sd.link_parameters_to_json(
        sd.rrc7_parameters())
    # another end point offset moves the end point by R_WL[7] (delta ce), nothing else
    model = sd.Model(sd.rrc7_parameters())
    data = sd.Data(model)
    state = sd.State(model)
    state.q = sd.rrc7_q_init1()
    sd.forward_kinematics(model, data, state)
    a.ce = [0.1, -0.2, 0.3]
    moved = sd.Model(sd.rrc7_parameters(a))
    moved_data = sd.Data(moved)
    moved_state = sd.State(moved)
    moved_state.q = sd.rrc7_q_init1()
    sd.forward_kinematics(moved, moved_data, moved_state)
    delta = data.R_WL[7] @ (np.array([0.1, -0.2, 0.3]) - np.array([0.0, 0.0, -0.15]))
    np.testing.assert_allclose(moved_data.p_WE[0], data.p_WE[0] + delta, atol=1e-12)
    np.testing.assert_array_equal(moved_data.p_WL, data.p_WL)
    with pytest.raises(ValueError, match=r"Rrc7Assumptions.Q1: expected 3 numbers"):
        a.Q1 = [1.0]
