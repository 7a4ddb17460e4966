"""spacedyn.batch: each batch call equals the one-state calls bit for bit, stacked along the
first axis; bad sequences and states are refused naming the argument."""

import numpy as np
import pytest

import spacedyn as sd


@pytest.fixture(name="setup")
def fixture_setup():
    model = sd.Model(sd.rrc7_parameters())
    rng = np.random.default_rng(11)
    states = []
    for _ in range(25):
        s = sd.State(model)
        s.q = rng.uniform(-2.0, 2.0, 7)
        s.qd = rng.uniform(-1.0, 1.0, 7)
        s.v_WB = rng.uniform(-0.1, 0.1, 3)
        s.w_WB = rng.uniform(-0.1, 0.1, 3)
        s.p_WB = rng.uniform(-1.0, 1.0, 3)
        s.q_WB = rng.normal(size=4)
        s.q_WB = s.q_WB / np.linalg.norm(s.q_WB)
        states.append(s)
    return model, sd.Data(model), states, rng


def test_equals_the_one_state_calls(setup):
    model, data, states, rng = setup
    k = len(states)
    H = sd.batch.inertia_matrix(model, states)
    assert H.shape == (k, 13, 13)
    assert np.array_equal(H, np.array([sd.inertia_matrix(model, data, s) for s in states]))
    acc = rng.normal(size=(k, 13))
    tau = sd.batch.inverse_dynamics(model, states, acc)
    assert np.array_equal(tau, np.array([sd.inverse_dynamics(model, data, s, a)
                                         for s, a in zip(states, acc)]))
    loads = sd.Loads(model)
    loads.tau = rng.normal(size=7)
    qdd = sd.batch.forward_dynamics(model, states, loads)
    assert np.array_equal(qdd, np.array([sd.forward_dynamics(model, data, s, loads)
                                         for s in states]))
    zero = sd.batch.forward_dynamics(model, tuple(states))
    assert np.array_equal(zero, np.array([sd.forward_dynamics(model, data, s, sd.Loads(model))
                                          for s in states]))
    J = sd.batch.generalized_jacobian(model, states, 0)
    assert J.shape == (k, 6, 7)
    assert np.array_equal(J, np.array([sd.generalized_jacobian(model, data, s, 0)
                                       for s in states]))
    p, R = sd.batch.endpoint_pose(model, states, 0)
    for i, s in enumerate(states):
        sd.forward_kinematics(model, data, s)
        assert np.array_equal(p[i], data.p_WE[0]) and np.array_equal(R[i], data.R_WE[0])
    # an independent check of the layout: H is symmetric, the inverse dynamics of the forward
    # dynamics' acceleration gives back the applied forces
    np.testing.assert_allclose(H, np.transpose(H, (0, 2, 1)), rtol=0, atol=1e-12 * abs(H).max())
    back = sd.batch.inverse_dynamics(model, states, qdd)
    np.testing.assert_allclose(back[:, 6:], np.tile(loads.tau, (k, 1)), atol=1e-9)
    np.testing.assert_allclose(back[:, :6], 0.0, atol=1e-9)


def test_empty_and_bad_input(setup):
    model, _, states, _ = setup
    assert sd.batch.inertia_matrix(model, []).shape == (0, 13, 13)
    assert sd.batch.endpoint_pose(model, [], 0)[1].shape == (0, 3, 3)
    with pytest.raises(TypeError, match="^batch.inertia_matrix: states: expected a sequence of "
                       "State, got NoneType"):
        sd.batch.inertia_matrix(model, None)
    with pytest.raises(TypeError, match=r"^batch.inertia_matrix: states\[1\]: expected a State, "
                       "got int"):
        sd.batch.inertia_matrix(model, [states[0], 3])
    bad = states[2].copy()
    bad.q_WB = [2.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"^batch.generalized_jacobian: states\[1\]: state.q_WB is not a unit "
                       "quaternion"):
        sd.batch.generalized_jacobian(model, [states[0], bad], 0)
    with pytest.raises(ValueError, match=r"^batch.inverse_dynamics: acc: expected shape "
                       r"\(2, 13\), got shape \(2, 12\)"):
        sd.batch.inverse_dynamics(model, states[:2], np.zeros((2, 12)))
    with pytest.raises(ValueError, match="^batch.endpoint_pose: k = 1 is not an end point"):
        sd.batch.endpoint_pose(model, states, 1)
    with pytest.raises(TypeError, match="^batch.forward_dynamics: loads: expected a Loads"):
        sd.batch.forward_dynamics(model, states, 3)
