#!/usr/bin/env python3
"""Time uavplan's JPS+ (``OccupancyGrid.precompute_jumps``, then ``shortest_path``) against
warthog's ``jps2+`` and ``jps`` on the same MovingAI scenarios, prepared, per query.

warthog (ShortestPathLab, C++; ``../shared/anchors/warthog``) runs through its timing driver
``wbench``: built with the anchor's ``build.sh`` into ``--warthog-build`` unless a ``wbench`` is
there already. Each side runs every scenario of a map ``--repeats`` times (warthog: whole runs of
its driver after a warm-up; uavplan: each query repeated in a row, the grid prepared and warmed
once); a query's time is its best, a map's the mean over its scenarios. uavplan's time is the
wall time of one ``uavplan.shortest_path`` call from Python (argument checks and the result
object included); its search time alone (``PlanResult.elapsed_s``) is reported beside it.
warthog's is its driver's wall time around one ``get_path``. Every uavplan cost is checked
against the published optimum, and warthog's too. Preprocessing: uavplan's ``build_s`` and
bytes, warthog's expander construction (its ``preprocess_ns``).

Target (issue 24, item 3): uavplan with the table <= 1.0x warthog ``jps2+`` per query on the
MovingAI game maps. Run with ``RAYON_NUM_THREADS=1``; results go to
benchmarks/results/jps_plus.{json,md}.
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import uavplan
from uavplan.maps import load_movingai, load_movingai_scenarios

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
SHARED = HERE.parent.parent.parent / "shared"
# The maps of the anchor run (README of the anchor) and the test sample (arena).
MAPS = ["Milan_1_1024", "brc202d", "AcrosstheCape", "8room_000", "maze512-1-0", "random512-40-0", "arena"]
GAME = {"Milan_1_1024", "brc202d", "AcrosstheCape", "arena"}
OLD_GENERATION = {"arena", "lak303d", "brc202d", "8room_000", "AcrosstheCape"}


def tolerance(optimal: float, name: str) -> float:
    """The published optimum's rounding (README of the maps), plus warthog's float sqrt 2."""
    return max(0.005, 1e-5 * optimal) if name in OLD_GENERATION else 1e-6 * max(1.0, optimal) + 5e-5


def wbench(build: Path, anchor: Path) -> Path:
    """The warthog driver, built when missing."""
    exe = build / "wbench"
    if not exe.exists():
        subprocess.run(["bash", str(anchor / "build.sh"), str(build)], check=True, stdout=subprocess.DEVNULL)
    return exe


def warthog_times(exe: Path, alg: str, map_path: Path, queries: Path, repeats: int, n: int) -> dict:
    """Best per-query wall seconds over `repeats` runs, their mean, preprocessing and costs."""
    best = [math.inf] * n
    costs: list[float] = []
    pre = math.inf
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.tsv"
        for _ in range(repeats):
            subprocess.run([str(exe), alg, str(map_path), str(queries), str(out), str(min(n, 100))], check=True)
            lines = out.read_text().splitlines()
            pre = min(pre, int(lines[0].split("preprocess_ns=")[1]) * 1e-9)
            costs = []
            for k, line in enumerate(lines[2:]):
                f = line.split("\t")
                best[k] = min(best[k], int(f[4]) * 1e-9)
                costs.append(float(f[5]))
    return {"mean_s": sum(best) / n, "preprocess_s": pre, "costs": costs}


def uavplan_times(grid: uavplan.OccupancyGrid, scenarios: list, repeats: int) -> dict:
    """Best per-query wall and search seconds of ``shortest_path`` on the prepared grid."""
    walls, searches, costs, algorithms = [], [], [], set()
    for s in scenarios[: min(len(scenarios), 100)]:
        uavplan.shortest_path(grid, s.start, s.goal)
    gc.collect()
    gc.disable()
    try:
        for s in scenarios:
            wall, search = math.inf, math.inf
            for _ in range(repeats):
                t0 = time.perf_counter()
                r = uavplan.shortest_path(grid, s.start, s.goal)
                wall = min(wall, time.perf_counter() - t0)
                search = min(search, r.elapsed_s)
            walls.append(wall)
            searches.append(search)
            costs.append(r.cost)
            algorithms.add(r.algorithm)
    finally:
        gc.enable()
    return {
        "mean_s": sum(walls) / len(walls),
        "search_mean_s": sum(searches) / len(searches),
        "costs": costs,
        "algorithms": sorted(algorithms),
    }


def run_map(name: str, folder: Path, exe: Path | None, repeats: int, limit: int | None) -> dict:
    map_path = folder / f"{name}.map"
    scenarios = load_movingai_scenarios(folder / f"{name}.map.scen")
    if limit is not None and limit < len(scenarios):
        step = len(scenarios) / limit
        scenarios = [scenarios[int(k * step)] for k in range(limit)]
    grid = uavplan.OccupancyGrid(load_movingai(map_path))
    online = uavplan_times(grid, scenarios, repeats)
    table = grid.precompute_jumps()
    plus = uavplan_times(grid, scenarios, repeats)
    row = {
        "map": name,
        "scenarios": len(scenarios),
        "uavplan_jps_us": online["mean_s"] * 1e6,
        "uavplan_jps_plus_us": plus["mean_s"] * 1e6,
        "uavplan_jps_plus_search_us": plus["search_mean_s"] * 1e6,
        "uavplan_algorithms": online["algorithms"] + plus["algorithms"],
        "precompute_s": table.build_s,
        "precompute_bytes": table.bytes,
    }
    wrong = [
        (k, c, s.optimal)
        for side in (online, plus)
        for k, (c, s) in enumerate(zip(side["costs"], scenarios))
        if not abs(c - s.optimal) <= tolerance(s.optimal, name)
    ]
    if exe is not None:
        with tempfile.TemporaryDirectory() as tmp:
            q = Path(tmp) / "q.txt"
            q.write_text("".join(f"{s.start[0]} {s.start[1]} {s.goal[0]} {s.goal[1]} {s.optimal!r}\n" for s in scenarios))
            for alg in ("jps2+", "jps"):
                w = warthog_times(exe, alg, map_path, q, repeats, len(scenarios))
                key = alg.replace("+", "_plus")
                row[f"warthog_{key}_us"] = w["mean_s"] * 1e6
                row[f"warthog_{key}_preprocess_s"] = w["preprocess_s"]
                wrong += [
                    (alg, k, c, s.optimal)
                    for k, (c, s) in enumerate(zip(w["costs"], scenarios))
                    if not abs(c - s.optimal) <= tolerance(s.optimal, name)
                ]
        row["ratio_jps_plus_vs_jps2_plus"] = row["uavplan_jps_plus_us"] / row["warthog_jps2_plus_us"]
        row["ratio_search_vs_jps2_plus"] = row["uavplan_jps_plus_search_us"] / row["warthog_jps2_plus_us"]
        row["ratio_jps_vs_jps"] = row["uavplan_jps_us"] / row["warthog_jps_us"]
    row["wrong_costs"] = wrong[:5]
    return row


def markdown(rows: list[dict]) -> str:
    head = (
        "| map | scenarios | warthog jps2+ µs | uavplan jps+ µs: call, search | ratios | "
        "warthog jps µs | uavplan jps µs | ratio | build ms | table MiB | warthog pre ms |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    )
    body = ""
    for r in rows:
        body += (
            f"| {r['map']} | {r['scenarios']} | {r.get('warthog_jps2_plus_us', math.nan):.1f} | "
            f"{r['uavplan_jps_plus_us']:.1f}, {r['uavplan_jps_plus_search_us']:.1f} | "
            f"{r.get('ratio_jps_plus_vs_jps2_plus', math.nan):.2f}, "
            f"{r.get('ratio_search_vs_jps2_plus', math.nan):.2f} | "
            f"{r.get('warthog_jps_us', math.nan):.1f} | "
            f"{r['uavplan_jps_us']:.1f} | {r.get('ratio_jps_vs_jps', math.nan):.2f} | "
            f"{r['precompute_s'] * 1e3:.1f} | {r['precompute_bytes'] / 2**20:.1f} | "
            f"{r.get('warthog_jps2_plus_preprocess_s', math.nan) * 1e3:.1f} |\n"
        )
    return head + body


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--maps", nargs="*", default=MAPS)
    p.add_argument("--movingai", type=Path, default=SHARED / "maps" / "movingai" / "2d")
    p.add_argument("--warthog", type=Path, default=SHARED / "anchors" / "warthog")
    p.add_argument("--warthog-build", type=Path, default=Path(tempfile.gettempdir()) / "warthog-build")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--limit", type=int, default=None, help="at most this many scenarios a map, evenly spread")
    p.add_argument("--out", type=Path, default=RESULTS / "jps_plus")
    a = p.parse_args()
    exe = wbench(a.warthog_build, a.warthog) if (a.warthog / "build.sh").exists() else None
    rows = []
    for name in a.maps:
        row = run_map(name, a.movingai, exe, a.repeats, a.limit)
        print(json.dumps(row), flush=True)
        rows.append(row)
    def worst(key: str) -> float | None:
        ratios = [r[key] for r in rows if r["map"] in GAME and key in r]
        return max(ratios) if ratios else None

    meta = {
        "command": " ".join(sys.argv),
        "python": platform.python_version(),
        "machine": platform.machine(),
        "rayon_threads": os.environ.get("RAYON_NUM_THREADS"),
        # Per call from Python (arguments and result object included) and the search alone
        # (PlanResult.elapsed_s: the search and its cell path), each over jps2+'s wall.
        "game_maps_worst_ratio_call": worst("ratio_jps_plus_vs_jps2_plus"),
        "game_maps_worst_ratio_search": worst("ratio_search_vs_jps2_plus"),
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.with_suffix(".json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    a.out.with_suffix(".md").write_text(markdown(rows) + f"\n{json.dumps(meta)}\n")
    print(markdown(rows))
    print(meta)
    return 0


if __name__ == "__main__":
    sys.exit(main())
