"""Base reaction, centroid Jacobian, gravity compensation, wrenches at a centroid and the
reference algorithms, each against an identity the library does not use to compute it: zero
momentum for the base twist of PL = 0, Eq. (2) against sd.momentum, a finite difference of the
centroid, inverse dynamics at rest, base_jacobian' (F; T), and the fast algorithms."""

import numpy as np
import pytest

import spacedyn as sd
from conftest import DATA_DIR


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def random_state(model, rng, moving=True):
    state = sd.State(model)
    state.p_WB = rng.normal(size=3)
    q = rng.normal(size=4)
    state.q_WB = q / np.linalg.norm(q)
    state.q = rng.uniform(-1.5, 1.5, model.num_q)
    if moving:
        state.v_WB = rng.normal(size=3)
        state.w_WB = rng.normal(size=3)
        state.qd = rng.normal(size=model.num_q)
    return state


@pytest.fixture
def rrc7():
    model = sd.Model(sd.rrc7_parameters())
    return model, sd.Data(model), random_state(model, np.random.default_rng(7))


def with_base_twist(state, twist, qd):
    s = state.copy()
    s.v_WB, s.w_WB, s.qd = twist[:3], twist[3:], qd
    return s


def test_base_twist_from_momentum_gives_the_momentum(rrc7):
    model, data, state = rrc7
    qd = np.linspace(-0.4, 0.6, 7)
    twist = sd.base_twist_from_momentum(model, data, state, qd, np.zeros(6))
    np.testing.assert_array_equal(twist, data.twist_WB)
    m = sd.momentum(model, data, with_base_twist(state, twist, qd))
    assert np.abs(m.P_W).max() < 1e-9 and np.abs(m.L_WB).max() < 1e-9
    # PL = (P; L about the inertial origin): sd.momentum's L_WB is about R0
    PL = np.array([3.0, -2.0, 1.0, 40.0, 5.0, -7.0])
    twist = sd.base_twist_from_momentum(model, data, state, qd, PL)
    m = sd.momentum(model, data, with_base_twist(state, twist, qd))
    np.testing.assert_allclose(m.P_W, PL[:3], atol=1e-9)
    np.testing.assert_allclose(m.L_WB + np.cross(state.p_WB, m.P_W), PL[3:], atol=1e-9)


def test_base_twist_refusals(rrc7):
    model, data, state = rrc7
    with pytest.raises(ValueError, match=r"base_twist_from_momentum: qd: expected 7 numbers"):
        sd.base_twist_from_momentum(model, data, state, np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match=r"base_twist_from_momentum: PL: expected 6 numbers"):
        sd.base_twist_from_momentum(model, data, state, np.zeros(7), np.zeros(3))


def test_reaction_inertia_is_eq2(rrc7):
    model, data, state = rrc7
    Ht_w, Ht_wphi = sd.reaction_inertia(model, data, state)
    assert Ht_w.shape == (3, 3) and Ht_wphi.shape == (3, 7)
    np.testing.assert_array_equal(Ht_w, data.Ht_w)
    np.testing.assert_array_equal(Ht_wphi, data.Ht_wphi)
    # with zero linear momentum, L about the system centroid = Ht_w w0 + Ht_wphi qd
    qd = np.linspace(0.3, -0.5, 7)
    twist = sd.base_twist_from_momentum(model, data, state, qd, np.zeros(6))
    twist[3:] = [0.2, -0.1, 0.05]  # another w0, with v0 chosen for P = 0
    s = with_base_twist(state, twist, qd)
    hh = sd.inertia_matrix(model, data, s)
    u = s.generalized_velocity(model)
    u[:3] = np.linalg.solve(hh[:3, :3], -hh[:3, 3:] @ u[3:])
    s.v_WB = u[:3]
    m = sd.momentum(model, data, s)
    assert np.abs(m.P_W).max() < 1e-9
    np.testing.assert_allclose(m.L_WG, Ht_w @ s.w_WB + Ht_wphi @ qd, rtol=1e-10, atol=1e-9)
    # Ht_w = H_w + w S(r_0g)^2 from HH
    r0g = m.p_WG - s.p_WB
    np.testing.assert_allclose(Ht_w, hh[3:6, 3:6] + model.total_mass * skew(r0g) @ skew(r0g),
                               rtol=1e-12, atol=1e-9)


def test_reaction_null_space(rrc7):
    model, data, state = rrc7
    N = sd.reaction_null_space(model, data, state)
    assert N.shape == (7, 4)
    np.testing.assert_array_equal(N, data.reaction_null_basis)
    np.testing.assert_allclose(N.T @ N, np.eye(4), atol=1e-12)
    assert np.abs(data.Ht_wphi @ N).max() < 1e-9 * np.abs(data.Ht_wphi).max()
    # a null-space rate leaves the base attitude still (zero momentum)
    twist = sd.base_twist_from_momentum(model, data, state, N[:, 0], np.zeros(6))
    assert np.abs(twist[3:]).max() < 1e-12


def test_centroid_jacobian(rrc7):
    model, data, state = rrc7
    J = sd.centroid_jacobian(model, data, state)
    assert J.shape == (3, 13)
    np.testing.assert_array_equal(J, data.J_G)
    m = sd.momentum(model, data, state)
    np.testing.assert_allclose(model.total_mass * J @ state.generalized_velocity(model), m.P_W,
                               rtol=1e-12, atol=1e-9)
    # joint columns: central difference of the system centroid
    h = 1e-6
    for j in range(7):
        plus, minus = state.copy(), state.copy()
        q = state.q
        q[j] += h
        plus.q = q
        q[j] -= 2 * h
        minus.q = q
        dG = (sd.momentum(model, data, plus).p_WG - sd.momentum(model, data, minus).p_WG) / (2 * h)
        np.testing.assert_allclose(J[:, 6 + j], dG, atol=1e-8)


def gravity_model():
    p = sd.rrc7_parameters()
    p.base = sd.BaseType.Fixed
    p.gravity = [0.0, -3.0, -9.81]
    return sd.Model(p)


def test_gravity_compensation_is_inverse_dynamics_at_rest():
    model = gravity_model()
    data = sd.Data(model)
    state = random_state(model, np.random.default_rng(3), moving=False)
    g = sd.gravity_compensation(model, data, state)
    np.testing.assert_array_equal(g, data.tau_g)
    assert np.abs(g).max() > 1.0
    np.testing.assert_allclose(g, sd.inverse_dynamics(model, data, state, np.zeros(7)),
                               rtol=1e-12, atol=1e-9)


def test_wrench_at_centroid():
    rng = np.random.default_rng(5)
    p_WL, p_WP, F, T = rng.normal(size=(4, 3))
    w = sd.wrench_at_centroid(p_WL, p_WP, F, T)
    np.testing.assert_allclose(w, sd.base_jacobian(p_WL, p_WP).T @ np.r_[F, T], rtol=1e-14)
    np.testing.assert_array_equal(sd.wrench_at_centroid(p_WL, p_WP, F),
                                  sd.wrench_at_centroid(p_WL, p_WP, F, np.zeros(3)))
    R = sd.rotation_from_quaternion(rng.normal(size=4) / 2.0 ** 0.5)
    R = sd.rotation_from_quaternion(sd.quaternion_from_rotation(R))
    p_LP = R.T @ (p_WP - p_WL)
    np.testing.assert_allclose(sd.wrench_at_centroid_from_body_point(R, p_LP, F, T), w,
                               rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match=r"wrench_at_centroid: F_W: expected 3 numbers"):
        sd.wrench_at_centroid(p_WL, p_WP, [1.0])


def models_for_reference():
    yield sd.Model(sd.rrc7_parameters())
    yield gravity_model()
    yield sd.Model(sd.import_urdf_file(str(DATA_DIR / "urdf" / "two_arm_satellite.urdf"),
                                       gravity=[0.0, 0.0, -1.0]).parameters)


def close(a, b):
    scale = max(1.0, float(np.abs(b).max()))
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("index", [0, 1, 2])
def test_reference_algorithms_equal_the_fast_ones(index):
    model = list(models_for_reference())[index]
    data = sd.Data(model)
    rng = np.random.default_rng(11 + index)
    state = random_state(model, rng)
    acc = rng.normal(size=model.num_v)
    close(sd.reference.inertia_matrix(model, state), sd.inertia_matrix(model, data, state))
    close(sd.reference.inverse_dynamics(model, state, acc),
          sd.inverse_dynamics(model, data, state, acc))
    wE = rng.normal(size=(6, model.num_endpoints))
    wL = rng.normal(size=(6, model.num_links + 1))
    close(sd.reference.inverse_dynamics(model, state, acc, wrench_E=wE, wrench_L=wL),
          sd.inverse_dynamics(model, data, state, acc, wrench_E=wE, wrench_L=wL))
    loads = sd.Loads(model)
    loads.tau = rng.normal(size=model.num_q)
    loads.F_B, loads.T_B = rng.normal(size=(2, 3))
    close(sd.reference.forward_dynamics(model, state, loads),
          sd.forward_dynamics(model, data, state, loads))
    poses = sd.reference.forward_kinematics(model, state)
    sd.forward_kinematics(model, data, state)
    for field in ["R_WL", "p_WL", "p_WE", "R_WE"]:
        close(getattr(poses, field), getattr(data, field))
    close(poses.p_WJ[1:], data.p_WJ[1:])  # row 0 unused in Data (R0 in Poses)
    close(poses.z_WJ[1:], data.z_WJ[1:])
    for k in range(model.num_endpoints):
        close(sd.reference.endpoint_jacobian(model, state, k),
              sd.endpoint_jacobian(model, data, state, k))
        close(sd.reference.generalized_jacobian(model, state, k),
              sd.generalized_jacobian(model, data, state, k))


def test_reference_refusals():
    model = sd.Model(sd.rrc7_parameters())
    state = sd.State(model)
    with pytest.raises(sd.InputError, match=r"reference::endpoint_jacobian"):
        sd.reference.endpoint_jacobian(model, state, 1)
    with pytest.raises(ValueError, match=r"reference.inverse_dynamics: acc: expected 13"):
        sd.reference.inverse_dynamics(model, state, np.zeros(7))
    bad = state.copy()
    bad.q_WB = [2.0, 0.0, 0.0, 0.0]
    with pytest.raises(sd.InputError, match=r"reference.inertia_matrix: state"):
        sd.reference.inertia_matrix(model, bad)
