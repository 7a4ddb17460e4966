"""Controllers and teleoperation from Python (docs/teleoperation.md): a paper scenario run by the
module writes the CSV `spacedyn teleop` writes, byte for byte; the trajectory arrays are that
CSV's columns; joint_rates meets its own definition (J_GJ qd = l S); bad options raise the C++
messages."""

import io
import subprocess

import numpy as np
import pytest

import spacedyn as sd


def scenario(name):
    return next(s for s in sd.paper_scenarios() if s.name == name)


def initial_state(model, configuration):
    state = sd.State(model)
    state.q = sd.rrc7_q_init1() if configuration == 1 else sd.rrc7_q_init2()
    return state


def cli_teleop(cli_path, tmp_path, args):
    out = tmp_path / "cli.csv"
    run = subprocess.run([cli_path, "teleop", *args, "--out", str(out)], capture_output=True,
                         timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    return out.read_bytes()


@pytest.mark.parametrize("name,law,t_max", [("fig1_pinv", "pinv", "1"),
                                            ("fig3_sc_nsm_q1", "sc_nsm", "0.5"),
                                            ("dls_q1", "dls", "1")])
def test_paper_scenario_csv_equals_the_tool(cli_path, tmp_path, name, law, t_max):
    s = scenario(name)
    assert sd.law_name(s.law) == law and s.configuration == 1
    options = s.options
    options.t_max = float(t_max)
    model = sd.Model(sd.rrc7_parameters())
    result = sd.run_teleop(model, options, initial_state(model, s.configuration))
    expected = cli_teleop(cli_path, tmp_path, ["--law", law, "--config", "1", "--t-max", t_max,
                                                "--d-ref", "0", "--l", "3"])
    assert result.to_csv().encode() == expected
    result.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == expected
    sd.write_trajectory_csv(result, str(tmp_path / "py2.csv"))
    assert (tmp_path / "py2.csv").read_bytes() == expected


def test_arrays_are_the_csv_columns(cli_path, tmp_path):
    model = sd.Model(sd.rrc7_parameters())
    options = scenario("fig1_pinv").options
    result = sd.run_teleop(model, options, initial_state(model, 1))
    assert result.reason == sd.StopReason.BlowUp  # the paper's Fig. 1: the rates blow up
    assert sd.stop_reason_name(result.reason) == "blow_up"
    table = np.genfromtxt(io.StringIO(result.to_csv()), delimiter=",", names=True)
    n = model.num_q
    k = len(result)
    assert k == len(table) and result.steps == k - 1
    assert np.array_equal(result.t, table["t"])
    assert np.array_equal(result.q, np.column_stack([table[f"q{i + 1}"] for i in range(n)]))
    assert np.array_equal(result.qd, np.column_stack([table[f"dq{i + 1}"] for i in range(n)]))
    assert np.array_equal(result.p_WE, np.column_stack([table["pe_x"], table["pe_y"],
                                                        table["pe_z"]]))
    for column in ("base_angle", "det_JJt", "sigma_min", "orientation_error",
                   "coupling_momentum", "travel", "path_deviation", "momentum_error"):
        assert np.array_equal(getattr(result, column), table[column]), column
    assert np.array_equal(result.p_WB, np.column_stack([table[c] for c in
                                                        ("base_x", "base_y", "base_z")]))
    assert np.array_equal(result.q_WB, np.column_stack([table[c] for c in
                                                        ("base_qw", "base_qx", "base_qy",
                                                         "base_qz")]))
    assert np.array_equal(result.sample(-1).p_WB, result.p_WB[-1])
    assert np.array_equal(result.sample(-1).q_WB, result.q_WB[-1])
    assert np.allclose(np.linalg.norm(result.q_WB, axis=1), 1.0, atol=1e-12)
    assert np.all(np.isnan(result.cTc))  # the pseudoinverse has no c
    assert result.w_WB.shape == (k, 3)
    assert np.all(result.code == int(sd.ControlCode.Ok))
    last = result.sample(-1)
    assert last.t == result.t[-1] and np.array_equal(last.q, result.q[-1])
    with pytest.raises(IndexError, match="out of range"):
        result.sample(k)


def test_stepping_equals_run_teleop():
    model = sd.Model(sd.rrc7_parameters())
    options = scenario("fig3_sc_nsm_q1").options
    options.t_max = 0.05
    initial = initial_state(model, 1)
    result = sd.run_teleop(model, options, initial)
    sim = sd.TeleopSimulation(model, options, initial)
    times, qs = [sim.sample.t], [sim.sample.q]
    reason = sd.StopReason.None_
    while reason == sd.StopReason.None_:
        reason = sim.step()
        times.append(sim.sample.t)
        qs.append(sim.sample.q)
    assert reason == result.reason == sd.StopReason.Time
    assert np.array_equal(np.array(times), result.t)
    assert np.array_equal(np.array(qs), result.q)
    assert np.array_equal(sim.state.q, result.q[-1])
    assert sim.options.controller.law == sd.ControlLaw.ScNullSpace
    # the null-space law reports c'c
    assert np.all(np.isfinite(result.cTc)) and np.all(result.cTc >= 0)


def test_joint_rates_meet_the_command():
    model = sd.Model(sd.rrc7_parameters())
    data, cdata = sd.Data(model), sd.ControllerData(model)
    state = initial_state(model, 1)
    command = sd.Command(np.array([-1.0, 0.0, -1.0, 0.0, 0.0, 0.0]) / np.sqrt(2.0), 3.0)
    options = sd.ControllerOptions()
    options.law = sd.ControlLaw.Pseudoinverse
    qd, status = sd.joint_rates(model, data, cdata, state, command, options)
    assert status.ok() and status.code == sd.ControlCode.Ok
    J = sd.generalized_jacobian(model, data, state, 0)
    np.testing.assert_allclose(J @ qd, command.l * command.S, atol=1e-12)
    sv = np.linalg.svd(J, compute_uv=False)
    assert status.sigma_min == pytest.approx(sv.min(), rel=1e-12)
    assert status.det_JJt == pytest.approx(np.linalg.det(J @ J.T), rel=1e-9)
    # from the Jacobian generalized_jacobian left in data, the SVD started cold again: the same
    cdata.reset()
    qd2, status2 = sd.joint_rates_from_jacobian(model, data, cdata, command, options)
    assert np.array_equal(qd, qd2) and status2.code == sd.ControlCode.Ok
    # SC pseudoinverse: qd = l J' adj(J J') S, i.e. J qd = l det(J J') S
    options.law = sd.ControlLaw.ScPseudoinverse
    qd3, status3 = sd.joint_rates(model, data, cdata, state, command, options)
    np.testing.assert_allclose(J @ qd3, command.l * status3.det_JJt * command.S, atol=1e-12)


def test_bad_values_give_the_library_messages():
    model = sd.Model(sd.rrc7_parameters())
    data, cdata = sd.Data(model), sd.ControllerData(model)
    state = initial_state(model, 1)
    # joint_rates never raises for values: a status says why the rates are zero
    qd, status = sd.joint_rates(model, data, cdata, state, sd.Command(np.zeros(6), 1.0),
                                sd.ControllerOptions())
    assert status.code == sd.ControlCode.BadCommand and not status.ok()
    assert np.array_equal(qd, np.zeros(7))
    bad = sd.ControllerOptions()
    bad.epsilon = 0.0
    _, status = sd.joint_rates(model, data, cdata, state, sd.Command(np.eye(6)[0], 1.0), bad)
    assert status.code == sd.ControlCode.BadOptions
    assert sd.check_controller_options(bad).startswith("controller.epsilon = 0: must be finite")
    # the simulation refuses invalid options with check_teleop_options' message
    options = scenario("fig1_pinv").options
    options.dt = float("nan")
    message = sd.check_teleop_options(options)
    assert message.startswith("dt = nan s: must be finite and positive")
    with pytest.raises(ValueError, match="^teleop: dt = nan s: must be finite and positive"):
        sd.run_teleop(model, options, state)
    with pytest.raises(sd.InputError, match="^teleop: dt = nan s"):
        sd.TeleopSimulation(model, options, state)
    options = scenario("fig1_pinv").options
    options.controller.endpoint = 3
    with pytest.raises(ValueError, match=r"^teleop: end point 3 does not exist \(model has 1\)"):
        sd.run_teleop(model, options, state)
    # an enum value out of range (pybind11 enums accept any int) is refused by the check
    options = scenario("fig1_pinv").options
    options.mode = sd.TeleopMode(5)
    with pytest.raises(ValueError, match="^teleop: mode = 5: must be Kinematic or Dynamic"):
        sd.run_teleop(model, options, state)
    options = scenario("fig1_pinv").options
    options.mode = sd.TeleopMode.Dynamic
    options.wrench_L = np.zeros((6, 3))
    with pytest.raises(ValueError, match="^teleop: wrench_L has 3 columns, model has 8 bodies"):
        sd.run_teleop(model, options, state)
    assert sd.law_name(sd.ControlLaw(99)) == "?"
    # shapes and names
    with pytest.raises(ValueError, match=r"^Command.S: expected 6 numbers, got shape \(5,\)"):
        sd.Command(np.zeros(5), 1.0)
    with pytest.raises(ValueError, match=r"^TeleopOptions.momentum: expected 6 numbers"):
        sd.TeleopOptions().momentum = [0.0, 0.0]
    with pytest.raises(ValueError, match=r"^TeleopOptions.wrench_L: expected shape \(6, k\)"):
        sd.TeleopOptions().wrench_L = np.zeros((5, 8))
    with pytest.raises(TypeError, match="^TeleopOptions.momentum: expected real numbers"):
        sd.TeleopOptions().momentum = ["a"] * 6
    with pytest.raises(ValueError, match="unknown law 'foo' .one of pinv, nsm"):
        sd.law_from_name("foo")
    assert sd.law_from_name("sc_nsm") == sd.ControlLaw.ScNullSpace
    with pytest.raises(TypeError):
        sd.run_teleop(model, None, state)
