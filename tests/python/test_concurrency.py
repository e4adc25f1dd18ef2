"""The GIL is released inside the solver: threads evaluate in parallel; results are plain
picklable data, so dask.distributed ships them between processes."""
import concurrent.futures
import json
import os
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


def cores():
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def _spin(_):
    start = time.perf_counter()
    sum(range(3_000_000))
    return time.perf_counter() - start


def machine_parallelism():
    """How much faster two processes finish two pieces of pure-Python work than one process
    finishes them: about 2 on an idle 2-core machine, less when other work takes a core."""
    import multiprocessing
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pool.map(_spin, range(2))  # start-up
        start = time.perf_counter()
        pool.map(_spin, range(2), chunksize=1)
        two = time.perf_counter() - start
    start = time.perf_counter()
    _spin(0), _spin(1)
    return (time.perf_counter() - start) / two


def test_the_gil_is_released_while_the_solver_runs():
    # A Python thread keeps counting while another thread is inside a long C++ call; with the
    # GIL held through the call it would not count at all (true on any number of cores).
    study = halfcar.load_spec(STUDIES / "seed_vehicle.json")
    study["name"] = "gil"
    study["study"] = {"kind": "sweep", "threads": 1, "variables": [
        {"path": "/road/speed", "values": [5 + 0.05 * i for i in range(400)]}]}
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


def test_a_second_thread_evaluates_while_the_first_is_inside_the_solver():
    # Whatever the number of free cores: if the solver held a process-wide lock through a
    # call, no evaluation in another thread could start and finish while that call ran.
    study = halfcar.load_spec(STUDIES / "seed_vehicle.json")
    study["name"] = "lock"
    study["study"] = {"kind": "sweep", "threads": 1, "variables": [
        {"path": "/road/speed", "values": [5 + 0.05 * i for i in range(400)]}]}
    done = threading.Event()
    calls = []

    def evaluate_meanwhile():
        while not done.is_set():
            begin = time.perf_counter()
            halfcar.evaluate(SEED)
            calls.append((begin, time.perf_counter()))

    other = threading.Thread(target=evaluate_meanwhile)
    other.start()
    while not calls:
        time.sleep(0.001)  # the other thread is evaluating before the long call starts
    start = time.perf_counter()
    halfcar.run_study(study, progress=False)
    end = time.perf_counter()
    done.set()
    other.join()
    inside = [c for c in calls if start < c[0] and c[1] < end]
    assert len(inside) >= 5, f"{len(inside)} evaluations while run_study ran {end - start:.2f} s"


@pytest.mark.skipif(cores() < 2, reason="needs two cores")
def test_two_threads_run_faster_than_one_where_two_processes_do():
    # The speedup itself is measured by bench/python_evaluate_bench.py --threads (1.7-2.0 x
    # with two free cores); here only its gross failure: threads serialized somewhere give
    # about 1.0 x even where two processes of pure Python run 1.4 x or more.
    work = specs(80)  # 40 evaluations per thread
    for spec in work[:4]:
        halfcar.evaluate(spec)  # warm up (first-call costs, page faults)

    def run(part):
        start = time.perf_counter()
        for spec in part:
            halfcar.evaluate(spec)
        return time.perf_counter() - start

    def threaded():
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            pool.submit(time.sleep, 0).result()  # both workers exist before the clock starts
            start = time.perf_counter()
            list(pool.map(run, [work[0::2], work[1::2]]))
            return time.perf_counter() - start

    # Best of a few tries: another process on the machine (or on the host of a virtual one)
    # only ever slows a try down. Thread CPU time cannot stand in for the wall clock: on a
    # virtual machine it grows by 1.2-1.6 x when the host is busy.
    telling, tries = [], []
    for _ in range(8):
        before = machine_parallelism()
        speedup = min(run(work) for _ in range(2)) / min(threaded() for _ in range(2))
        machine = min(before, machine_parallelism())
        if speedup >= 1.6:
            return
        tries.append((round(speedup, 2), round(machine, 2)))
        if machine >= 1.4:
            telling.append(speedup)
    message = f"(threads, processes) speedups over one: {tries}"
    assert not telling or max(telling) >= 1.3, message
    if not telling:
        pytest.skip("two processes never ran 1.4 x one; the speedup is not measurable: " + message)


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
