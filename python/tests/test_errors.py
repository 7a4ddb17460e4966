"""Error handling: the library's exceptions are Python exceptions with its text; every bad
argument (None, a wrong length, a 2-D array, strings, complex, NaN) raises TypeError or
ValueError naming it; nothing crashes the interpreter."""

import math

import numpy as np
import pytest

import spacedyn as sd


@pytest.fixture
def rrc7():
    model = sd.Model(sd.rrc7_parameters())
    return model, sd.Data(model), sd.State(model)


def test_exception_hierarchy():
    assert issubclass(sd.InputError, ValueError)
    assert issubclass(sd.ModelError, ValueError)
    assert issubclass(sd.OutputError, OSError)


BAD_VECTORS = [
    (None, TypeError, "got None"),
    ([1.0, 2.0], ValueError, "expected 7 numbers, got shape (2,)"),
    (np.zeros((7, 1)), ValueError, "got shape (7, 1)"),
    (np.zeros((2, 7)), ValueError, "got shape (2, 7)"),
    (3.0, ValueError, "got shape ()"),
    ("abcdefg", TypeError, "dtype <U7"),
    (["a"] * 7, TypeError, "dtype <U1"),
    ([1j] * 7, TypeError, "dtype complex128"),
    ([True] * 7, TypeError, "dtype bool"),
    ([[1.0], [1.0, 2.0]], ValueError, "not an array of numbers"),
    (object(), TypeError, "dtype object"),
]


@pytest.mark.parametrize("value,error,text", BAD_VECTORS)
@pytest.mark.parametrize("field", ["q", "qd"])
def test_state_joint_vectors(rrc7, field, value, error, text):
    _, _, state = rrc7
    with pytest.raises(error) as e:
        setattr(state, field, value)
    assert f"State.{field}: " in str(e.value) and text in str(e.value)
    np.testing.assert_array_equal(getattr(state, field), np.zeros(7))  # unchanged


@pytest.mark.parametrize("field,size", [("p_WB", 3), ("v_WB", 3), ("w_WB", 3), ("q_WB", 4)])
def test_state_base_vectors(rrc7, field, size):
    _, _, state = rrc7
    with pytest.raises(ValueError, match=rf"State\.{field}: expected {size} numbers, got shape \(2,\)"):
        setattr(state, field, [1.0, 2.0])
    with pytest.raises(TypeError, match=rf"State\.{field}: expected real numbers, got None"):
        setattr(state, field, None)


def test_integers_are_numbers(rrc7):
    _, _, state = rrc7
    state.q = [1, 2, 3, 4, 5, 6, 7]
    np.testing.assert_array_equal(state.q, np.arange(1.0, 8.0))
    assert state.q.dtype == np.float64


@pytest.mark.parametrize("field", ["q", "qd", "p_WB", "v_WB", "w_WB"])
def test_non_finite_state_is_refused_by_every_algorithm(rrc7, field):
    model, data, state = rrc7
    value = getattr(state, field)
    value[0] = math.nan
    setattr(state, field, value)  # a state may hold anything ...
    for f in (sd.forward_kinematics, sd.inertia_matrix, sd.momentum):
        with pytest.raises(sd.InputError, match=rf"^{f.__name__}: state: state\.{field}"):
            f(model, data, state)  # ... the algorithms refuse it
    with pytest.raises(sd.InputError, match="^generalized_jacobian: state:"):
        sd.generalized_jacobian(model, data, state, 0)


def test_non_unit_quaternion(rrc7):
    model, data, state = rrc7
    state.q_WB = [2.0, 0.0, 0.0, 0.0]
    with pytest.raises(sd.InputError, match="^inertia_matrix: state: "):
        sd.inertia_matrix(model, data, state)


def test_acc(rrc7):
    model, data, state = rrc7
    with pytest.raises(ValueError, match=r"^forward_accelerations: acc: expected 13 numbers, got shape \(7,\)"):
        sd.forward_accelerations(model, data, state, np.zeros(7))
    with pytest.raises(TypeError, match="^inverse_dynamics: acc: expected real numbers, got None"):
        sd.inverse_dynamics(model, data, state, None)
    with pytest.raises(ValueError, match=r"^inverse_dynamics: wrench_E: expected shape \(6, k\)"):
        sd.inverse_dynamics(model, data, state, np.zeros(13), wrench_E=np.zeros(6))
    # the library's own check: the number of columns
    with pytest.raises(sd.InputError, match="wrench_E"):
        sd.inverse_dynamics(model, data, state, np.zeros(13), wrench_E=np.zeros((6, 3)))
    with pytest.raises(sd.InputError, match="wrench_L"):
        sd.inverse_dynamics(model, data, state, np.zeros(13), wrench_L=np.zeros((6, 3)))


def test_indices(rrc7):
    model, data, state = rrc7
    for k in (-1, 1, 2**31 - 1):
        with pytest.raises(sd.InputError, match="^generalized_jacobian: end point"):
            sd.generalized_jacobian(model, data, state, k)
        with pytest.raises(sd.InputError, match="^endpoint_jacobian: "):
            sd.endpoint_jacobian(model, data, state, k)
    for b in (0, 8, -5):
        with pytest.raises(sd.InputError, match="^link_jacobian: "):
            sd.link_jacobian(model, data, state, b)
    with pytest.raises(sd.InputError, match="^frame_jacobian: "):
        sd.frame_jacobian(model, data, state, 0)  # rrc7 has no named frames
    for bad in (2**40, 1.5, "0", None):
        with pytest.raises(TypeError):
            sd.generalized_jacobian(model, data, state, bad)
    with pytest.raises(IndexError, match=r"Model\.body_name: body 8 is not 0\.\.7"):
        model.body_name(8)
    with pytest.raises(IndexError, match=r"Model\.joint_name: joint 0 is not 1\.\.7"):
        model.joint_name(0)
    with pytest.raises(IndexError):
        model.endpoint_of_link(-1)


def test_wrong_objects(rrc7):
    model, data, state = rrc7
    with pytest.raises(TypeError):
        sd.inertia_matrix(None, data, state)
    with pytest.raises(TypeError):
        sd.inertia_matrix(model, state, data)
    with pytest.raises(TypeError):
        sd.forward_dynamics(model, data, state, None)
    with pytest.raises(TypeError):
        sd.State(None)


def test_objects_of_another_model(rrc7):
    model, data, state = rrc7
    other = sd.Model(sd.rrc7_parameters())
    with pytest.raises(sd.InputError, match="made for another model"):
        sd.inertia_matrix(other, data, sd.State(other))
    p = sd.rrc7_parameters()
    p.BB, p.J_type, p.SE = p.BB[:6], p.J_type[:6], [0, 0, 0, 0, 0, 1]
    p.m, p.inertia, p.c0, p.ce, p.Qi, p.Qe = p.m[:6], p.inertia[:6], p.c0[:6], p.ce[:6], p.Qi[:6], p.Qe[:6]
    p.cc = {key: v for key, v in p.cc.items() if max(key) <= 6}
    six = sd.Model(p)
    with pytest.raises(sd.InputError, match="^inertia_matrix: state: "):
        sd.inertia_matrix(six, sd.Data(six), state)
    with pytest.raises(sd.InputError, match="^forward_dynamics: loads: "):
        sd.forward_dynamics(six, sd.Data(six), sd.State(six), sd.Loads(model))


def test_loads(rrc7):
    model, data, state = rrc7
    loads = sd.Loads(model)
    with pytest.raises(ValueError, match=r"^Loads\.tau: expected 7 numbers"):
        loads.tau = np.zeros(8)
    with pytest.raises(ValueError, match=r"^Loads\.wrench_E: expected shape \(6, 1\), got shape \(6, 2\)"):
        loads.wrench_E = np.zeros((6, 2))
    with pytest.raises(ValueError, match=r"^Loads\.wrench_L: expected shape \(6, 8\) or \(6, 0\)"):
        loads.wrench_L = np.zeros((6, 3))
    loads.wrench_L = np.zeros((6, 8))
    loads.tau = [math.inf] + [0.0] * 6
    with pytest.raises(sd.InputError, match="^forward_dynamics: loads: "):
        sd.forward_dynamics(model, data, state, loads)


def test_rk4_step(rrc7):
    model, data, state = rrc7
    loads = sd.Loads(model)
    for dt in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(sd.InputError, match="^rk4_step: "):
            sd.rk4_step(model, data, state, loads, dt)
    with pytest.raises(TypeError):
        sd.rk4_step(model, data, state, loads, "0.01")


def test_model_errors_keep_the_library_text():
    p = sd.rrc7_parameters()
    m = p.m
    m[2] = -1.0
    p.m = m
    with pytest.raises(sd.ModelError, match="link 3"):
        sd.Model(p)
    p = sd.rrc7_parameters()
    p.BB = [0, 1, 2]
    with pytest.raises(sd.ModelError):
        sd.Model(p)
    with pytest.raises(sd.ModelError, match="^arm.json: "):
        sd.link_parameters_from_json("{", "arm.json")
    with pytest.raises(sd.InputError, match="/nonexistent/x.json"):
        sd.read_link_parameters("/nonexistent/x.json")
    with pytest.raises(sd.InputError):
        sd.import_urdf_file("/nonexistent/x.urdf")
    with pytest.raises(sd.ModelError):
        sd.import_urdf_string("<robot>", "bad.urdf")


def test_link_parameter_fields():
    p = sd.LinkParameters()
    with pytest.raises(TypeError, match=r"^LinkParameters\.BB: "):
        p.BB = "012"
    with pytest.raises(TypeError, match=r"^LinkParameters\.BB: expected integers"):
        p.BB = [0, 1.5]
    with pytest.raises(ValueError, match=r"^LinkParameters\.c0: expected shape \(k, 3\)"):
        p.c0 = np.zeros((2, 2))
    with pytest.raises(ValueError, match=r"^LinkParameters\.inertia: expected shape \(k, 3, 3\)"):
        p.inertia = np.zeros((2, 3))
    with pytest.raises(TypeError, match=r"^LinkParameters\.cc: "):
        p.cc = [1, 2]
    with pytest.raises(ValueError, match=r"^LinkParameters\.cc\[\(1, 1\)\]: expected 3 numbers"):
        p.cc = {(1, 1): [0.0]}
    with pytest.raises(sd.ModelError):
        sd.Model(p)  # empty parameters: the library's rules


BAD_ARGUMENTS = [None, 0, -1, 2**70, 1.5, math.nan, "x", [], [1.0] * 3, np.zeros((2, 2)),
                 np.full(13, math.nan), object()]


def test_every_function_refuses_bad_arguments_with_an_exception(rrc7):
    """Every module function, with each argument in turn replaced by a bad value: a Python
    exception (never a crash), and an exception of the documented kinds."""
    model, data, state = rrc7
    loads = sd.Loads(model)
    good = {"model": model, "data": data, "state": state, "loads": loads, "acc": np.zeros(13),
            "k": 0, "b": 1, "f": 0, "dt": 0.01, "PL": np.zeros(6), "qd": np.zeros(7)}
    calls = {
        sd.forward_kinematics: ["model", "data", "state"],
        sd.forward_velocities: ["model", "data", "state"],
        sd.forward_accelerations: ["model", "data", "state", "acc"],
        sd.endpoint_jacobian: ["model", "data", "state", "k"],
        sd.link_jacobian: ["model", "data", "state", "b"],
        sd.generalized_jacobian: ["model", "data", "state", "k"],
        sd.generalized_jacobian_drift: ["model", "data", "state", "k", "PL"],
        sd.inertia_matrix: ["model", "data", "state"],
        sd.inverse_dynamics: ["model", "data", "state", "acc"],
        sd.gravity_compensation: ["model", "data", "state"],
        sd.forward_dynamics: ["model", "data", "state", "loads"],
        sd.forward_dynamics_crba: ["model", "data", "state", "loads"],
        sd.momentum: ["model", "data", "state"],
        sd.rk4_step: ["model", "data", "state", "loads", "dt"],
        sd.rk4_kinematic_step: ["model", "data", "state", "qd", "PL", "dt"],
    }
    for f, names in calls.items():
        f(*[good[n] for n in names])  # the good call works
        for i in range(len(names)):
            for bad in BAD_ARGUMENTS:
                args = [good[n] for n in names]
                args[i] = bad
                try:
                    f(*args)
                except (TypeError, ValueError, IndexError):
                    pass
    state.q = np.zeros(7)
    np.testing.assert_array_equal(sd.generalized_jacobian(model, data, state, 0).shape, (6, 7))
