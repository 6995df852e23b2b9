#!/usr/bin/env python3
"""Time uavplan's cost grids against the weighted grid peers, side by side in one run (issue 20).

Maps: random N² grids (N = 2048, 4096), integer costs 1-9, 20 % of the cells blocked (inf),
float32, 8-connected with corner cutting (every peer cuts corners: pyastar2d, tcod's SimpleGraph,
scikit-image's fully connected MCP and dijkstra3d move into any free neighbour). The query runs
from near one corner to near the opposite one.

* One call from the NumPy array, set-up included (uavplan builds its CostGrid, tcod its graph,
  scikit-image its MCP), and the same query repeated on a prepared grid (uavplan's CostGrid with
  its kept search memory). uavplan runs ``shortest_path`` (``"auto"``) with ``"mean"`` against
  scikit-image's ``route_through_array(geometric=True)`` (the same model: equal costs checked) and
  with ``"enter"`` against tcod (integer costs times edge costs 1000 / 1414: the enter model) and
  against pyastar2d and dijkstra3d, which solve an easier problem: a diagonal costs what a
  straight move costs.
* ``cost_to_go`` from the start over the whole grid against ``MCP_Geometric.find_costs`` (the same
  "mean" model: equal values checked on every cell) and tcod's ``dijkstra2d`` (its distances count
  the cells entered going *away* from the root, uavplan's towards the source, so only the time
  compares).
* 3D: a 256³ volume, the same costs, 26-connected "enter" between opposite corners against
  dijkstra3d (which prices a move by the entered voxel alone, no length factor).
* The occupancy search must not have slowed down: ``uavplan.astar`` on a random 1024² grid
  (20 %), the sum of the best of 5 per query over 12 queries, for the record.

Targets (issue 20): one call >= 5x faster than pyastar2d and >= 20x faster than scikit-image and
tcod; cost_to_go >= 5x faster than find_costs and tcod's Dijkstra with equal values; 3D faster than
dijkstra3d. Results go to benchmarks/results/costs[-quick].{json,md}.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np
import uavplan

sys.path.insert(0, str(Path(__file__).resolve().parent))
from peers import run_meta, to_json  # noqa: E402
from shortest_path import best as timed  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"


def cost_map(shape: tuple[int, ...], seed: int) -> tuple[np.ndarray, tuple, tuple]:
    """Costs 1-9 (float32), 20 % inf, and free cells near opposite corners."""
    rng = np.random.default_rng(seed)
    costs = rng.integers(1, 10, shape).astype(np.float32)
    costs[rng.random(shape) < 0.2] = np.inf
    start, goal = (2,) * len(shape), tuple(n - 3 for n in shape)
    costs[start] = costs[goal] = 1.0
    return costs, start, goal


def path_cost(costs: np.ndarray, path: np.ndarray, model: str) -> float:
    """The model's cost of a cell path, with true step lengths."""
    path = np.asarray(path, dtype=np.int64)  # dijkstra3d returns unsigned cells
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    c = costs[tuple(path.T)].astype(np.float64)
    return float((steps * ((c[:-1] + c[1:]) / 2 if model == "mean" else c[1:])).sum())


def ratio(slow: float, fast: float) -> float:
    return slow / fast if fast > 0 else math.inf


def paths_2d(costs: np.ndarray, start: tuple, goal: tuple, repeats: int) -> dict:
    """One path query: uavplan (one call, prepared) against each peer's one call."""
    row: dict[str, Any] = {"map": f"random {costs.shape[0]}² costs 1-9, 20 % inf", "start": start, "goal": goal}
    for model in ("mean", "enter"):
        oneshot, r = timed(
            lambda: uavplan.shortest_path(uavplan.CostGrid(costs, model=model), start, goal, corner_cutting=True), repeats
        )
        grid = uavplan.CostGrid(costs, model=model)
        uavplan.shortest_path(grid, start, goal, corner_cutting=True)
        prepared, rp = timed(lambda: uavplan.shortest_path(grid, start, goal, corner_cutting=True), repeats)
        assert r.found and rp.cost == r.cost
        row[f"uavplan_{model}"] = {
            "oneshot_s": oneshot, "prepared_s": prepared, "cost": r.cost, "expanded": r.expanded,
            "algorithm": r.algorithm,
        }
    try:
        import pyastar2d

        seconds, path = timed(lambda: pyastar2d.astar_path(costs, start, goal, allow_diagonal=True), repeats)
        row["pyastar2d"] = {"oneshot_s": seconds, "enter_cost_of_its_path": path_cost(costs, path, "enter")}
    except ImportError as exc:
        print(f"pyastar2d not installed ({exc})", file=sys.stderr)
    try:
        from skimage.graph import route_through_array

        seconds, (path, cost) = timed(
            lambda: route_through_array(costs, start, goal, fully_connected=True, geometric=True), 1
        )
        row["skimage"] = {"oneshot_s": seconds, "cost": float(cost)}
        row["skimage"]["cost_equal"] = math.isclose(float(cost), row["uavplan_mean"]["cost"], rel_tol=1e-6)
    except ImportError as exc:
        print(f"scikit-image not installed ({exc})", file=sys.stderr)
    try:
        import tcod.path

        def tcod_path() -> tuple[np.ndarray, float]:
            cost = np.where(np.isinf(costs), 0, costs).astype(np.int32)
            graph = tcod.path.SimpleGraph(cost=cost, cardinal=1000, diagonal=1414)
            pf = tcod.path.Pathfinder(graph)
            pf.add_root(start)
            path = pf.path_to(goal)
            return path, float(pf.distance[goal]) / 1000

        seconds, (path, cost) = timed(tcod_path, 1)
        row["tcod"] = {"oneshot_s": seconds, "cost": cost}
        row["tcod"]["cost_within_rounding"] = math.isclose(cost, row["uavplan_enter"]["cost"], rel_tol=1e-3)
    except ImportError as exc:
        print(f"tcod not installed ({exc})", file=sys.stderr)
    try:
        import dijkstra3d

        seconds, path = timed(lambda: dijkstra3d.dijkstra(costs, start, goal, connectivity=8), 1)
        row["dijkstra3d"] = {"oneshot_s": seconds, "enter_cost_of_its_path": path_cost(costs, path, "enter")}
    except ImportError as exc:
        print(f"dijkstra3d not installed ({exc})", file=sys.stderr)
    base = {"pyastar2d": "uavplan_enter", "skimage": "uavplan_mean", "tcod": "uavplan_enter", "dijkstra3d": "uavplan_enter"}
    row["ratios_oneshot"] = {
        peer: ratio(row[peer]["oneshot_s"], row[ours]["oneshot_s"]) for peer, ours in base.items() if peer in row
    }
    row["ratios_prepared"] = {
        peer: ratio(row[peer]["oneshot_s"], row[ours]["prepared_s"]) for peer, ours in base.items() if peer in row
    }
    return row


def fields_2d(costs: np.ndarray, start: tuple, repeats: int) -> dict:
    """cost_to_go from one source over the whole grid, against find_costs and tcod's Dijkstra."""
    row: dict[str, Any] = {"map": f"random {costs.shape[0]}² costs 1-9, 20 % inf", "source": start}
    for model in ("mean", "enter"):
        seconds, field = timed(
            lambda: uavplan.cost_to_go(uavplan.CostGrid(costs, model=model), start, corner_cutting=True), repeats
        )
        grid = uavplan.CostGrid(costs, model=model)
        prepared, _ = timed(lambda: uavplan.cost_to_go(grid, start, corner_cutting=True), repeats)
        row[f"uavplan_{model}"] = {"oneshot_s": seconds, "prepared_s": prepared}
        if model == "mean":
            mean_field = field
    del field
    try:
        from skimage.graph import MCP_Geometric

        def find_costs() -> np.ndarray:
            return MCP_Geometric(costs, fully_connected=True).find_costs([start])[0]

        seconds, want = timed(find_costs, 1)
        finite = np.isfinite(want)
        same = bool((finite == np.isfinite(mean_field)).all()) and bool(
            np.allclose(mean_field[finite], want[finite], rtol=1e-6, atol=0)
        )
        row["skimage"] = {"oneshot_s": seconds, "values_equal": same}
        del want
    except ImportError as exc:
        print(f"scikit-image not installed ({exc})", file=sys.stderr)
    try:
        import tcod.path

        def dijkstra() -> np.ndarray:
            cost = np.where(np.isinf(costs), 0, costs).astype(np.int32)
            dist = tcod.path.maxarray(costs.shape, dtype=np.int32)
            dist[start] = 0
            tcod.path.dijkstra2d(dist, cost, 1000, 1414, out=dist)
            return dist

        seconds, _ = timed(dijkstra, 1)
        row["tcod"] = {"oneshot_s": seconds}
    except ImportError as exc:
        print(f"tcod not installed ({exc})", file=sys.stderr)
    base = {"skimage": "uavplan_mean", "tcod": "uavplan_enter"}
    row["ratios_oneshot"] = {
        peer: ratio(row[peer]["oneshot_s"], row[ours]["oneshot_s"]) for peer, ours in base.items() if peer in row
    }
    return row


def volume_3d(size: int, repeats: int) -> dict:
    """256³, 26-connected "enter", corner to corner, against dijkstra3d."""
    costs, start, goal = cost_map((size,) * 3, 7)
    row: dict[str, Any] = {"map": f"random {size}³ costs 1-9, 20 % inf", "start": start, "goal": goal}
    oneshot, r = timed(
        lambda: uavplan.shortest_path(uavplan.CostGrid(costs, model="enter"), start, goal, corner_cutting=True), repeats
    )
    grid = uavplan.CostGrid(costs, model="enter")
    prepared, _ = timed(lambda: uavplan.shortest_path(grid, start, goal, corner_cutting=True), repeats)
    row["uavplan_enter"] = {"oneshot_s": oneshot, "prepared_s": prepared, "cost": r.cost, "expanded": r.expanded}
    try:
        import dijkstra3d

        seconds, path = timed(lambda: dijkstra3d.dijkstra(costs, start, goal, connectivity=26), 1)
        row["dijkstra3d"] = {"oneshot_s": seconds, "enter_cost_of_its_path": path_cost(costs, path, "enter")}
        row["ratio_oneshot"] = ratio(seconds, oneshot)
    except ImportError as exc:
        print(f"dijkstra3d not installed ({exc})", file=sys.stderr)
    return row


def occupancy_check() -> dict:
    """uavplan.astar on a random 1024² occupancy grid: the sum of the best of 5 over 12 queries."""
    rng = np.random.default_rng(7)
    blocked = rng.random((1024, 1024)) < 0.2
    grid = uavplan.OccupancyGrid(blocked)
    free = np.argwhere(~blocked)
    pairs = [(tuple(free[i]), tuple(free[-1 - i])) for i in rng.integers(0, len(free) // 2, 12)]
    total = sum(timed(lambda: uavplan.astar(grid, s, g), 5)[0] for s, g in pairs)
    return {"queries": 12, "sum_of_best_s": total}


def ms(s: float) -> str:
    return f"{s * 1e3:.0f} ms" if s < 10 else f"{s:.1f} s"


def timing_cell(row: dict, peer: str) -> str:
    """A peer's one call and its ratio over uavplan's, for the markdown tables."""
    if peer not in row:
        return "–"
    return f"{ms(row[peer]['oneshot_s'])} ({row['ratios_oneshot'][peer]:.1f}×)"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="512² and 1024², 64³")
    parser.add_argument("--out", type=Path, default=None, help="where to write the JSON and markdown")
    args = parser.parse_args(argv)
    sizes = (512, 1024) if args.quick else (2048, 4096)
    load = os.getloadavg()
    paths, fields = [], []
    for size in sizes:
        costs, start, goal = cost_map((size, size), 20240601)
        repeats = 3 if size <= 2048 else 2
        paths.append(paths_2d(costs, start, goal, repeats))
        print(json.dumps(paths[-1], default=to_json))
        fields.append(fields_2d(costs, start, repeats))
        print(json.dumps(fields[-1], default=to_json))
        del costs
    volume = volume_3d(64 if args.quick else 256, 2)
    print(json.dumps(volume, default=to_json))
    occupancy = occupancy_check()
    summary = {
        "one_call_ratios": {p["map"]: p["ratios_oneshot"] for p in paths},
        "prepared_ratios": {p["map"]: p["ratios_prepared"] for p in paths},
        "cost_to_go_ratios": {f["map"]: f["ratios_oneshot"] for f in fields},
        "cost_to_go_values_equal_find_costs": all(f.get("skimage", {}).get("values_equal", True) for f in fields),
        "3d_ratio_dijkstra3d_over_ours": volume.get("ratio_oneshot"),
        "occupancy_astar_1024_sum_of_best_s": occupancy["sum_of_best_s"],
    }
    meta = {
        **run_meta("benchmarks/costs.py", argv),
        "load_average_at_start": load,
        "load_average_at_end": os.getloadavg(),
    }
    out = args.out or RESULTS / ("costs-quick" if args.quick else "costs")
    out.parent.mkdir(parents=True, exist_ok=True)
    record = {"meta": meta, "summary": summary, "paths": paths, "fields": fields, "volume": volume, "occupancy": occupancy}
    Path(f"{out}.json").write_text(json.dumps(record, indent=1, default=to_json))
    md = [
        "# Cost grid benchmark\n",
        f"`{meta['command']}` on {meta['cpu']} ({meta['machine']}), {meta['date']}; load average "
        f"{load[0]:.1f} at the start, {meta['load_average_at_end'][0]:.1f} at the end (a shared machine).\n",
        "## One path query (corner to corner, corner cutting as every peer does)\n",
        "| map | uavplan mean one call / prepared | uavplan enter one call / prepared | pyastar2d | scikit-image | tcod | dijkstra3d |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in paths:
        cell = lambda k: timing_cell(p, k)  # noqa: E731
        md.append(
            f"| {p['map']} | {ms(p['uavplan_mean']['oneshot_s'])} / {ms(p['uavplan_mean']['prepared_s'])} "
            f"| {ms(p['uavplan_enter']['oneshot_s'])} / {ms(p['uavplan_enter']['prepared_s'])} "
            f"| {cell('pyastar2d')} | {cell('skimage')} | {cell('tcod')} | {cell('dijkstra3d')} |"
        )
    md += [
        "",
        "Ratios: the peer's one call over uavplan's one call (mean for scikit-image, enter for the others). "
        "pyastar2d and dijkstra3d price a diagonal like a straight move (an easier problem).\n",
        "## cost_to_go over the whole grid\n",
        "| map | uavplan mean one call / prepared | uavplan enter one call / prepared | MCP_Geometric.find_costs | tcod dijkstra2d | values equal find_costs |",
        "|---|---|---|---|---|---|",
    ]
    for f in fields:
        cell = lambda k: timing_cell(f, k)  # noqa: E731
        md.append(
            f"| {f['map']} | {ms(f['uavplan_mean']['oneshot_s'])} / {ms(f['uavplan_mean']['prepared_s'])} "
            f"| {ms(f['uavplan_enter']['oneshot_s'])} / {ms(f['uavplan_enter']['prepared_s'])} "
            f"| {cell('skimage')} | {cell('tcod')} | {f.get('skimage', {}).get('values_equal', '–')} |"
        )
    v = volume
    md += [
        "",
        "## 3D, 26-connected enter, corner to corner\n",
        "| map | uavplan one call / prepared | dijkstra3d | ratio |",
        "|---|---|---|---|",
        f"| {v['map']} | {ms(v['uavplan_enter']['oneshot_s'])} / {ms(v['uavplan_enter']['prepared_s'])} "
        f"| {ms(v['dijkstra3d']['oneshot_s']) if 'dijkstra3d' in v else '–'} | {v.get('ratio_oneshot', math.nan):.2f}× |",
        "",
        f"Occupancy A* on a random 1024² grid (20 %), 12 queries, sum of the best of 5: {ms(occupancy['sum_of_best_s'])}.\n",
        "## Summary\n",
        "```",
        json.dumps(summary, indent=1, default=to_json),
        "```",
        "",
    ]
    Path(f"{out}.md").write_text("\n".join(md))
    print(json.dumps(summary, indent=1, default=to_json))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
