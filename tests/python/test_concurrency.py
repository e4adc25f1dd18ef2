"""The GIL is released inside the solver and no process-wide lock serializes calls, so threads
evaluate in parallel; results are plain picklable data, so dask.distributed ships them between
processes. Overlap is counted, not timed (the speedup itself is a benchmark:
bench/python_evaluate_bench.py --threads)."""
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


LONG_SWEEP_DESIGNS = 400


def long_sweep(name):
    """A study of LONG_SWEEP_DESIGNS seed-vehicle designs on one thread: one C++ call."""
    study = halfcar.load_spec(STUDIES / "seed_vehicle.json")
    study["name"] = name
    study["study"] = {"kind": "sweep", "threads": 1, "variables": [
        {"path": "/road/speed", "values": [5 + 0.05 * i for i in range(LONG_SWEEP_DESIGNS)]}]}
    return study


def test_a_second_thread_evaluates_throughout_a_long_call():
    # A second thread evaluates one design after another while the main thread's run_study
    # computes 400. Each of its evaluations runs Python (the spec in, the result out) and the
    # solver, so it can finish during the long call only if that call released the GIL and
    # holds no lock of the library's own. Counted between the call's start and its return:
    # - nothing held: of the order of 400 (one design each, the two threads sharing the cores;
    #   half of that when one core is shared by both);
    # - the GIL or a library lock held through the C++ part: at most the evaluation under way
    #   when the call began, plus those that fit into the call's own Python work (reading the
    #   study, building the DataFrames: a few designs' worth).
    # The bound, a tenth of the designs, lies between the two by a factor of five or more on
    # either side, whatever the number of cores and the load.
    study = long_sweep("overlap")
    done = threading.Event()
    finished = []

    def evaluate_meanwhile():
        while not done.is_set():
            halfcar.evaluate(SEED)
            finished.append(1)

    other = threading.Thread(target=evaluate_meanwhile)
    other.start()
    try:
        while not finished:
            time.sleep(0.001)  # the other thread is evaluating before the call
        before = len(finished)
        result = halfcar.run_study(study, progress=False)
        during = len(finished) - before
    finally:
        done.set()
        other.join()
    assert len(result.evaluations) == LONG_SWEEP_DESIGNS
    assert during >= LONG_SWEEP_DESIGNS // 10, (
        f"{during} evaluations finished in another thread while run_study computed "
        f"{LONG_SWEEP_DESIGNS} designs")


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
