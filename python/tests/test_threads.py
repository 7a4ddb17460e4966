"""The long calls release the GIL: Python threads running run_teleop, batch calls and
reproduce at once give the results of a serial run, byte for byte, and another thread runs
while they compute."""

import threading
import time

import numpy as np

import spacedyn as sd


def paper_runs():
    """(options, initial) of the six paper scenarios, their t_max cut to at most 2 s."""
    model = sd.Model(sd.rrc7_parameters())
    runs = []
    for s in sd.paper_scenarios():
        options = s.options
        options.t_max = min(options.t_max, 2.0)
        initial = sd.State(model)
        initial.q = sd.rrc7_q_init1() if s.configuration == 1 else sd.rrc7_q_init2()
        runs.append((options, initial))
    return model, runs


def run_threads(targets):
    threads = [threading.Thread(target=t) for t in targets]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def test_concurrent_run_teleop_equals_serial():
    model, runs = paper_runs()
    serial = [sd.run_teleop(model, o, x).to_csv() for o, x in runs]
    results = [None] * (2 * len(runs))

    def worker(i):
        def run():
            o, x = runs[i % len(runs)]
            results[i] = sd.run_teleop(model, o, x).to_csv()
        return run

    run_threads([worker(i) for i in range(len(results))])
    assert results == serial + serial


def test_concurrent_batch_equals_serial():
    model = sd.Model(sd.rrc7_parameters())
    rng = np.random.default_rng(7)
    states = []
    for _ in range(200):
        s = sd.State(model)
        s.q = rng.uniform(-2.0, 2.0, 7)
        s.qd = rng.uniform(-1.0, 1.0, 7)
        states.append(s)
    serial = sd.batch.inertia_matrix(model, states)
    results = [None] * 4

    def worker(i):
        def run():
            results[i] = sd.batch.inertia_matrix(model, states)
        return run

    run_threads([worker(i) for i in range(4)])
    for r in results:
        assert np.array_equal(r, serial)


def test_another_thread_runs_during_run_teleop(tmp_path):
    # while a long run computes, the main thread keeps running Python code: timestamps it takes
    # fall strictly inside the run (GIL held, none could)
    model, runs = paper_runs()
    options, initial = runs[1]  # SC pseudoinverse: runs to t_max
    options.t_max = 90.0
    span = {}

    def run():
        span["start"] = time.monotonic()
        sd.run_teleop(model, options, initial)
        span["end"] = time.monotonic()

    worker = threading.Thread(target=run)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    margin = 0.02
    assert span["end"] - span["start"] > 5 * margin
    inside = [t for t in stamps if span["start"] + margin < t < span["end"] - margin]
    assert inside, (span, len(stamps))
