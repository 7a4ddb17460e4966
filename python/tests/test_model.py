"""Model building from Python: the parameters' fields, JSON and URDF files, the model's
queries and its lifetime."""

import gc
import json

import numpy as np

import spacedyn as sd
from conftest import DATA_DIR, SOURCE_DIR


def test_rrc7_model():
    model = sd.Model(sd.rrc7_parameters())
    assert (model.num_q, model.num_v, model.num_links, model.num_endpoints) == (7, 13, 7, 1)
    assert model.free_base and model.base_type == sd.BaseType.Free
    assert repr(model) == "spacedyn.Model('rrc7', 7 joints, free base, 2626 kg)"
    assert model.body_name(0) == model.parameters.base_name or model.body_name(0) == "base"
    assert model.body_index(model.body_name(3)) == 3
    assert model.joint_index(model.joint_name(2)) == 2
    assert model.frame_index("no such frame") == -1
    assert model.endpoint_of_link(7) == 0 and model.endpoint_of_link(3) == -1
    e = model.endpoints[0]
    assert e.link == 7 and e.chain == [1, 2, 3, 4, 5, 6, 7]
    np.testing.assert_array_equal(e.p_LE, [0.0, 0.0, -0.15])
    assert model.warnings == []
    np.testing.assert_array_equal(sd.rrc7_q_init1(), [0, -np.pi / 2, 0, np.pi / 2, 0, np.pi / 2, 0])
    assert sd.rrc7_q_init2().shape == (7,)


def test_parameter_layouts():
    p = sd.rrc7_parameters()
    n = p.num_q
    assert p.c0.shape == (n, 3) and p.ce.shape == (n, 3) and p.Qi.shape == (n, 3)
    assert p.inertia.shape == (n, 3, 3) and p.inertia0.shape == (3, 3) and p.m.shape == (n,)
    assert p.BB == [0, 1, 2, 3, 4, 5, 6] and p.J_type == "RRRRRRR"
    assert all(len(key) == 2 and v.shape == (3,) for key, v in p.cc.items())


def test_json_round_trip_and_the_model_file():
    p = sd.rrc7_parameters()
    text = sd.link_parameters_to_json(p)
    q = sd.link_parameters_from_json(text, "rrc7")
    assert sd.link_parameters_to_json(q) == text
    from_file = sd.read_link_parameters(str(SOURCE_DIR / "models" / "rrc7.json"))
    assert from_file.num_q == 7
    assert json.loads(text)["J_type"] == "RRRRRRR"


def test_edit_parameters_then_build():
    p = sd.rrc7_parameters()
    p.base = sd.BaseType.Fixed
    p.gravity = [0.0, 0.0, -9.81]
    model = sd.Model(p, sd.ModelOptions(inertia=sd.InertiaPolicy.Strict))
    assert not model.free_base and model.num_v == 7
    np.testing.assert_array_equal(model.gravity, [0.0, 0.0, -9.81])
    data, state = sd.Data(model), sd.State(model)
    assert sd.inertia_matrix(model, data, state).shape == (7, 7)
    tau_g = sd.gravity_compensation(model, data, state)
    np.testing.assert_allclose(sd.inverse_dynamics(model, data, state, np.zeros(7)), tau_g,
                               atol=1e-9)


def test_urdf_import():
    u = sd.import_urdf_file(str(SOURCE_DIR / "models" / "rrc7.urdf"))
    assert isinstance(u.warnings, list) and isinstance(u.notes, list)
    assert len(u.end_points) >= 1
    model = sd.Model(u.parameters)
    assert model.num_q == 7
    text = sd.export_urdf(u.parameters)
    again = sd.import_urdf_string(text, "again.urdf")
    assert again.parameters.num_q == 7


def test_urdf_warnings_are_text():
    warn = sorted((DATA_DIR / "urdf" / "warn").glob("*.urdf"))
    assert warn
    u = sd.import_urdf_file(str(warn[0]))
    assert u.warnings and all(isinstance(w, str) and "inertia" in w for w in u.warnings)


def test_objects_outlive_their_names():
    model = sd.Model(sd.rrc7_parameters())
    data, state = sd.Data(model), sd.State(model)
    del model
    gc.collect()
    # Data and State keep no reference to the model; a new one with the same parameters is
    # another model for the library's id check.
    other = sd.Model(sd.rrc7_parameters())
    state.q = sd.rrc7_q_init1()
    assert sd.inertia_matrix(other, sd.Data(other), state).shape == (13, 13)
    assert data.model_id != other.id


def test_dynamics_agree():
    model = sd.Model(sd.rrc7_parameters())
    data, state = sd.Data(model), sd.State(model)
    state.q = sd.rrc7_q_init2()
    state.qd = np.linspace(-0.3, 0.3, 7)
    state.w_WB = [0.01, -0.02, 0.03]
    loads = sd.Loads(model)
    loads.tau = np.linspace(1.0, 2.0, 7)
    a = sd.forward_dynamics(model, data, state, loads)
    b = sd.forward_dynamics_crba(model, data, state, loads)
    np.testing.assert_allclose(a, b, atol=1e-9)
    tau = sd.inverse_dynamics(model, data, state, a)
    np.testing.assert_allclose(tau, np.concatenate([np.zeros(6), loads.tau]), atol=1e-8)
    m = sd.momentum(model, data, state)
    HH = sd.inertia_matrix(model, data, state)
    u = state.generalized_velocity(model)
    np.testing.assert_allclose(m.kinetic_energy, 0.5 * u @ HH @ u, rtol=1e-12)
    np.testing.assert_allclose(np.concatenate([m.P_W, m.L_WB]), (HH @ u)[:6], atol=1e-9)
    before = state.copy()
    sd.rk4_step(model, data, state, loads, 0.01)
    assert not np.array_equal(state.q, before.q)
    np.testing.assert_allclose(np.linalg.norm(state.q_WB), 1.0, atol=1e-15)
    np.testing.assert_allclose(sd.rotation_from_quaternion(state.q_WB), state.R_WB, atol=0)
