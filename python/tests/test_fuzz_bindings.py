"""Fuzz of the binding layer: every public function, constructor, method and property setter of
the module called with random arguments from a fixed seed — a valid value for some parameters
(chosen by parameter name) and bad values for others (wrong shapes, int/complex/object/str
dtypes, NaN and inf, None, empty and huge arrays, huge and negative indices, the Data of another
model). Each call must return or raise TypeError, ValueError (InputError, ModelError),
IndexError or OSError (OutputError); a crash kills the interpreter, so the calls run in a
subprocess too, whose death is reported with its seed and last call.

Run by hand: python3 test_fuzz_bindings.py SEED CALLS (in a scratch directory: calls that take
a path may write files there)."""

import inspect
import os
import re
import subprocess
import sys
import warnings

import numpy as np

import spacedyn as sd

ALLOWED = (TypeError, ValueError, IndexError, OSError)
# Too slow to fuzz (it runs six simulations and writes files); its errors are in test_reproduce.
SKIP = {"reproduce"}


def bad_values(rng):
    """A few thousand kinds of bad argument, drawn afresh each call."""
    n = int(rng.integers(0, 15))
    choices = [
        lambda: None,
        lambda: np.zeros(n),
        lambda: np.zeros((n, 3)),
        lambda: np.zeros((6, n)),
        lambda: np.zeros((n, 3, 3)),
        lambda: np.full(n, np.nan),
        lambda: np.full((6, n), np.inf),
        lambda: np.full(7, -np.inf),
        lambda: np.full((3, 3), np.nan),
        lambda: np.arange(n),  # int dtype: converted
        lambda: np.zeros(n, dtype=complex),
        lambda: np.zeros(n, dtype=object),
        lambda: np.array(["a"] * n),
        lambda: np.zeros(n, dtype=bool),
        lambda: np.empty((0,)),
        lambda: np.empty((0, 0)),
        lambda: np.zeros((1 << 20,)),  # huge
        lambda: np.zeros((2, 0, 1 << 30))[:, :, :1],  # empty with a huge declared stride
        lambda: np.zeros((13, 13))[::2, ::3],  # not contiguous
        lambda: [[1.0], [1.0, 2.0]],  # ragged
        lambda: "abc",
        lambda: "",
        lambda: b"\x00\xff",
        lambda: object(),
        lambda: float("nan"),
        lambda: float("inf"),
        lambda: -1,
        lambda: -(1 << 40),
        lambda: 1 << 31,
        lambda: 1 << 70,
        lambda: int(rng.integers(-3, 20)),
        lambda: 1e308,
        lambda: -0.0,
        lambda: True,
        lambda: [1.0] * n,
        lambda: {"a": 1},
        lambda: (1, 2),
        lambda: rng.normal(size=int(rng.integers(1, 8))) * 10.0 ** float(rng.integers(-300, 300)),
    ]
    return choices[int(rng.integers(len(choices)))]()


class Pool:
    """Valid objects of two models (rrc7, free base, and a fixed-base one with gravity), made
    once; each call gets fresh copies where it could change them."""

    def __init__(self, scratch):
        self.scratch = scratch
        p = sd.rrc7_parameters()
        fixed = sd.rrc7_parameters()
        fixed.base = sd.BaseType.Fixed
        fixed.gravity = [0.0, 0.0, -9.81]
        tool = sd.FrameParameters()
        tool.name, tool.body, tool.p_LF = "tool", 7, [0.0, 0.1, 0.2]
        fixed.frames = [tool]
        self.params = [p, fixed]
        self.models = [sd.Model(p), sd.Model(fixed)]
        self.imported = sd.import_urdf_string(sd.export_urdf(p), "rrc7.urdf")
        self.result = None
        self.urdf = os.path.join(scratch, "rrc7.urdf")
        sd.write_urdf_file(p, self.urdf)

    def state(self, model, rng):
        s = sd.State(model)
        s.q = rng.uniform(-2.0, 2.0, model.num_q)
        s.qd = rng.normal(size=model.num_q)
        return s

    def teleop_options(self, rng):
        o = sd.TeleopOptions()
        o.t_max = 0.02
        o.dt = 0.01
        o.command = sd.Command([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.1)
        choice = int(rng.integers(6))
        if choice == 1:
            o.dt = float("nan")
        elif choice == 2:
            o.controller.endpoint = int(rng.integers(-3, 4))
        elif choice == 3:
            o.mode = sd.TeleopMode.Dynamic
        elif choice == 4:
            o.record_every = int(rng.integers(-1, 2))
        return o

    def valid(self, parameter, model, rng):
        """A valid value for a parameter (name, bound class name), or None if there is none."""
        name, kind = parameter
        by_class = {
            "TeleopOptions": lambda: self.teleop_options(rng),
            "ControllerOptions": sd.ControllerOptions,
            "ModelOptions": sd.ModelOptions,
            "UrdfExportOptions": lambda: sd.UrdfExportOptions("r", ["tip"]),
            "LinkParameters": lambda: self.params[int(rng.integers(2))],
            "TeleopResult": lambda: self.result,
        }
        if kind in by_class:
            return by_class[kind]()
        s = self.state(model, rng)
        index = int(rng.integers(-1, 3))
        path = os.path.join(self.scratch, "out" + str(int(rng.integers(3))))
        table = {
            "model": lambda: model,
            "data": lambda: sd.Data(model),
            "cdata": lambda: sd.ControllerData(model),
            "state": lambda: s,
            "initial": lambda: s,
            "states": lambda: [s, self.state(model, rng)],
            "loads": lambda: sd.Loads(model),
            "acc": lambda: rng.normal(size=(2, model.num_v) if rng.random() < 0.3 else model.num_v),
            "qd": lambda: rng.normal(size=model.num_q),
            "PL": lambda: rng.normal(size=6),
            "k": lambda: index,
            "b": lambda: int(rng.integers(-1, 9)),
            "f": lambda: index,
            "i": lambda: int(rng.integers(-1, 9)),
            "dt": lambda: float(rng.choice([0.01, 0.0, -1.0])),
            "wrench_E": lambda: rng.normal(size=(6, model.num_endpoints)),
            "wrench_L": lambda: rng.normal(size=(6, model.num_links + 1)),
            "parameters": lambda: self.params[int(rng.integers(2))],
            "host": lambda: self.params[0],
            "arm": lambda: self.params[1],
            "mount": lambda: sd.Mount(),
            "options": lambda: self.teleop_options(rng),
            "command": lambda: sd.Command(rng.normal(size=6), 0.1),
            "law": lambda: sd.ControlLaw.ScNullSpace,
            "path": lambda: path if rng.random() < 0.7 else self.urdf,
            "name": lambda: str(rng.choice(["HH", "link3", "sc_nsm", "p_WL", "tool", ""])),
            "names": lambda: ["link3"],
            "urdf_import": lambda: self.imported,
            "assumptions": lambda: sd.Rrc7Assumptions(),
            "result": lambda: self.result,
            "text": lambda: sd.link_parameters_to_json(self.params[0]),
            "xml": lambda: sd.export_urdf(self.params[0]),
            "m0": lambda: 100.0,
            "R": lambda: np.eye(3),
            "R_WL": lambda: np.eye(3),
            "q": lambda: np.array([1.0, 0.0, 0.0, 0.0]),
            "reason": lambda: sd.StopReason.Time,
        }
        if name in table:
            return table[name]()
        if name.startswith(("p_", "F_", "T_", "I_")) or name in ("gravity",):
            return rng.normal(size=3) if not name.startswith("I_") else np.eye(3)
        return None


def parameters(fn):
    """Parameter names from a pybind11 docstring's first signature line."""
    doc = (getattr(fn, "__doc__", None) or "").strip()
    lines = doc.splitlines()
    if "Overloaded function." in doc:  # the last overload (the most arguments)
        lines = [line.split(". ", 1)[-1] for line in lines if re.match(r"\d+\. ", line)][-1:]
    if not lines:
        return []
    m = re.match(r"[\w.]+\((.*?)\)\s*(->|$)", lines[0])
    if not m:
        return []
    names = []
    for part in re.split(r",\s*(?![^\[]*\])", m.group(1)):
        name, _, kind = part.partition(":")
        name = name.strip()
        if name and name != "self":
            # the bound class a parameter takes (spacedyn._spacedyn.X or Optional[...X]), if any
            bound = re.search(r"spacedyn\._spacedyn\.(\w+)", kind)
            names.append((name, bound.group(1) if bound else ""))
    return names


def targets():
    """(label, callable-maker) for every public function, class, method and property."""
    out = []
    for space, prefix in ((sd, "sd."), (sd.batch, "sd.batch."), (sd.reference, "sd.reference.")):
        for name in sorted(dir(space)):
            if name.startswith("_") or name in SKIP:
                continue
            obj = getattr(space, name)
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue
            if inspect.ismodule(obj) or isinstance(obj, str):
                continue
            out.append((prefix + name, obj))
    return out


def instance(pool, cls, model, rng):
    """A valid instance of a bound class, or None."""
    makers = {
        sd.Model: lambda: model,
        sd.Data: lambda: sd.Data(model),
        sd.State: lambda: pool.state(model, rng),
        sd.Loads: lambda: sd.Loads(model),
        sd.ControllerData: lambda: sd.ControllerData(model),
        sd.LinkParameters: lambda: sd.rrc7_parameters(),
        sd.TeleopOptions: lambda: pool.teleop_options(rng),
        sd.TeleopSimulation: lambda: sd.TeleopSimulation(
            pool.models[0], pool.teleop_options(np.random.default_rng(0)), pool.state(
                pool.models[0], rng)),
        sd.TeleopResult: lambda: pool.result,
        sd.UrdfImport: lambda: pool.imported,
    }
    if cls in makers:
        return makers[cls]()
    try:
        return cls()
    except TypeError:
        return None


def one_call(pool, label, obj, rng):
    """Makes one random call of target `obj`; returns its description."""
    model = pool.models[int(rng.integers(2))]

    def argument(name):
        if rng.random() < 0.75:
            value = pool.valid(name, model, rng)
            if value is not None:
                return value
        if rng.random() < 0.1:  # the right kind of object for the other model
            return pool.valid(name, pool.models[0] if model is pool.models[1] else pool.models[1],
                              rng)
        return bad_values(rng)

    if inspect.isclass(obj):
        kind = int(rng.integers(3))
        try:
            self = instance(pool, obj, model, rng)
        except ALLOWED:
            self = None
        if kind == 0 or self is None:  # the constructor
            names = parameters(obj.__init__)
            args = [argument(n) for n in names[: int(rng.integers(len(names) + 2))]]
            return f"{label}({len(args)} args)", lambda: obj(*args)
        members = [m for m in sorted(dir(obj)) if not m.startswith("_")]
        if not members:
            return f"{label}()", lambda: obj()
        member = members[int(rng.integers(len(members)))]
        attr = inspect.getattr_static(obj, member)
        if isinstance(attr, property):
            value = argument((member, "")) if rng.random() < 0.3 else bad_values(rng)
            if attr.fset is None or kind == 1:
                return f"{label}.{member} (get)", lambda: getattr(self, member)
            return f"{label}.{member} = {type(value).__name__}", lambda: setattr(self, member,
                                                                               value)
        method = getattr(self, member)
        if not callable(method):
            return f"{label}.{member}", lambda: method
        names = parameters(method)
        args = [argument(n) for n in names]
        if rng.random() < 0.2:
            args = args[: int(rng.integers(len(args) + 1))] + [bad_values(rng)]
        return f"{label}.{member}({len(args)} args)", lambda: method(*args)
    names = parameters(obj)
    args = [argument(n) for n in names]
    if rng.random() < 0.15:  # a wrong argument count
        args = args[: int(rng.integers(len(args) + 1))] + [bad_values(rng)] * int(rng.integers(2))
    return f"{label}({', '.join(n for n, _ in names)}) with {len(args)} args", lambda: obj(*args)


def run(seed, calls, scratch, log=None):
    """Makes `calls` random calls; returns the number that succeeded. Raises AssertionError
    naming the call if one raises an exception outside ALLOWED."""
    rng = np.random.default_rng(seed)
    pool = Pool(scratch)
    pool.result = sd.run_teleop(pool.models[0], pool.teleop_options(np.random.default_rng(0)),
                                pool.state(pool.models[0], rng))
    everything = targets()
    succeeded = 0
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numpy's, from converting odd values
        for count in range(calls):
            label, obj = everything[int(rng.integers(len(everything)))]
            description, call = one_call(pool, label, obj, rng)
            if log is not None:
                log.write(f"{count}: {description}\n")
                log.flush()
            try:
                call()
                succeeded += 1
            except ALLOWED:
                pass
            except Exception as e:  # noqa: BLE001 - the test's point
                raise AssertionError(
                    f"seed {seed}, call {count}: {description} raised {type(e).__name__}: {e}"
                ) from e
    return succeeded


def test_every_target_is_reachable():
    labels = {label for label, _ in targets()}
    for name in ("sd.inertia_matrix", "sd.Data", "sd.batch.inertia_matrix",
                 "sd.reference.inertia_matrix", "sd.reaction_null_space", "sd.TeleopSimulation"):
        assert name in labels
    assert parameters(sd.inertia_matrix) == [("model", "Model"), ("data", "Data"),
                                             ("state", "State")]
    assert [n for n, _ in parameters(sd.generalized_jacobian_drift)] == ["model", "data", "state",
                                                                        "k", "PL"]
    assert parameters(sd.Data.__init__) == [("model", "Model")]
    assert parameters(sd.Model.__init__)[1] == ("options", "ModelOptions")
    assert [n for n, _ in parameters(sd.JointLimits.__init__)] == ["lower", "upper", "effort",
                                                                  "velocity"]


def test_fuzz_in_process(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a random str taken as a path writes here
    succeeded = run(20, 2500, str(tmp_path))
    assert 250 < succeeded < 2250  # both successes and refusals happen


def test_fuzz_in_subprocess(tmp_path):
    seed, calls = 21, 2500
    package = os.path.dirname(os.path.dirname(os.path.abspath(sd.__file__)))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([package, os.environ.get("PYTHONPATH", "")]))
    run_ = subprocess.run([sys.executable, os.path.abspath(__file__), str(seed), str(calls)],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
                          check=False)
    last = run_.stdout.strip().splitlines()[-1:] or ["(none)"]
    assert run_.returncode == 0, (
        f"fuzz subprocess seed {seed} died with status {run_.returncode}, last call "
        f"{last[0]}:\n{run_.stderr[-3000:]}")
    assert "succeeded" in last[0]


if __name__ == "__main__":
    seed_, calls_ = int(sys.argv[1]), int(sys.argv[2])
    ok = run(seed_, calls_, os.getcwd(), log=sys.stdout)
    print(f"{calls_} calls, {ok} succeeded")
    sys.stdout.flush()
