"""The GIL is released inside the solver and no process-wide lock serializes calls, so threads
evaluate in parallel (the speedup itself is measured by bench/python_evaluate_bench.py
--threads: on a shared virtual machine it depends on the host, and a timed test of it failed
when the host was busy); results are plain picklable data, so dask.distributed ships them
between processes."""
import concurrent.futures
import json
import pickle
import threading
import time

import pytest

import halfcar
from conftest import STUDIES, assert_same

SEED = json.loads((STUDIES / "seed_vehicle.json").read_text())


def specs(count):
    out = []
    for i in range(count):
        spec = json.loads(json.dumps(SEED))
        spec["road"]["speed"] = 10 + 20 * i / max(count - 1, 1)
        spec["control"]["preview_distance"] = 0.5 + (i % 7) * 0.5
        out.append(spec)
    return out


def long_sweep(name):
    """A study of 400 seed-vehicle designs on one thread: one C++ call of about 0.3-1 s."""
    study = halfcar.load_spec(STUDIES / "seed_vehicle.json")
    study["name"] = name
    study["study"] = {"kind": "sweep", "threads": 1, "variables": [
        {"path": "/road/speed", "values": [5 + 0.05 * i for i in range(400)]}]}
    return study


def test_the_gil_is_released_while_the_solver_runs():
    # A Python thread keeps counting while another thread is inside a long C++ call; with the
    # GIL held through the call it would not count at all (true on any number of cores).
    study = long_sweep("gil")
    done = threading.Event()
    ticks_during = []

    def count():
        while not done.is_set():
            ticks_during.append(time.perf_counter())

    counter = threading.Thread(target=count)
    start = time.perf_counter()
    counter.start()
    halfcar.run_study(study, progress=False)
    end = time.perf_counter()
    done.set()
    counter.join()
    inside = [t for t in ticks_during if start + 0.1 * (end - start) < t < end - 0.1 * (end - start)]
    assert end - start > 0.05
    assert len(inside) > 1000, f"{len(inside)} ticks while run_study ran {end - start:.2f} s"


def test_a_second_thread_evaluates_throughout_a_long_call():
    # Whatever the number of free cores: a lock held through a call (the GIL or one of the
    # library's own) would stop a second thread's evaluations for as long as the call
    # computes. Without one they go on all through it, the operating system sharing one core
    # between the threads if need be; the longest pause is then a scheduling slice, far below
    # what the long call takes alone.
    study = long_sweep("lock")
    begin = time.perf_counter()
    halfcar.run_study(study, progress=False)
    alone = time.perf_counter() - begin
    done = threading.Event()
    finished = []

    def evaluate_meanwhile():
        while not done.is_set():
            halfcar.evaluate(SEED)
            finished.append(time.perf_counter())

    other = threading.Thread(target=evaluate_meanwhile)
    other.start()
    while not finished:
        time.sleep(0.001)  # the other thread is evaluating before the long call starts
    start = time.perf_counter()
    halfcar.run_study(study, progress=False)
    end = time.perf_counter()
    done.set()
    other.join()
    marks = [start] + [t for t in finished if start < t < end] + [end]
    pause = max(b - a for a, b in zip(marks, marks[1:]))
    assert pause < 0.5 * alone, (
        f"no evaluation finished for {pause:.3f} s of a {end - start:.3f} s call "
        f"({len(marks) - 2} finished during it; the call alone takes {alone:.3f} s)")


def test_threads_give_the_same_results():
    work = specs(12)
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        threaded = list(pool.map(halfcar.evaluate, work))
    for spec, result in zip(work, threaded):
        assert_same(result, halfcar.evaluate(spec))


def test_results_are_plain_picklable_data():
    result = halfcar.evaluate(SEED)
    assert_same(pickle.loads(pickle.dumps(result)), result)
    assert json.loads(json.dumps(result)) == result
    error = pytest.raises(halfcar.SpecError, halfcar.evaluate, {"vehicle": 1}).value
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is halfcar.SpecError and str(back) == str(error) and back.path == error.path


def test_dask_local_cluster_maps_evaluate():
    distributed = pytest.importorskip("distributed")
    work = specs(8)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        futures = client.map(halfcar.evaluate, work)
        results = client.gather(futures)
        workers = {who for keys in client.who_has(futures).values() for who in keys}
    assert len(workers) == 2
    for spec, result in zip(work, results):
        assert_same(result, halfcar.evaluate(spec))
