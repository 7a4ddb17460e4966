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


def test_stacked_task_of_two_arms_against_numpy():
    """Two arm6 on a bus (the dual-arm assembly): the left tool along z, the right held still;
    J_t is stacked from two generalized_jacobian calls in numpy, and the SC identity holds."""
    from conftest import DATA_DIR

    model = sd.Model(sd.read_assembly_file(str(DATA_DIR / "assembly" / "dual_arm.json")).parameters)
    data, cdata = sd.Data(model), sd.ControllerData(model)
    state = sd.State(model)
    state.q = np.array([0.3, -0.8, 1.2, 0.4, -0.6, 0.2, -0.2, 0.7, -1.0, 0.5, 0.4, -0.3])
    T = sd.task_from_directions("x,y,z")
    options = sd.ControllerOptions()
    options.task = T
    options.stacked = [(1, T)]
    assert len(options.stacked) == 1 and options.stacked[0][0] == 1
    command = sd.Command(np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), 0.2)
    assert len(command.S_stacked) == 3 and not np.any(command.S_stacked[0])
    J = np.vstack([T @ sd.generalized_jacobian(model, data, state, k) for k in (0, 1)])
    St = np.concatenate([T @ command.S, np.zeros(3)])
    qd, status = sd.joint_rates(model, data, cdata, state, command, options)
    assert status.ok()
    det = np.linalg.det(J @ J.T)
    assert status.det_JJt == pytest.approx(det, rel=1e-9)
    np.testing.assert_allclose(J @ qd, 0.2 * det * St, atol=1e-12 * abs(det))
    # the right tool commanded too: both move by the same ratio
    command.S_stacked = [np.array([0.0, 0.6, 0.8, 0.0, 0.0, 0.0])]
    qd, status = sd.joint_rates(model, data, cdata, state, command, options)
    St[3:] = T @ command.S_stacked[0]
    np.testing.assert_allclose(J @ qd, 0.2 * det * St, atol=1e-12 * abs(det))
    # the refusals
    with pytest.raises(ValueError, match="at most 3"):
        options.stacked = [(1, T)] * 4
    with pytest.raises(TypeError, match="pair"):
        options.stacked = [1]
    with pytest.raises(ValueError, match="at most 3"):
        command.S_stacked = [np.zeros(6)] * 4
    options.stacked = [(0, T)]
    assert "already in the task" in sd.check_controller_options(options)
    options.task = np.eye(6)
    options.stacked = [(1, np.eye(6)), (2, sd.task_from_directions("z"))]
    assert "13 rows in all, at most 12" in sd.check_controller_options(options)
