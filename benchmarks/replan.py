"""Replanning benchmark (issue 22): uavplan.Replanner (D* Lite) per replan against A* and JPS
from scratch on the same known map, and against PythonRobotics' D* Lite on its own scenario.

Not a test. One flight into the unknown per map (free-space assumption, a sensor of range R
cells revealing the true cells, one move per step, a replan after every reveal that changed the
map), flown by the Replanner; at every replan A* (uavplan.astar) and JPS (uavplan.shortest_path,
algorithm="jps") plan from scratch on the identical known map from the identical position, so
the three are compared on the same sequence of queries. Times: each planner's own (Rust,
result.elapsed_s / Replanner.stats), and for D* Lite also the wall time of the Python calls
update() + plan(). A* and JPS get the known OccupancyGrid built for them (not timed).

    python benchmarks/replan.py            # MovingAI sample, depot, 3D terrain, PythonRobotics
    python benchmarks/replan.py --quick    # fewer maps
"""
from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import math
import sys
import time
from pathlib import Path

import numpy as np

import uavplan
from uavplan.experiments.unknown import reveal, reveal_offsets
from uavplan.maps import load_movingai, load_movingai_scenarios, movingai_dir, paper_3d, paper_3d_queries

HERE = Path(__file__).resolve().parent


def shadowed_flight(truth, start, goal, sensor_range):
    """The Replanner's flight, with A* and JPS from scratch at every replan; per-replan records."""
    known = np.zeros_like(truth)
    offsets = reveal_offsets(sensor_range, truth.ndim)
    position = tuple(start)
    rp = uavplan.Replanner(known, position, goal)
    rows = []
    path = None
    steps = 0
    while position != tuple(goal) and steps < 4 * truth.size:
        changed = reveal(known, truth, position, offsets)
        if len(changed) or path is None:
            clock = time.perf_counter()
            rp.update(changed, truth[tuple(changed.T)])
            r = rp.plan()
            wall = time.perf_counter() - clock
            grid = uavplan.OccupancyGrid(known)
            a = uavplan.astar(grid, position, goal)
            j = uavplan.shortest_path(grid, position, goal, algorithm="jps")
            assert r.status == a.status == j.status, (r.status, a.status, j.status)
            if r.found:
                assert abs(r.cost - a.cost) <= 1e-9 * a.cost and abs(r.cost - j.cost) <= 1e-9 * j.cost
            rows.append({
                "first": path is None, "d_exp": rp.stats.last_expanded, "d_s": rp.stats.last_elapsed_s, "d_wall": wall,
                "a_exp": a.expanded, "a_s": a.elapsed_s, "j_exp": j.expanded, "j_s": j.elapsed_s,
            })
            if not r.found:
                break
            path = np.asarray(r.path)
        position = tuple(int(v) for v in path[1])
        path = path[1:]
        rp.move_to(position)
        steps += 1
    return rows, steps, position == tuple(goal)


def summary(label, shape, sensor_range, rows, steps, reached):
    replans = [r for r in rows if not r["first"]] or rows

    def mean(key):
        return float(np.mean([r[key] for r in replans]))

    def p99(key):
        return float(np.percentile([r[key] for r in replans], 99))

    def total(key):
        return float(np.sum([r[key] for r in rows]))

    return {
        "map": label, "shape": "x".join(map(str, shape)), "range": sensor_range, "steps": steps, "reached": reached,
        "replans": len(rows),
        "d_exp": mean("d_exp"), "a_exp": mean("a_exp"), "j_exp": mean("j_exp"),
        "d_ms": 1e3 * mean("d_s"), "d_wall_ms": 1e3 * mean("d_wall"), "a_ms": 1e3 * mean("a_s"), "j_ms": 1e3 * mean("j_s"),
        "d_p99_ms": 1e3 * p99("d_s"), "d_wall_p99_ms": 1e3 * p99("d_wall"),
        "d_total_s": total("d_s"), "a_total_s": total("a_s"), "j_total_s": total("j_s"),
    }


def pythonrobotics():
    """PythonRobotics' demo (70 x 70 cells, walls, a large reroute revealed at step 4) flown by its
    D* Lite and by uavplan.Replanner with the same moves (8-connected, corner cutting: its cost
    checks only the target cell); per-replan times (the initial plan and the reroute)."""
    path = HERE / "third_party" / "d_star_lite.py"
    spec = importlib.util.spec_from_file_location("pr_d_star_lite", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.show_animation = False
    ox, oy = [], []
    for i in range(-10, 60):
        ox.append(i), oy.append(-10.0)
    for i in range(-10, 60):
        ox.append(60.0), oy.append(i)
    for i in range(-10, 61):
        ox.append(i), oy.append(60.0)
    for i in range(-10, 61):
        ox.append(-10.0), oy.append(i)
    for i in range(-10, 40):
        ox.append(20.0), oy.append(i)
    for i in range(0, 40):
        ox.append(40.0), oy.append(60.0 - i)
    spoofed = [(x, 20) for x in range(0, 21)] + [(0, y) for y in range(0, 20)]
    start, goal = (10, 10), (50, 50)
    d = mod.DStarLite(ox, oy)
    shift = (d.x_min_world, d.y_min_world)
    grid = np.zeros((d.x_max, d.y_max), dtype=bool)
    for x, y in zip(ox, oy):
        i, j = int(x) - shift[0], int(y) - shift[1]
        if 0 <= i < grid.shape[0] and 0 <= j < grid.shape[1]:
            grid[i, j] = True
    s = (start[0] - shift[0], start[1] - shift[1])
    g = (goal[0] - shift[0], goal[1] - shift[1])
    times_pr, times_up = [], []
    with contextlib.redirect_stdout(io.StringIO()):
        clock = time.perf_counter()
        d.initialize(mod.Node(*start), mod.Node(*goal))
        d.compute_shortest_path()
        times_pr.append(time.perf_counter() - clock)
    clock = time.perf_counter()
    rp = uavplan.Replanner(grid, s, g, corner_cutting=True)
    first = rp.plan()
    times_up.append(time.perf_counter() - clock)
    last = d.start
    position = s
    path = np.asarray(first.path)
    for step in range(1, 4):
        d.start = min(d.succ(d.start), key=lambda sp: d.c(d.start, sp) + d.g[sp.x][sp.y])
        position = tuple(int(v) for v in path[1])
        path = path[1:]
        rp.move_to(position)
    cells = [(x - shift[0], y - shift[1]) for x, y in spoofed]
    with contextlib.redirect_stdout(io.StringIO()):
        clock = time.perf_counter()
        d.km += d.h(last)
        for cx, cy in cells:
            u = mod.Node(cx, cy)
            if mod.compare_coordinates(u, d.start):
                continue
            d.detected_obstacles_xy.add((cx, cy))
            d.rhs[u.x][u.y] = math.inf
            d.g[u.x][u.y] = math.inf
            d.update_vertex(u)
        d.compute_shortest_path()
        times_pr.append(time.perf_counter() - clock)
    clock = time.perf_counter()
    rp.update([c for c in cells if c != position], True)
    second = rp.plan()
    times_up.append(time.perf_counter() - clock)
    assert first.found and second.found
    return times_pr, times_up


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default=str(HERE / "results" / "replan.md"))
    args = parser.parse_args()
    directory = movingai_dir()
    flights = []
    names = ("room-64-64-8", "Berlin_1_256") if args.quick else ("room-64-64-8", "Berlin_1_256", "den312d", "brc202d", "Milan_1_1024")
    if directory is not None:
        for name in names:
            p = Path(directory) / "2d" / f"{name}.map"
            scen_file = sorted(p.parent.glob(f"{name}*.scen"))[0]
            scen = max(load_movingai_scenarios(scen_file), key=lambda s: s.optimal)
            flights.append((name, load_movingai(p), scen.start, scen.goal))
    size = 64 if args.quick else 128
    q = paper_3d_queries(size)
    flights.append((f"paper terrain 1 ({size}^3)", paper_3d(1, size=size).to_numpy(), q.start, q.goal))
    ranges = (10,) if args.quick else (10, 20)
    results = []
    for label, truth, s, g in flights:
        for r in ranges:
            print(f"{label} R={r} ...", file=sys.stderr, flush=True)
            rows, steps, reached = shadowed_flight(truth, tuple(s), tuple(g), r)
            results.append(summary(label, truth.shape, r, rows, steps, reached))
    lines = [
        "# Replanning (issue 22): D* Lite against A* and JPS from scratch, per replan",
        "",
        f"`python benchmarks/replan.py{' --quick' if args.quick else ''}`; uavplan {uavplan.__version__}, "
        "2 shared cores. The same flight, at every replan all three plan on the same known map from the same cell "
        "(costs checked equal). Expanded and times are means per replan (the first plan on the empty map left out); "
        "D* Lite (Rust) is Replanner.stats, wall is update()+plan() from Python.",
        "",
        "| Map | Size | R | Steps | Replans | Exp D* | Exp A* | Exp JPS | A*/D* exp | ms D* | ms D* wall | ms A* | ms JPS "
        "| A*/D* time | p99 D* ms | p99 D* wall ms | total D* s | total JPS s | JPS/D* total |",
        "|" + "---|" * 19,
    ]
    for x in results:
        lines.append(
            f"| {x['map']} | {x['shape']} | {x['range']} | {x['steps']} | {x['replans']} | {x['d_exp']:.0f} | "
            f"{x['a_exp']:.0f} | {x['j_exp']:.0f} | {x['a_exp'] / max(x['d_exp'], 1):.1f} | {x['d_ms']:.3f} | "
            f"{x['d_wall_ms']:.3f} | {x['a_ms']:.3f} | {x['j_ms']:.3f} | {x['a_ms'] / x['d_ms']:.1f} | "
            f"{x['d_p99_ms']:.3f} | {x['d_wall_p99_ms']:.3f} | {x['d_total_s']:.3f} | {x['j_total_s']:.3f} | "
            f"{x['j_total_s'] / x['d_total_s']:.2f} |"
        )
    print("PythonRobotics ...", file=sys.stderr, flush=True)
    pr, up = pythonrobotics()
    lines += [
        "",
        "## Against PythonRobotics' D* Lite (its demo: 70 x 70, the large reroute revealed at step 4)",
        "",
        "benchmarks/third_party/d_star_lite.py, vendored unchanged; uavplan with corner_cutting=True (its cost "
        "checks only the entered cell). Wall time of each replan in seconds.",
        "",
        "| Replan | PythonRobotics (s) | uavplan (s) | ratio |",
        "|---|---|---|---|",
    ]
    for k, (a, b) in enumerate(zip(pr, up)):
        lines.append(f"| {'initial' if k == 0 else 'reroute'} | {a:.4f} | {b:.6f} | {a / b:.0f} |")
    text = "\n".join(lines) + "\n"
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
