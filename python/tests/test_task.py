"""Tasks of m directions from Python (docs/teleoperation.md "Tasks of m directions"): the task
matrix round-trips, a position-only task meets J_t qd = l det(J_t J_t') S_t against numpy's
own determinant, the non-redundant law refuses a redundant arm, the joint-rate limit scales the
rates, and a run starts at the commanded speed."""

import numpy as np
import pytest

import spacedyn as sd


def rrc7_at(configuration=1):
    model = sd.Model(sd.rrc7_parameters())
    state = sd.State(model)
    state.q = sd.rrc7_q_init1() if configuration == 1 else sd.rrc7_q_init2()
    return model, state


def test_task_from_directions_and_its_refusals():
    T = sd.task_from_directions("z,x,ry")
    assert T.shape == (3, 6)
    assert np.array_equal(T, np.eye(6)[[2, 0, 4]])
    for bad in ["", "x,x", "w", "x,,y"]:
        with pytest.raises(sd.InputError, match="task"):
            sd.task_from_directions(bad)
    options = sd.ControllerOptions()
    assert np.array_equal(options.task, np.eye(6))
    with pytest.raises(ValueError, match="1 to 6"):
        options.task = np.zeros((7, 6))
    options.task = np.zeros((2, 6))
    assert "controller.task (2 rows)" in sd.check_controller_options(options)


def test_position_task_meets_the_sc_identity():
    model, state = rrc7_at(2)
    data, cdata = sd.Data(model), sd.ControllerData(model)
    S = np.array([-1.0, 0.0, -1.0, 0.0, 0.0, 0.0]) / np.sqrt(2.0)
    for law in [sd.ControlLaw.ScPseudoinverse, sd.ControlLaw.ScNullSpace]:
        options = sd.ControllerOptions()
        options.law = law
        options.task = sd.task_from_directions("x,y,z")
        qd, status = sd.joint_rates(model, data, cdata, state, sd.Command(S, 0.3), options)
        assert status.ok()
        J = options.task @ sd.generalized_jacobian(model, data, state, 0)
        det = np.linalg.det(J @ J.T)
        np.testing.assert_allclose(J @ qd, 0.3 * det * S[:3], rtol=1e-10, atol=1e-14)
        assert status.det_JJt == pytest.approx(det, rel=1e-10)
        assert status.speed_ratio == pytest.approx(det, rel=1e-10)


def test_non_redundant_law_and_rate_limits():
    model, state = rrc7_at(1)
    data, cdata = sd.Data(model), sd.ControllerData(model)
    command = sd.Command(np.eye(6)[0], 1.0)
    options = sd.ControllerOptions()
    options.law = sd.ControlLaw.ScAdjugate
    qd, status = sd.joint_rates(model, data, cdata, state, command, options)
    assert status.code == sd.ControlCode.NotSquare and not qd.any()
    options.law = sd.ControlLaw.Pseudoinverse
    free, _ = sd.joint_rates(model, data, cdata, state, command, options)
    options.max_joint_rate = 0.5 * np.abs(free).max()
    limited, status = sd.joint_rates(model, data, cdata, state, command, options)
    assert status.rate_scale == pytest.approx(0.5)
    assert status.limited_joint == int(np.argmax(np.abs(free)))
    np.testing.assert_allclose(limited, 0.5 * free, rtol=1e-12, atol=1e-15)


def test_a_run_starts_at_the_commanded_speed():
    model, state = rrc7_at(1)
    options = sd.TeleopOptions()
    assert options.speed_scale == sd.SpeedScale.Initial
    options.command = sd.Command(np.array([-1.0, 0.0, -1.0, 0.0, 0.0, 0.0]) / np.sqrt(2.0), 0.05)
    options.t_max = 0.01
    result = sd.run_teleop(model, options, state)
    assert result.sample(0).speed_ratio == pytest.approx(1.0, rel=1e-12)
    assert result.travel[-1] == pytest.approx(0.05 * 0.01, rel=1e-3)
    options.speed_scale = sd.SpeedScale.Given
    paper = sd.run_teleop(model, options, state)
    assert paper.sample(0).speed_ratio < 0.1  # the paper's l det(J J')
