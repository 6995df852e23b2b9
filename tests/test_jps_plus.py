"""OccupancyGrid.precompute_jumps and JPS+ (shortest_path on a grid with the table): the
published MovingAI optima, A* and an independent Dijkstra on random and jump-stressing grids
under both corner rules, that the table is used only for the rule and the cells it was built
for (never stale), and the errors."""

import math
import subprocess
import sys

import numpy as np
import pytest
import uavplan
from hypothesis import given, note
from hypothesis import strategies as st
from pathcheck import grid_path_problem, path_cost, reference_cost
from test_movingai import BENCH_2D, OLD_GENERATION, load_2d, published_tolerance, result_problem
from test_shortest_path import SETTINGS, ends, random_grids, stress_grids

# The MovingAI maps with the scenarios run on each (None = all, else evenly spaced): the
# bundled small ones in full, the game and city maps of the warthog comparison sampled.
SAMPLED = {name: BENCH_2D[name][1] for name in BENCH_2D}


def prepared(grid, corner_cutting=False):
    g = uavplan.OccupancyGrid(grid)
    table = g.precompute_jumps(corner_cutting=corner_cutting)
    assert table.corner_cutting == corner_cutting
    return g


@pytest.mark.parametrize("name", BENCH_2D)
def test_published_optima_and_astar_costs(request, name):
    """Every sampled scenario: the published optimum (within its rounding) and A*'s cost (to
    1e-9), by a legal path whose steps sum to the cost."""
    grid, sample = load_2d(request, name, SAMPLED[name])
    g = prepared(grid)
    starts, goals = [s.start for _, s in sample], [s.goal for _, s in sample]
    plus = uavplan.shortest_path_many(g, starts, goals)
    astar = uavplan.astar_many(grid, starts, goals)
    failures = []
    for (index, s), r, a in zip(sample, plus, astar):
        problem = result_problem(grid, s, r, s.optimal, published_tolerance(s, name in OLD_GENERATION))
        if problem is None and abs(r.cost - a.cost) > 1e-9:
            problem = f"cost {r.cost!r}, A* {a.cost!r}"
        if problem is None and r.algorithm != "jps+":
            problem = f"ran {r.algorithm!r}"
        if problem:
            failures.append(f"scenario #{index} {s.start} -> {s.goal}: {problem}")
    assert not failures, f"{len(failures)} of {len(sample)} failed:\n" + "\n".join(failures[:20])


def check_against_dijkstra(grid, start, goal, corner_cutting):
    note(f"grid {grid.shape} {start} -> {goal} cc={corner_cutting}")
    g = prepared(grid, corner_cutting)
    try:
        want = uavplan.astar(grid, start, goal, corner_cutting=corner_cutting)
    except ValueError as e:
        with pytest.raises(ValueError) as got:
            uavplan.shortest_path(g, start, goal, corner_cutting=corner_cutting)
        assert str(got.value) == str(e)
        return
    r = uavplan.shortest_path(g, start, goal, corner_cutting=corner_cutting)
    assert r.algorithm == "jps+" and r.status == want.status
    expected = reference_cost(grid, start, goal, corner_cutting)
    if math.isinf(expected):
        assert r.status == "no_path" and len(r.path) == 0 and r.cost == math.inf
        return
    assert r.found and abs(r.cost - expected) <= 1e-9 and abs(r.cost - want.cost) <= 1e-9
    assert grid_path_problem(grid, r.path, start, goal, corner_cutting) is None
    assert abs(path_cost(r.path) - r.cost) <= 1e-9
    jumps = [tuple(p) for p in r.jump_points]
    assert set(jumps) <= {tuple(p) for p in r.path}
    assert jumps[0] == start and jumps[-1] == goal
    # Consecutive jump points lie on one line of moves (straight or diagonal).
    for a, b in zip(jumps, jumps[1:]):
        dx, dy = abs(b[0] - a[0]), abs(b[1] - a[1])
        assert dx == 0 or dy == 0 or dx == dy, (a, b)


@SETTINGS
@given(data=st.data(), corner_cutting=st.booleans())
def test_random_grids_match_dijkstra(data, corner_cutting):
    grid = data.draw(random_grids())
    check_against_dijkstra(grid, *ends(data.draw, grid), corner_cutting)


@SETTINGS
@given(data=st.data(), corner_cutting=st.booleans())
def test_stress_grids_match_dijkstra(data, corner_cutting):
    grid = data.draw(stress_grids())
    check_against_dijkstra(grid, *ends(data.draw, grid), corner_cutting)


def test_the_table_serves_its_own_rule_and_is_built_once():
    grid = np.zeros((40, 30), dtype=bool)
    grid[20, 2:] = True
    g = uavplan.OccupancyGrid(grid)
    assert uavplan.shortest_path(g, (0, 29), (39, 29)).algorithm == "jps"
    first = g.precompute_jumps()
    # 17 bytes per cell of the padded grid (the grid and its blocked border).
    assert first.bytes >= 42 * 32 * 17 and first.build_s >= 0.0
    again = g.precompute_jumps()
    assert (again.bytes, again.build_s) == (first.bytes, first.build_s)
    assert repr(first).startswith("JumpTable(corner_cutting=False")
    no_cut = uavplan.shortest_path(g, (0, 29), (39, 29))
    cut = uavplan.shortest_path(g, (0, 29), (39, 29), corner_cutting=True)
    assert (no_cut.algorithm, cut.algorithm) == ("jps+", "jps")
    g.precompute_jumps(corner_cutting=True)
    cut_plus = uavplan.shortest_path(g, (0, 29), (39, 29), corner_cutting=True)
    assert cut_plus.algorithm == "jps+" and cut_plus.cost == pytest.approx(cut.cost, abs=1e-9)
    # Around the wall's end (20, 2): the gap row y = 0..1 is left free.
    assert no_cut.cost == pytest.approx(reference_cost(grid, (0, 29), (39, 29), False), abs=1e-9)
    # A* asked for is A*; the table changes nothing else.
    assert uavplan.shortest_path(g, (0, 29), (39, 29), algorithm="astar").algorithm == "astar"
    assert uavplan.shortest_path(g, (0, 29), (39, 29), algorithm="jps").algorithm == "jps+"
    budget = uavplan.shortest_path(g, (0, 29), (39, 29), max_expansions=1)
    assert budget.status == "budget_exhausted" and budget.algorithm == "jps+"


def test_the_table_is_never_used_for_other_cells():
    """The grid's cells never change after it is built (the array is copied), and every grid
    with other cells (inflate, with a radius, another OccupancyGrid of the same array) is a grid
    of its own without the table."""
    cells = np.zeros((30, 30), dtype=bool)
    cells[10, :25] = True
    g = uavplan.OccupancyGrid(cells)
    g.precompute_jumps()
    cells[10, :] = True  # the source array changes; the grid does not
    r = uavplan.shortest_path(g, (0, 0), (29, 0))
    assert r.algorithm == "jps+" and r.found
    assert r.cost == pytest.approx(reference_cost(g.to_numpy(), (0, 0), (29, 0), False), abs=1e-9)
    assert not uavplan.shortest_path(uavplan.OccupancyGrid(cells), (0, 0), (29, 0)).found
    # The same storage shared: the table comes along.
    assert uavplan.shortest_path(uavplan.OccupancyGrid(g), (0, 0), (29, 0)).algorithm == "jps+"
    inflated = g.inflate(1.5)
    on_inflated = uavplan.shortest_path(inflated, (0, 0), (29, 0))
    want = reference_cost(inflated.to_numpy(), (0, 0), (29, 0), False)
    assert on_inflated.algorithm == "jps" and on_inflated.cost == pytest.approx(want, abs=1e-9)
    # The radius keeps the path off the border too: ends one cell inside it.
    plain = uavplan.shortest_path(g, (2, 2), (27, 2))
    with_radius = uavplan.shortest_path(g, (2, 2), (27, 2), radius=1.0)
    assert with_radius.algorithm == "jps" and with_radius.found and plain.algorithm == "jps+"
    assert with_radius.cost > plain.cost
    assert with_radius.cost == pytest.approx(uavplan.astar(g, (2, 2), (27, 2), radius=1.0).cost, abs=1e-9)


def test_errors_name_the_argument():
    g = uavplan.OccupancyGrid(np.zeros((5, 5), dtype=bool))
    with pytest.raises(TypeError, match="corner_cutting"):
        g.precompute_jumps(corner_cutting="yes")
    with pytest.raises(TypeError):
        g.precompute_jumps(True)  # keyword only
    with pytest.raises(ValueError, match="grid: precompute_jumps takes a 2D grid"):
        uavplan.OccupancyGrid(np.zeros((3, 3, 3), dtype=bool)).precompute_jumps()
    g.precompute_jumps()
    with pytest.raises(ValueError, match="goal: cell"):
        uavplan.shortest_path(uavplan.OccupancyGrid([[0, 1], [0, 0]]), (0, 0), (0, 1))
    with pytest.raises(IndexError, match="start"):
        uavplan.shortest_path(g, (5, 0), (0, 0))
    with pytest.raises(ValueError, match="max_expansions"):
        uavplan.shortest_path(g, (0, 0), (4, 4), max_expansions=0)


MEMORY_CHILD = """
import resource
import numpy as np
import uavplan
g = uavplan.OccupancyGrid(np.broadcast_to(np.False_, (12000, 12000)))
with open("/proc/self/status") as f:
    size = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
resource.setrlimit(resource.RLIMIT_AS, (size + 2**28, size + 2**28))
try:
    g.precompute_jumps()
except MemoryError as e:
    print("MemoryError:", e)
r = uavplan.shortest_path(g, (0, 0), (10, 10))
print("after:", r.algorithm, r.cost)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
def test_a_table_too_large_is_a_memory_error_and_the_grid_stays_usable():
    """144 million cells need 2.3 GB of table; 256 MiB are left."""
    out = subprocess.run([sys.executable, "-c", MEMORY_CHILD], capture_output=True, text=True, timeout=300, check=False)
    assert out.returncode == 0, out.stderr
    first, after = out.stdout.splitlines()
    assert first.startswith("MemoryError: out of memory: jump table: cannot allocate"), out.stdout
    assert after.split()[1] == "jps" and float(after.split()[2]) == pytest.approx(10 * 2**0.5)
