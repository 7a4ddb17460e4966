"""The README's C++ quick start, line by line in Python, and the numbers docs/models/rrc7.md
documents for its configuration (SpaceDyn's outputs for case q_init1_at_rest)."""

import numpy as np

import spacedyn as sd


def test_quick_start():
    model = sd.Model(sd.rrc7_parameters())  # validated, immutable
    data = sd.Data(model)                    # workspace: sized once, reused every call
    state = sd.State(model)                  # base at the origin with identity attitude, at rest
    state.q = sd.rrc7_q_init1()              # the paper's initial configuration 1 [rad]

    HH = sd.inertia_matrix(model, data, state)          # 13 x 13, acts on (v0, w0, qd)
    J = sd.generalized_jacobian(model, data, state, 0)  # 6 x 7, end point 0
    print(HH, "\n\n", J)

    assert HH.shape == (13, 13) and J.shape == (6, 7)
    assert HH.dtype == np.float64 and J.dtype == np.float64
    np.testing.assert_array_equal(HH, HH.T)
    assert np.all(np.linalg.eigvalsh(HH) > 0)
    np.testing.assert_allclose(HH[:3, :3], model.total_mass * np.eye(3), rtol=1e-14, atol=0)
    # docs/models/rrc7.md, "Cross-check values": det(J J') and the singular values of J_GJ
    assert abs(np.linalg.det(J @ J.T) - 2.80272e-2) < 5e-7
    np.testing.assert_allclose(np.linalg.svd(J, compute_uv=False),
                               [1.8855, 1.5195, 1.4135, 0.40312, 0.34912, 0.29374], atol=5e-5)
    # ... and the end point
    sd.forward_kinematics(model, data, state)
    np.testing.assert_allclose(data.p_WE[0], [0.50567, 2.65, 0.87453], atol=5e-6)
    np.testing.assert_allclose(data.R_WE[0], [[0, 0, 1], [0, -1, 0], [1, 0, 0]], atol=2e-16)


def test_results_are_new_arrays():
    model = sd.Model(sd.rrc7_parameters())
    data = sd.Data(model)
    state = sd.State(model)
    state.q = sd.rrc7_q_init1()
    J = sd.generalized_jacobian(model, data, state, 0)
    kept = J.copy()
    J[:] = 0.0  # the caller owns its array ...
    state.q = sd.rrc7_q_init2()
    sd.generalized_jacobian(model, data, state, 0)  # ... and a later call does not change it
    np.testing.assert_array_equal(J, 0.0)
    np.testing.assert_array_equal(sd.generalized_jacobian(model, data, state, 0), data.J_GJ)
    state.q = sd.rrc7_q_init1()
    np.testing.assert_array_equal(sd.generalized_jacobian(model, data, state, 0), kept)
    q = state.q
    q[0] = 1.0  # a property reads as a copy
    assert state.q[0] == 0.0
