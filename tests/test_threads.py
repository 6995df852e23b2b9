"""Concurrency: parallel and concurrent queries give the serial answers, and searches release the
interpreter. No test here measures time."""

import math
import sys
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import uavplan
from pathcheck import assert_valid_grid_path, reference_cost


def random_problem(shape, density, queries, seed):
    """A random grid and `queries` start/goal pairs on free cells."""
    rng = np.random.default_rng(seed)
    grid = rng.random(shape) < density
    free = np.argwhere(~grid)
    picks = rng.choice(len(free), size=(queries, 2))
    starts = [tuple(int(v) for v in free[i]) for i in picks[:, 0]]
    goals = [tuple(int(v) for v in free[j]) for j in picks[:, 1]]
    return grid, starts, goals


def key(r):
    """Everything a result holds except its timing and memory figures."""
    return (
        r.status,
        r.cost,
        r.path.tolist(),
        r.path.dtype,
        r.expanded,
        r.generated,
        r.length,
        r.turning_angle_deg,
        r.fallback_used,
    )


def test_astar_many_equals_astar_calls():
    grid, starts, goals = random_problem((64, 64), 0.3, 50, seed=1)
    g = uavplan.OccupancyGrid(grid)
    for options in [
        {},
        {"corner_cutting": True},
        {"weight": 2.5},
        {"heuristic": "zero"},
        {"max_expansions": 40},
    ]:
        many = uavplan.astar_many(g, starts, goals, **options)
        single = [uavplan.astar(g, s, t, **options) for s, t in zip(starts, goals)]
        assert len(many) == len(starts)
        assert [key(r) for r in many] == [key(r) for r in single], options
        assert {r.status for r in many} >= {"found"}
    # And against plain arrays (no shared workspaces), with an independent optimum.
    many = uavplan.astar_many(grid, starts, goals)
    statuses = {r.status for r in many}
    assert statuses == {"found", "no_path"}, statuses  # the problem exercises both outcomes
    for r, s, t in zip(many, starts, goals):
        optimum = reference_cost(grid, s, t)
        assert r.found == math.isfinite(optimum)
        if r.found:
            assert r.cost == pytest.approx(optimum, abs=1e-9)
            assert_valid_grid_path(grid, r.path, s, t)


def test_astar_many_3d_equals_astar_calls():
    grid, starts, goals = random_problem((16, 14, 12), 0.25, 30, seed=2)
    many = uavplan.astar_many(grid, starts, goals, corner_cutting=True)
    single = [uavplan.astar(grid, s, t, corner_cutting=True) for s, t in zip(starts, goals)]
    assert [key(r) for r in many] == [key(r) for r in single]


def test_astar_many_empty_and_repeated():
    grid, starts, goals = random_problem((20, 20), 0.2, 3, seed=3)
    assert uavplan.astar_many(grid, [], []) == []
    repeated = uavplan.astar_many(grid, starts[:1] * 40, goals[:1] * 40)
    assert len({repr(key(r)) for r in repeated}) == 1


def test_concurrent_astar_on_one_shared_grid():
    grid, starts, goals = random_problem((96, 96), 0.3, 80, seed=4)
    g = uavplan.OccupancyGrid(grid)
    serial = [key(uavplan.astar(g, s, t)) for s, t in zip(starts, goals)]
    serial_cc = [key(uavplan.astar(g, s, t, corner_cutting=True)) for s, t in zip(starts, goals)]

    def run(i):
        cc = i % 2 == 1  # both corner rules at once: the grid caches one move table for each
        return i, key(uavplan.astar(g, starts[i // 2], goals[i // 2], corner_cutting=cc))

    with ThreadPoolExecutor(max_workers=4) as pool:
        results = dict(pool.map(run, range(2 * len(starts))))
    assert [results[2 * i] for i in range(len(starts))] == serial
    assert [results[2 * i + 1] for i in range(len(starts))] == serial_cc


def test_concurrent_astar_on_different_grids():
    problems = [
        random_problem(shape, 0.25, 20, seed=10 + k)
        for k, shape in enumerate([(50, 40), (33, 61), (12, 11, 10), (40, 40)])
    ]
    grids = [uavplan.OccupancyGrid(p[0]) for p in problems]
    serial = [
        [key(uavplan.astar(g, s, t)) for s, t in zip(p[1], p[2])] for g, p in zip(grids, problems)
    ]

    def run(job):
        k, i = job
        return key(uavplan.astar(grids[k], problems[k][1][i], problems[k][2][i]))

    # Interleave the grids so that the four threads are on different grids at the same time.
    jobs = [(k, i) for i in range(20) for k in range(4)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        got = list(pool.map(run, jobs))
    for (k, i), result in zip(jobs, got):
        assert result == serial[k][i], (k, i)


def test_concurrent_astar_many_calls():
    grid, starts, goals = random_problem((64, 64), 0.25, 24, seed=5)
    g = uavplan.OccupancyGrid(grid)
    want = [key(r) for r in uavplan.astar_many(g, starts, goals)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        got = list(
            pool.map(lambda _: [key(r) for r in uavplan.astar_many(g, starts, goals)], range(8))
        )
    assert all(x == want for x in got)


def progress_during(work):
    """How many times a Python thread got to count before, during and after `work()`, and the
    result of `work()`.

    The switch interval is raised so far that the interpreter never preempts the main thread: the
    counting thread (which blocks briefly between counts, handing the interpreter back) can then
    only run while the main thread has released the interpreter itself. Counts taken while `work`
    is in progress therefore prove that `work` released it.
    """
    phase = ["before"]
    counts = {"before": 0, "during": 0, "after": 0}
    started, stop = threading.Event(), threading.Event()

    def count():
        started.set()
        while not stop.is_set():
            counts[phase[0]] += 1
            stop.wait(0.001)

    old_interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    counter = threading.Thread(target=count, daemon=True)
    try:
        counter.start()
        started.wait()
        phase[0] = "during"
        result = work()
        phase[0] = "after"
    finally:
        stop.set()
        sys.setswitchinterval(old_interval)
        counter.join()
    return counts, result


def test_progress_during_detects_a_held_interpreter():
    """The probe itself: pure Python work and a C loop that keeps the interpreter let the counting
    thread make no progress at all; a blocking call does."""
    if not getattr(sys, "_is_gil_enabled", lambda: True)():
        pytest.skip("free-threaded build: there is no interpreter lock to hold")

    def python_loop():
        total = 0
        for i in range(2_000_000):
            total += i
        return total

    assert progress_during(python_loop)[0]["during"] == 0
    assert progress_during(lambda: sum(range(20_000_000)))[0]["during"] == 0
    assert progress_during(lambda: threading.Event().wait(0.2))[0]["during"] > 0


def test_astar_many_releases_the_interpreter():
    grid, starts, goals = random_problem((512, 512), 0.25, 30, seed=6)
    g = uavplan.OccupancyGrid(grid)
    counts, results = progress_during(
        lambda: uavplan.astar_many(g, starts, goals, heuristic="zero")
    )
    assert len(results) == 30 and any(r.found for r in results)
    assert sum(r.expanded for r in results) > 1_000_000
    assert counts["during"] > 0, counts


def test_astar_releases_the_interpreter():
    grid = np.zeros((700, 700), dtype=bool)
    grid[350, 1:] = True  # one long wall: Dijkstra floods the grid
    g = uavplan.OccupancyGrid(grid)
    counts, r = progress_during(lambda: uavplan.astar(g, (0, 699), (699, 699), heuristic="zero"))
    assert r.found and r.expanded > 100_000
    assert counts["during"] > 0, counts


@pytest.mark.parametrize("call", ["prune_floyd", "aco", "inflate"])
def test_interruptible_calls_release_the_interpreter(call):
    """Calls that poll for Ctrl-C take the interpreter back only for a moment per poll."""
    rng = np.random.default_rng(7)
    if call == "prune_floyd":
        grid = rng.random((300, 300)) < 0.02
        steps = np.array([(1, 0), (-1, 0), (0, 1), (0, -1)])[rng.integers(0, 4, 20000)]
        path = np.clip(150 + np.cumsum(steps, axis=0), 0, 299).astype(float)
        counts, out = progress_during(lambda: uavplan.postprocess.prune_floyd(grid, path, radius=1.0))
        assert len(out) >= 2
    elif call == "aco":
        grid = np.zeros((60, 60, 20), dtype=bool)
        grid[30, :55, :] = True
        counts, out = progress_during(
            lambda: uavplan.methods.aco(grid, (5, 5, 5), (55, 5, 5), ants=32, iterations=40, seed=1)
        )
        assert out.iterations == 40
    else:
        g = uavplan.OccupancyGrid(np.zeros((200, 200, 200), dtype=bool))
        counts, out = progress_during(lambda: g.inflate(2.0))
        assert out.shape == (200, 200, 200)
    assert counts["during"] > 0, counts
