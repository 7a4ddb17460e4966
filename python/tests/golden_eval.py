"""`spacedyn eval` (apps/eval.cpp) through the Python API: the same calls in the same order on the
same inputs, so that its results can be compared with the tool's bit for bit."""

import json

import numpy as np

import spacedyn as sd

DEFAULT_TIME_STEP = 0.01
RK4_STEPS = 10


def load_model(golden, source):
    """The file's model with the file's gravity, as eval loads it."""
    parameters = sd.link_parameters_from_json(json.dumps({"model": golden["model"]}), source)
    if "gravity" in golden:
        parameters.gravity = golden["gravity"]
    return sd.Model(parameters)


def case_input(model, case_in):
    """(state, acc, loads) of a case's input (read_case_input)."""
    state = sd.State(model)
    state.p_WB = case_in["R0"]
    state.q_WB = sd.quaternion_from_rotation(case_in["A0"])
    state.v_WB = case_in["v0"]
    state.w_WB = case_in["w0"]
    state.q = case_in["q"]
    state.qd = case_in["qd"]
    loads = sd.Loads(model)
    loads.tau = case_in["tau"]
    loads.F_B = case_in["F0"]
    loads.T_B = case_in["T0"]
    wrench_E = loads.wrench_E
    for b in range(1, model.num_links + 1):
        k = model.endpoint_of_link(b)
        if k >= 0:
            wrench_E[:, k] = np.concatenate([case_in["Fe"][b - 1], case_in["Te"][b - 1]])
    loads.wrench_E = wrench_E
    if model.free_base:
        acc = np.concatenate([case_in["vd0"], case_in["wd0"], case_in["qdd"]])
    else:
        acc = np.array(case_in["qdd"], dtype=float)
    return state, acc, loads


def evaluate_case(model, data, state, acc, loads, d_time):
    """The golden output keys of one case, as nested lists (evaluate_case)."""
    out = {}
    sd.forward_accelerations(model, data, state, acc)
    out["AA"] = data.R_WL[1:].tolist()
    out["RR"] = data.p_WL[1:].tolist()
    out["vv"] = data.v_WL[1:].tolist()
    out["ww"] = data.w_WL[1:].tolist()
    out["vd"] = data.vd_WL[1:].tolist()
    out["wd"] = data.wd_WL[1:].tolist()
    POS_e, ORI_e = data.p_WE, data.R_WE
    out["HH"] = sd.inertia_matrix(model, data, state).tolist()
    endpoints = []
    for k, e in enumerate(model.endpoints):
        sd.forward_kinematics(model, data, state)
        Je = sd.endpoint_jacobian(model, data, state, k)
        GJ = sd.generalized_jacobian(model, data, state, k)
        endpoints.append({"link": e.link, "chain": list(e.chain), "POS_e": POS_e[k].tolist(),
                          "ORI_e": ORI_e[k].tolist(), "Je": Je.tolist(), "GJ": GJ.tolist()})
    out["endpoints"] = endpoints
    out["r_ne_bias"] = sd.inverse_dynamics(model, data, state, np.zeros(model.num_v)).tolist()
    out["r_ne"] = sd.inverse_dynamics(model, data, state, acc).tolist()
    out["f_dyn"] = sd.forward_dynamics_crba(model, data, state, loads).tolist()
    s = state.copy()
    for _ in range(RK4_STEPS):
        sd.rk4_step(model, data, s, loads, d_time)
    out["rk4_10_steps"] = {"d_time": d_time, "R0": s.p_WB.tolist(), "A0": s.R_WB.tolist(),
                           "v0": s.v_WB.tolist(), "w0": s.w_WB.tolist(), "q": s.q.tolist(),
                           "qd": s.qd.tolist()}
    return out


def evaluate(golden, source):
    """{"cases": [{"name", "output"}]} for every case of a golden file, one Data for all."""
    model = load_model(golden, source)
    data = sd.Data(model)
    file_d_time = golden.get("d_time", DEFAULT_TIME_STEP)
    cases = []
    for c in golden["cases"]:
        state, acc, loads = case_input(model, c["input"])
        output = evaluate_case(model, data, state, acc, loads, c.get("d_time", file_d_time))
        cases.append({"name": c["name"], "output": output})
    return {"cases": cases}
