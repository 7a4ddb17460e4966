"""Mimic joints from Python: the coordinates are the independent joints, and every result is
the body model's (every joint independent) at q_body = G q + b, projected by G (checked here
with G written out by hand)."""

import numpy as np
import pytest

import spacedyn as sd

from conftest import SOURCE_DIR


def two_arm_with_mimics():
    p = sd.LinkParameters()
    # a chain of three links on the base and a second arm of two
    p.BB = [0, 1, 2, 0, 4]
    p.J_type = "RRPRR"
    p.SE = [0, 0, 1, 0, 1]
    p.m0 = 10.0
    p.inertia0 = np.diag([1.0, 1.2, 0.8])
    p.m = np.array([1.0, 0.8, 0.5, 1.1, 0.7])
    p.inertia = np.stack([np.diag([0.02, 0.03, 0.025])] * 5)
    p.c0 = np.array([[0.5, 0, 0], [0, 0, 0], [0, 0, 0], [-0.5, 0, 0], [0, 0, 0]])
    p.ce = np.array([[0, 0, 0], [0, 0, 0], [0, 0, 0.1], [0, 0, 0], [0.1, 0, 0]])
    p.Qi = np.array([[0, 1.2, 0], [0.4, 0, 0], [0, 0, 0.3], [0, -1.0, 0.2], [0.5, 0, 0]])
    p.Qe = np.zeros((5, 3))
    p.cc = {(1, 1): np.array([0, 0, -0.2]), (1, 2): np.array([0, 0, 0.2]),
            (2, 2): np.array([0, 0.1, -0.2]), (2, 3): np.array([0, 0, 0.3]),
            (3, 3): np.array([0, 0, -0.1]), (4, 4): np.array([0, 0, -0.2]),
            (4, 5): np.array([0, 0.1, 0.2]), (5, 5): np.array([0, 0, -0.15])}
    # joint 2 follows joint 1 (x0.5 + 0.1), the prismatic joint 3 follows joint 2 (x0.02 m/rad)
    p.mimic = [None, sd.Mimic(1, 0.5, 0.1), sd.Mimic(2, 0.02), None, None]
    return p


G = np.array([[1, 0, 0], [0.5, 0, 0], [0.01, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
b = np.array([0, 0.1, 0.002, 0, 0])


def test_coordinates_and_projection():
    model = sd.Model(two_arm_with_mimics())
    assert model.has_mimic and model.num_links == 5 and model.num_q == 3 and model.num_v == 9
    assert [model.joint_coordinate(i) for i in range(1, 6)] == [0, 0, 0, 1, 2]
    assert model.joint_multiplier(3) == pytest.approx(0.01, abs=1e-17)
    assert model.joint_offset(3) == pytest.approx(0.002, abs=1e-17)
    assert model.mimic(2) == sd.Mimic(1, 0.5, 0.1) and model.mimic(1) is None
    assert [model.coordinate_joint(k) for k in range(3)] == [1, 4, 5]
    bodies = model.body_model
    assert not bodies.has_mimic and bodies.num_q == 5
    s, x = sd.State(model), sd.State(bodies)
    s.q = np.array([0.3, -0.7, 0.4])
    s.qd = np.array([0.2, 0.1, -0.3])
    s.w_WB = np.array([0.01, -0.02, 0.03])
    x.q, x.qd, x.w_WB = G @ s.q + b, G @ s.qd, s.w_WB
    T = np.zeros((11, 9))
    T[:6, :6] = np.eye(6)
    T[6:, 6:] = G
    d, db = sd.Data(model), sd.Data(bodies)
    H = sd.inertia_matrix(model, d, s)
    np.testing.assert_allclose(H, T.T @ sd.inertia_matrix(bodies, db, x) @ T, atol=1e-12)
    for k in range(model.num_endpoints):
        np.testing.assert_allclose(sd.generalized_jacobian(model, d, s, k),
                                   sd.generalized_jacobian(bodies, db, x, k) @ G, atol=1e-12)
    with pytest.raises(IndexError, match="coordinate 3 is not 0..2"):
        model.coordinate_joint(3)


def test_urdf_mimic_grippers_load():
    for name in ["baxter.urdf"]:
        path = SOURCE_DIR.parent / "shared" / "urdf-corpus" / name
        if not path.exists():
            pytest.skip(f"{path} is absent")
        u = sd.import_urdf_file(str(path))
        model = sd.Model(u.parameters)
        assert model.num_links == 19 and model.num_q == 17
        mimics = [m for m in u.parameters.mimic if m is not None]
        assert [m.multiplier for m in mimics] == [-1.0, -1.0]
