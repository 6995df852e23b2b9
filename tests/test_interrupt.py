"""Reliability at scale: Ctrl-C (SIGINT) interrupts every long call with KeyboardInterrupt and the
next call on the same grid still gives the right answer; a failed allocation is a MemoryError,
never an abort. Each case runs in a child interpreter. Nothing here asserts a tight time: the
signal-to-exception bound is generous (benchmarks/interrupt_latency.py measures the real one)."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

# The child starts `long` (a loop of long calls, so that the signal lands inside one), raises
# SIGINT from a thread 0.5 s later, and reports the delay and `check()` before and after. It
# installs Python's own SIGINT handler first: a pytest started as a background job (`cmd &`
# without job control) passes SIGINT down as ignored, and the call would then run to the end.
INTERRUPT_CHILD = """
import json, signal, threading, time
import numpy as np
import uavplan
signal.signal(signal.SIGINT, signal.default_int_handler)
{setup}
before = check()
fired = []
def fire():
    fired.append(time.perf_counter())
    signal.raise_signal(signal.SIGINT)
threading.Timer(0.5, fire).start()
try:
    for _ in range(100):
        {call}
    print(json.dumps({{"finished": True}}))
except KeyboardInterrupt:
    delay = time.perf_counter() - fired[0]
    print(json.dumps({{"delay": delay, "before": before, "after": check()}}))
"""

INTERRUPTIBLE = {
    "astar": (
        """
        grid = np.zeros((4000, 4000), bool); grid[2000, 1:] = True
        g = uavplan.OccupancyGrid(grid)
        def check():
            r = uavplan.astar(g, (1990, 3990), (2010, 3990))
            return [r.status, r.cost, r.path.tolist()]
        """,
        "uavplan.astar(g, (0, 3999), (3999, 3999), heuristic='zero')",
    ),
    "astar_many": (
        """
        g = uavplan.OccupancyGrid(np.zeros((1500, 1500), bool))
        def check():
            return [[r.status, r.cost] for r in uavplan.astar_many(g, [(0, 0), (5, 5)], [(9, 9), (5, 9)])]
        """,
        "uavplan.astar_many(g, [(0, 0)] * 16, [(1499, 1499)] * 16, heuristic='zero')",
    ),
    "shortest_path": (
        """
        rng = np.random.default_rng(1)
        grid = rng.random((2000, 2000)) < 0.3; grid[:2, :2] = grid[-2:, -2:] = False
        g = uavplan.OccupancyGrid(grid)
        def check():
            r = uavplan.shortest_path(g, (0, 0), (1, 1))
            return [r.status, r.cost, r.algorithm]
        """,
        "uavplan.shortest_path(g, (0, 0), (1999, 1999))",
    ),
    "time_parametrize": (
        """
        from uavplan.flight import Vehicle, time_parametrize
        quad = Vehicle(5.0, 2.0, 1.0, 1.0)
        a = np.linspace(0, 400 * np.pi, 400000)
        path = np.column_stack([50 * np.cos(a), 50 * np.sin(a), a])
        def check():
            return time_parametrize([[0, 0], [9, 0]], quad).duration
        """,
        "time_parametrize(path, quad, max_step=0.05)",
    ),
    "bezier": (
        # 1e5 waypoints on a spiral: every piece passes at once, and the curvature pass over the
        # pieces (unpolled, it took 33 s to answer Ctrl-C) dominates.
        """
        a = np.linspace(0, 40 * np.pi, 100000)
        r = 400 * a / (40 * np.pi)
        spiral = np.column_stack([500 + r * np.cos(a), 500 + r * np.sin(a)])
        g = uavplan.OccupancyGrid(np.zeros((1001, 1001), bool))
        def check():
            b = uavplan.methods.bezier(g, [[0, 0], [5, 9], [9, 0]])
            return [b.outcome, b.points.tolist()]
        """,
        "uavplan.methods.bezier(g, spiral)",
    ),
    "bspline": (
        # 3e6 waypoints zig-zagging over a free grid, one sample per segment (3.9 s to answer).
        """
        i = np.arange(3000000)
        zigzag = np.column_stack([i % 1000, 2 * (i // 1000) + i % 2]).astype(float)
        g = uavplan.OccupancyGrid(np.zeros((1000, 6000), bool))
        def check():
            s = uavplan.postprocess.bspline(g, [[0, 0], [9, 0], [9, 9]])
            return [s.points.tolist(), s.collision_free]
        """,
        "uavplan.postprocess.bspline(g, zigzag, samples_per_segment=1)",
    ),
    "prune_floyd": (
        """
        rng = np.random.default_rng(0)
        g = uavplan.OccupancyGrid(rng.random((400, 400)) < 0.02)
        steps = np.array([(1, 0), (-1, 0), (0, 1), (0, -1)])[rng.integers(0, 4, 100000)]
        path = np.clip(200 + np.cumsum(steps, axis=0), 0, 399).astype(float)
        def check():
            return uavplan.postprocess.prune_floyd(g, path[:300], radius=1.0).tolist()
        """,
        "uavplan.postprocess.prune_floyd(g, path, radius=1.0)",
    ),
    "aco": (
        """
        grid = np.zeros((200, 200, 50), bool); grid[100, :190, :] = True
        g = uavplan.OccupancyGrid(grid)
        def check():
            r = uavplan.methods.aco(g, (5, 5, 5), (20, 5, 5), ants=8, iterations=5, seed=3)
            return [r.status, r.length, r.path.tolist()]
        """,
        "uavplan.methods.aco(g, (5, 5, 5), (195, 5, 5), ants=64, iterations=10**5, max_steps=150)",
    ),
    "fusion": (
        """
        grid = np.zeros((1200, 1200), bool); grid[600, 20:] = True
        g = uavplan.OccupancyGrid(grid)
        f = uavplan.methods.fusion
        obstacles = [[f.MovingObstacle.bounce(radius=2.0, position=(300.0 + k, 600.0), velocity=(0.0, 1.0))]
                     for k in range(64)]
        def check():
            r = f.run_fusion(g, (10, 10), (40, 30), 2, seed=1)
            return [r.status, r.iterations, r.path.tolist()]
        """,
        "f.run_fusion_many(g, (10, 10), (1190, 1190), obstacles)",
    ),
}


def run_child(code: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout, check=False)


@pytest.mark.parametrize("name", list(INTERRUPTIBLE))
def test_sigint_interrupts_a_long_call_and_the_grid_stays_usable(name):
    setup, call = INTERRUPTIBLE[name]
    code = INTERRUPT_CHILD.format(setup=textwrap.dedent(setup), call=call)
    out = run_child(code)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert "delay" in report, f"{name}: the long call finished before the signal"
    print(f"{name}: KeyboardInterrupt {report['delay'] * 1e3:.0f} ms after SIGINT")
    assert report["delay"] < 2.0, report["delay"]
    assert report["after"] == report["before"]


def test_the_check_queries_are_right():
    """The answers compared before and after an interrupt are the right ones, not just equal."""
    import numpy as np
    import uavplan

    grid = np.zeros((4000, 4000), bool)
    grid[2000, 1:] = True
    r = uavplan.astar(grid, (1990, 3990), (2010, 3990))
    # Through the gap (2000, 0), entered and left straight (no corner cutting): twice the octile
    # way to (1999, 0), plus 2.
    assert r.cost == pytest.approx(2 * (3981 + 9 * 2**0.5) + 2)
    many = uavplan.astar_many(np.zeros((1500, 1500), bool), [(0, 0), (5, 5)], [(9, 9), (5, 9)])
    assert [m.cost for m in many] == [pytest.approx(9 * 2**0.5), 4.0]


# The child caps its address space at its current size + 256 MiB, then asks for more.
MEMORY_CHILD = """
import resource
import numpy as np
import uavplan
with open("/proc/self/status") as f:
    size = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
limit = size + 2**28
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
{body}
try:
    attempt()
except MemoryError as e:
    print("MemoryError:", e)
r = uavplan.astar(np.zeros((50, 50), bool), (0, 0), (49, 49))
print("after:", r.status, r.cost)
"""

ALLOCATIONS = {
    # A zero-stride view: a 3.6 billion cell shape in a few bytes of NumPy memory.
    "grid": ("def attempt():\n    uavplan.OccupancyGrid(np.broadcast_to(np.False_, (60000, 60000)))", "grid:"),
    "search": (
        (
            "g = uavplan.OccupancyGrid(np.broadcast_to(np.False_, (12000, 12000)))\n"
            # Dijkstra (no heuristic) reaches every cell: 144 million records, 1.3 GB.
            "def attempt():\n    uavplan.astar(g, (0, 0), (11999, 11999), heuristic='zero')"
        ),
        # Whichever of the node store and the open list grows past the cap first.
        ("search nodes:", "search open list:"),
    ),
    "inflate": (
        (
            # 64 MB of grid and 64 MB of flags fit under the cap; the distance transform does not.
            "g = uavplan.OccupancyGrid(np.broadcast_to(np.False_, (8000, 8000)))\n"
            "def attempt():\n    g.inflate(2.0)"
        ),
        "distance transform:",
    ),
}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
@pytest.mark.parametrize("site", list(ALLOCATIONS))
def test_a_failed_allocation_is_a_memory_error(site):
    body, names = ALLOCATIONS[site]
    out = run_child(MEMORY_CHILD.format(body=body))
    assert out.returncode == 0, f"child ended with {out.returncode}: {out.stderr}"
    lines = out.stdout.splitlines()
    names = names if isinstance(names, tuple) else (names,)
    assert lines[0].startswith(tuple("MemoryError: out of memory: " + n for n in names)), out.stdout
    assert "bytes" in lines[0]
    status, cost = lines[1].split()[1:]
    assert status == "found" and float(cost) == pytest.approx(49 * 2**0.5), out.stdout


# Issue 19, finding 3: a 30000^2 grid (900 MB of cells; np.zeros leaves the NumPy array's pages
# untouched, and it is freed before the cap) fits under the cap, the search does not. Every
# growing buffer of the search (open list, node pages, bit tables, path) is fallible, so each
# call prints MemoryError (or its result), never aborts; the grid and the child then still plan.
GROWTH_CHILD = """
import resource
import numpy as np
import uavplan
def size():
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
cells = np.zeros((30000, 30000), bool)
cells[15000, :29990] = True
g = uavplan.OccupancyGrid(cells)
del cells
def cap(extra):
    resource.setrlimit(resource.RLIMIT_AS, (size() + extra, resource.RLIM_INFINITY))
calls = {{
    "astar": lambda: uavplan.astar(g, (0, 0), (29999, 0)),
    "shortest_path": lambda: uavplan.shortest_path(g, (0, 0), (29999, 0)),
    "shortest_path_astar": lambda: uavplan.shortest_path(g, (0, 0), (29999, 0), algorithm="astar"),
}}
cap({extra})
for name, call in calls.items():
    try:
        r = call()
        print(name, r.status, r.cost)
    except MemoryError as e:
        print(name, "MemoryError:", e)
near = uavplan.astar(g, (0, 0), (10, 10))
small = uavplan.astar(np.zeros((50, 50), bool), (0, 0), (49, 49))
print("after:", near.status, near.cost, small.status, small.cost)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
@pytest.mark.parametrize("extra", [2**27, 2**28 + 2**27])
def test_the_search_buffers_growth_is_a_memory_error_not_an_abort(extra):
    """128 MiB over the grid: the bit tables (226 MB) and the searches fail; 384 MiB: the bit
    tables fit and the searches run into the cap (or finish)."""
    out = run_child(GROWTH_CHILD.format(extra=extra))
    assert out.returncode == 0, f"child ended with {out.returncode}: {out.stderr}"
    lines = out.stdout.splitlines()
    assert len(lines) == 4, out.stdout
    for line, name in zip(lines, ["astar", "shortest_path", "shortest_path_astar"]):
        head, _, rest = line.partition(" ")
        assert head == name, out.stdout
        if rest.startswith("MemoryError:"):
            assert rest.startswith("MemoryError: out of memory: ") and "bytes" in rest, out.stdout
        else:
            assert rest.split()[0] == "found", out.stdout
    assert "astar MemoryError:" in out.stdout, out.stdout
    after = lines[3].split()[1:]
    assert after[0] == "found" and float(after[1]) == pytest.approx(10 * 2**0.5)
    assert after[2] == "found" and float(after[3]) == pytest.approx(49 * 2**0.5)


def test_a_shape_beyond_the_cell_limit_is_a_value_error_naming_grid():
    import numpy as np
    import uavplan

    with pytest.raises(ValueError, match="^grid: shape .* too many cells"):
        uavplan.OccupancyGrid(np.broadcast_to(np.False_, (70000, 70000)))
