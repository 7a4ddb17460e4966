"""Zero-copy read-only views of the workspace (Data.view): the same values as the copying
properties, the same memory from one call to the next (np.shares_memory), new values after the
next call writes the field, writes refused, and the Data kept alive by its views."""

import gc

import numpy as np
import pytest

import spacedyn as sd

FIELDS = ["HH", "J_m", "J_L", "J_F", "J_GJ", "J_GF", "J_G", "H_b", "H_bm", "Ht_w", "Ht_wphi",
          "tau", "tau_g", "acc", "f_base", "drift_E", "twist_WF", "accel_WF", "twist_WB",
          "p_WL", "p_WJ", "z_WJ", "p_WE", "p_WF", "v_WL", "w_WL", "vd_WL", "wd_WL", "R_WL",
          "R_WE", "R_WF"]


@pytest.fixture
def rrc7():
    model = sd.Model(sd.rrc7_parameters())
    state = sd.State(model)
    state.q = sd.rrc7_q_init1()
    state.qd = np.linspace(-0.3, 0.3, 7)
    state.w_WB = [0.01, -0.02, 0.03]
    return model, sd.Data(model), state


def fill(model, data, state):
    """Writes every field a view can show."""
    acc = np.linspace(-1.0, 1.0, 13)
    sd.forward_accelerations(model, data, state, acc)
    sd.inertia_matrix(model, data, state)
    sd.inverse_dynamics(model, data, state, acc)
    sd.gravity_compensation(model, data, state)
    sd.forward_dynamics(model, data, state, sd.Loads(model))
    sd.endpoint_jacobian(model, data, state, 0)
    sd.link_jacobian(model, data, state, 4)
    sd.generalized_jacobian(model, data, state, 0)
    sd.generalized_jacobian_drift(model, data, state, 0, np.ones(6))
    sd.reaction_inertia(model, data, state)
    sd.centroid_jacobian(model, data, state)
    sd.base_twist_from_momentum(model, data, state, state.qd, np.ones(6))


@pytest.mark.parametrize("field", FIELDS)
def test_view_equals_the_property(rrc7, field):
    model, data, state = rrc7
    fill(model, data, state)
    view = data.view(field)
    copy = getattr(data, field)
    assert view.shape == copy.shape and view.dtype == np.float64
    np.testing.assert_array_equal(view, copy)
    assert not view.flags.writeable and not np.shares_memory(view, copy)
    assert np.shares_memory(view, data.view(field)) or view.size == 0


def test_view_follows_the_next_call(rrc7):
    model, data, state = rrc7
    HH = data.view("HH")
    p_WL = data.view("p_WL")
    np.testing.assert_array_equal(HH, 0.0)
    first = sd.inertia_matrix(model, data, state)
    np.testing.assert_array_equal(HH, first)  # no new view taken
    other = state.copy()
    other.q = sd.rrc7_q_init2()
    second = sd.inertia_matrix(model, data, other)
    assert not np.array_equal(first, second)
    np.testing.assert_array_equal(HH, second)
    assert np.shares_memory(HH, data.view("HH"))
    sd.forward_kinematics(model, data, other)
    np.testing.assert_array_equal(p_WL, data.p_WL)
    np.testing.assert_array_equal(p_WL[0], other.p_WB)


def test_views_refuse_writes(rrc7):
    model, data, state = rrc7
    sd.inertia_matrix(model, data, state)
    view = data.view("HH")
    with pytest.raises(ValueError, match="read-only"):
        view[0, 0] = 1.0
    with pytest.raises(ValueError):
        view.flags.writeable = True
    rotations = data.view("R_WL")
    with pytest.raises(ValueError, match="read-only"):
        rotations[1] = np.eye(3)
    np.testing.assert_array_equal(view, data.HH)


def test_view_keeps_the_data_alive(rrc7):
    model, data, state = rrc7
    expected = sd.inertia_matrix(model, data, state)
    view = data.view("HH")
    jac = data.view("J_GJ")
    assert view.base is data or getattr(view.base, "base", None) is data
    del data
    gc.collect()
    np.testing.assert_array_equal(view, expected)
    assert jac.shape == (6, 7)
    del view, jac
    gc.collect()


def test_unknown_and_empty_views(rrc7):
    model, data, _ = rrc7
    with pytest.raises(ValueError, match="Data.view: no view of 'reaction_null_basis'"):
        data.view("reaction_null_basis")
    with pytest.raises(TypeError):
        data.view(None)
    empty = data.view("p_WF")  # rrc7 has no named frames
    assert empty.shape == (0, 3) and not empty.flags.writeable
