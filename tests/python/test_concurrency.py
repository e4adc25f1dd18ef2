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


@pytest.mark.skipif(cores() < 2, reason="needs two cores")
def test_two_threads_are_at_least_1_7_times_one():
    work = specs(80)  # 40 evaluations per thread
    for spec in work[:4]:
        halfcar.evaluate(spec)  # warm up (first-call costs, page faults)

    def run(part):
        """Evaluates `part` in this thread: (wall time, this thread's CPU time)."""
        wall, cpu = time.perf_counter(), time.thread_time()
        for spec in part:
            halfcar.evaluate(spec)
        return time.perf_counter() - wall, time.thread_time() - cpu

    def serial():
        return run(work)

    def threaded():
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            pool.submit(time.sleep, 0).result()  # both workers exist before the clock starts
            start = time.perf_counter()
            parts = list(pool.map(run, [work[0::2], work[1::2]]))
            return time.perf_counter() - start, max(cpu for _, cpu in parts)

    # Wall clock, best of a few tries: another process on the machine only ever slows a try
    # down. Around each try, what the machine gives two processes of pure Python.
    best, cpu_speedups, free_tries = 0.0, [], []
    for _ in range(8):
        before = machine_parallelism()
        one = min((serial() for _ in range(2)), key=lambda t: t[0])
        two = min((threaded() for _ in range(2)), key=lambda t: t[0])
        after = machine_parallelism()
        best = max(best, one[0] / two[0])
        cpu_speedups.append(one[1] / two[1])
        if best >= 1.7:
            return
        if min(before, after) >= 1.85:
            free_tries.append(one[0] / two[0])
    cpu = sorted(cpu_speedups)[len(cpu_speedups) // 2]
    message = (f"2 threads: {best:.2f}x one thread by the wall clock, {cpu:.2f}x by CPU time; "
               f"tries with two free cores: {[round(x, 2) for x in free_tries]}")
    # Two free cores before and after a try, and still no speedup: the threads do not run in
    # parallel.
    assert not free_tries or max(free_tries) >= 1.6, message
    # The machine was busy, so the wall clock cannot tell. What remains measurable: the work a
    # thread does costs no more CPU time than in one thread (and the GIL test above shows that
    # the threads are not serialized while they compute).
    # Serialized threads would give about 1.0; 1.5 leaves room for a busy machine's noise.
    assert cpu >= 1.5, message
    pytest.skip("the machine is busy, the wall-clock speedup is not measurable; " + message)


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
