#!/usr/bin/env python3
"""Time uavplan.shortest_path against warthog (ShortestPathLab's warthog-jps, C++), the fastest
known optimal jump-point search, on the same MovingAI scenarios, prepared, per query best of 5.

warthog is not a Python package: its source and a small timing driver are kept beside the
project (``../shared/anchors/warthog``, or ``--warthog PATH``), and ``build.sh`` there builds the
driver (``wbench``, once, into ``--build DIR``). The benchmark is skipped, saying so, when
neither the anchor nor a built driver is found. Each warthog algorithm (``jps``, ``jps2``,
``jps2+``; ``jps+`` and ``astar`` with ``--all``) runs every map's queries ``--repeat`` times in
its own process (the map loaded and preprocessed once), and each query keeps its best wall
time; uavplan runs each query ``--repeat`` times on one prepared ``OccupancyGrid`` (its bit
tables built by a first untimed query, ``RAYON_NUM_THREADS=1``) and keeps the best wall time of
the Python call and of the search itself (``PlanResult.elapsed_s``, inside the Rust core). All
run the MovingAI rule (8-connected, no corner cutting); every cost is checked against the
published optimum (warthog's sqrt 2 is a float, so its costs may differ by up to ~2e-5).

Targets (issue 24, item 3): per query, uavplan's online JPS at or below warthog ``jps``; with
``OccupancyGrid.precompute_jumps()`` (where the build has it), at or below ``jps2+``: after the
online queries the same grid builds its JPS+ table (build time and bytes recorded beside warthog's
preprocessing) and runs every query again (``algorithm`` "jps+").

Maps: the six of the anchor's run (Milan_1_1024, brc202d, AcrosstheCape, 8room_000, maze512-1-0,
random512-40-0) and the rest of the test suite's MovingAI sample (tests/test_movingai.py), every
scenario line of each unless ``--scenarios K`` (evenly spaced). Results go to
benchmarks/results/warthog[-quick].{json,md}.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("RAYON_NUM_THREADS", "1")
import uavplan  # noqa: E402
from uavplan.maps import load_movingai, load_movingai_scenarios, movingai_dir  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from peers import core_build, cpu_model  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
ANCHOR_MAPS = ("Milan_1_1024", "brc202d", "AcrosstheCape", "8room_000", "maze512-1-0", "random512-40-0")
SAMPLE_MAPS = (
    "random-32-32-20",
    "maze-32-32-2",
    "room-64-64-8",
    "warehouse-10-20-10-2-1",
    "arena",
    "den312d",
    "lak303d",
    "Berlin_1_256",
    "Boston_0_256",
    "Paris_1_256",
)
QUICK_MAPS = ("brc202d", "8room_000", "arena")
WARTHOG_ALGORITHMS = ("jps", "jps2", "jps2+")


def tolerance(s) -> float:
    """How far a cost may lie from the published optimum: warthog's float sqrt 2 (~2e-5 over the
    longest paths); older-generation files print 6 significant digits (test_movingai.py)."""
    return 1e-4 if s.decimals >= 8 else 5e-3


def anchor_dir(given: str | None) -> Path | None:
    """The warthog anchor folder: `given`, else shared/anchors/warthog above this checkout."""
    if given:
        return Path(given)
    here = Path(__file__).resolve()
    for parent in here.parents:
        candidate = parent / "shared" / "anchors" / "warthog"
        if candidate.is_dir():
            return candidate
    return None


def driver(anchor: Path | None, build: Path) -> Path | None:
    """The built `wbench` driver (built by the anchor's build.sh when missing), or None."""
    exe = build / "wbench"
    if exe.exists():
        return exe
    if anchor is None or not (anchor / "build.sh").exists():
        return None
    print(f"building warthog into {build} (about a minute) ...", file=sys.stderr, flush=True)
    out = subprocess.run(["bash", str(anchor / "build.sh"), str(build)], capture_output=True, text=True)
    if out.returncode != 0 or not exe.exists():
        print(f"warthog build failed:\n{out.stdout}\n{out.stderr}", file=sys.stderr)
        return None
    return exe


def scenario_file(root: Path, stem: str) -> Path:
    found = sorted((root / "2d").glob(stem + "*scen"))
    if len(found) != 1:
        raise SystemExit(f"{stem}: expected one scenario file in {root / '2d'}, found {found}")
    return found[0]


def chosen(scenarios: list, count: int | None) -> list:
    if count is None or count >= len(scenarios):
        return scenarios
    idx = np.linspace(0, len(scenarios) - 1, count).round().astype(int)
    return [scenarios[i] for i in idx]


def run_warthog(exe: Path, alg: str, map_path: Path, scen: list, repeat: int, work: Path) -> dict:
    """Per-query best wall and search ns over `repeat` runs, expansions, costs; preprocessing ns."""
    qfile = work / "queries.q"
    qfile.write_text("".join(f"{s.start[0]} {s.start[1]} {s.goal[0]} {s.goal[1]} {s.optimal!r}\n" for s in scen))
    wall = np.full(len(scen), np.inf)
    inner = np.full(len(scen), np.inf)
    pre = math.inf
    for _ in range(repeat):
        out = work / "out.tsv"
        subprocess.run([str(exe), alg, str(map_path), str(qfile), str(out), "1"], check=True)
        lines = out.read_text().splitlines()
        head = dict(kv.split("=", 1) for kv in lines[0].lstrip("# ").split() if "=" in kv)
        pre = min(pre, int(head["preprocess_ns"]))
        rows = np.array([[float(v) for v in ln.split("\t")] for ln in lines[2:]])
        inner = np.minimum(inner, rows[:, 3])
        wall = np.minimum(wall, rows[:, 4])
        expanded, cost = rows[:, 1], rows[:, 5]
    bad = int(np.sum(np.abs(cost - [s.optimal for s in scen]) > [tolerance(s) for s in scen]))
    return {
        "wall_us": (wall / 1e3).tolist(),
        "search_us": (inner / 1e3).tolist(),
        "expanded": expanded.astype(int).tolist(),
        "preprocess_ms": pre / 1e6,
        "wrong_costs": bad,
    }


def run_uavplan(grid: uavplan.OccupancyGrid, scen: list, repeat: int) -> dict:
    """Per-query best wall (the Python call) and search (elapsed_s) time over `repeat` calls."""
    wall, inner, expanded, bad = [], [], [], 0
    for s in scen:
        uavplan.shortest_path(grid, s.start, s.goal)  # the first query on the map builds the tables
        best_wall = best_inner = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            r = uavplan.shortest_path(grid, s.start, s.goal)
            best_wall = min(best_wall, time.perf_counter() - t0)
            best_inner = min(best_inner, r.elapsed_s)
        wall.append(best_wall * 1e6)
        inner.append(best_inner * 1e6)
        expanded.append(int(r.expanded))
        bad += not (r.found and abs(r.cost - s.optimal) <= tolerance(s))
    longest = max(scen, key=lambda s: s.optimal)
    uavplan.shortest_path(grid, longest.start, longest.goal)
    trivial = math.inf
    for _ in range(50):
        t0 = time.perf_counter()
        uavplan.shortest_path(grid, longest.start, longest.start)
        trivial = min(trivial, time.perf_counter() - t0)
    return {
        "wall_us": wall,
        "search_us": inner,
        "expanded": expanded,
        "wrong_costs": bad,
        "algorithm": r.algorithm,
        "trivial_after_longest_us": trivial * 1e6,
    }


def mean(v: list[float]) -> float:
    return float(np.mean(v)) if v else math.nan


def summary_line(row: dict, algs: tuple[str, ...]) -> str:
    u = row["uavplan"]
    cells = [row["map"], f"{row['queries']:,}"]
    cells += [f"{mean(row['warthog'][a]['wall_us']):.1f}" for a in algs]
    cells += [f"{mean(u['wall_us']):.1f}", f"{mean(u['search_us']):.1f}"]
    for a in algs:
        w = mean(row["warthog"][a]["wall_us"])
        cells.append(f"{mean(u['wall_us']) / w:.2f} / {mean(u['search_us']) / w:.2f}")
    cells.append(f"{mean(u['expanded']):.0f} / " + " / ".join(f"{mean(row['warthog'][a]['expanded']):.0f}" for a in algs))
    cells.append(f"{u['trivial_after_longest_us']:.1f}")
    cells.append(str(u["wrong_costs"] + sum(row["warthog"][a]["wrong_costs"] for a in algs)))
    return "| " + " | ".join(cells) + " |"


def plus_line(row: dict) -> str:
    """uavplan with precompute_jumps against warthog jps2+ (call and search time, expansions,
    preprocessing)."""
    u, w = row["uavplan_jps_plus"], row["warthog"]["jps2+"]
    ww = mean(w["wall_us"])
    cells = [
        row["map"],
        f"{ww:.1f}",
        f"{mean(u['wall_us']):.1f}",
        f"{mean(u['search_us']):.1f}",
        f"{mean(u['wall_us']) / ww:.2f} / {mean(u['search_us']) / ww:.2f}",
        f"{mean(u['expanded']):.0f} / {mean(w['expanded']):.0f}",
        f"{u['build_ms']:.1f} / {w['preprocess_ms']:.1f}",
        f"{u['bytes'] / 2**20:.1f}",
        str(u["wrong_costs"]),
    ]
    return "| " + " | ".join(cells) + " |"


PLUS_HEADER = (
    "| map | warthog jps2+ µs | uavplan jps+ µs (call) | uavplan jps+ µs (search) | "
    "uavplan jps+ / jps2+ (call / search) | expanded uavplan / jps2+ | build ms uavplan / warthog | "
    "table MiB | wrong costs |\n|" + "---|" * 9
)


def header(algs: tuple[str, ...]) -> str:
    cols = ["map", "queries"] + [f"warthog {a} µs" for a in algs] + ["uavplan µs (call)", "uavplan µs (search)"]
    cols += [f"uavplan / {a} (call / search)" for a in algs]
    cols += ["expanded uavplan / " + " / ".join(algs), "trivial query after the longest, µs", "wrong costs"]
    return "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--warthog", help="the warthog anchor folder (default: shared/anchors/warthog above here)")
    ap.add_argument("--build", default=os.path.join(tempfile.gettempdir(), "warthog-build"), help="where wbench is built")
    ap.add_argument("--maps", help="comma-separated map stems (default: the anchor's six and the test sample)")
    ap.add_argument("--scenarios", type=int, help="scenario lines per map, evenly spaced (default: all)")
    ap.add_argument("--repeat", type=int, default=5, help="runs per query, best kept (default 5)")
    ap.add_argument("--all", action="store_true", help="also warthog jps+ and astar")
    ap.add_argument("--quick", action="store_true", help="brc202d, 8room_000, arena; 200 scenarios each")
    ap.add_argument("--out", help="JSON results (default benchmarks/results/warthog[-quick].json)")
    args = ap.parse_args()
    anchor = anchor_dir(args.warthog)
    exe = driver(anchor, Path(args.build))
    if exe is None:
        where = args.warthog or "shared/anchors/warthog"
        print(f"warthog not found ({where} has no build.sh and {args.build} no wbench): skipping", file=sys.stderr)
        return 0
    root = movingai_dir()
    if root is None:
        print("MovingAI maps not found (set UAVPLAN_MOVINGAI_DIR): skipping", file=sys.stderr)
        return 0
    if args.quick:
        maps, count = QUICK_MAPS, args.scenarios or 200
    else:
        maps = tuple(args.maps.split(",")) if args.maps else ANCHOR_MAPS + SAMPLE_MAPS
        count = args.scenarios
    algs = WARTHOG_ALGORITHMS + (("jps+", "astar") if args.all else ())
    out = Path(args.out) if args.out else RESULTS / f"warthog{'-quick' if args.quick else ''}.json"
    rows = []
    # With precompute_jumps (where the build has it), each map runs again on its JPS+ table.
    plus = "jps2+" in algs and hasattr(uavplan.OccupancyGrid, "precompute_jumps")
    print(header(algs), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for stem in maps:
            map_path = root / "2d" / f"{stem}.map"
            scen = chosen(load_movingai_scenarios(scenario_file(root, stem)), count)
            row = {"map": stem, "queries": len(scen), "warthog": {}}
            for a in algs:
                row["warthog"][a] = run_warthog(exe, a, map_path, scen, args.repeat, Path(tmp))
            grid = uavplan.OccupancyGrid(load_movingai(map_path))
            row["uavplan"] = run_uavplan(grid, scen, args.repeat)
            if plus:
                table = grid.precompute_jumps()
                row["uavplan_jps_plus"] = run_uavplan(grid, scen, args.repeat)
                row["uavplan_jps_plus"].update(build_ms=table.build_s * 1e3, bytes=table.bytes)
            rows.append(row)
            print(summary_line(row, algs), flush=True)
    totals = {
        a: sum(sum(r["uavplan"]["wall_us"]) for r in rows) / sum(sum(r["warthog"][a]["wall_us"]) for r in rows)
        for a in algs
    }
    meta = {
        "command": " ".join([Path(sys.executable).name, *sys.argv]),
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "cpu": cpu_model(),
        "python": platform.python_version(),
        "uavplan": uavplan.__version__,
        "core": core_build(),
        "threads": os.environ.get("RAYON_NUM_THREADS"),
        "repeat": args.repeat,
        "warthog": str(anchor),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    if plus:
        totals["jps+ / jps2+"] = sum(sum(r["uavplan_jps_plus"]["wall_us"]) for r in rows) / sum(
            sum(r["warthog"]["jps2+"]["wall_us"]) for r in rows
        )
    out.write_text(json.dumps({"meta": meta, "rows": rows, "total_ratio_call": totals}, indent=1))
    md = [
        f"# uavplan against warthog{' (quick)' if args.quick else ''}",
        "",
        f"`{meta['command']}` on {meta['date']}, {meta['cpu']}, Python {meta['python']}, "
        f"uavplan {meta['uavplan']}, RAYON_NUM_THREADS={meta['threads']}. Per query: best of "
        f"{args.repeat}; the table gives the mean over each map's queries. uavplan's *call* is the "
        "Python call on a prepared `OccupancyGrid` (argument checks and result arrays included), "
        "its *search* the core's own timer (`elapsed_s`); warthog's is its driver's wall time "
        "around `get_path` (C++). Ratios below 1 are uavplan faster. MovingAI rule (no corner "
        "cutting); every cost checked against the published optimum. The trivial query is uavplan's "
        "start = goal call right after the map's longest query (best of 50).",
        "",
        header(algs),
        *(summary_line(r, algs) for r in rows),
        "",
        "Over all queries (sum of uavplan call time / sum of warthog's): "
        + ", ".join(f"{a} {v:.2f}" for a, v in totals.items())
        + ".",
        "",
    ]
    if plus:
        md[-3:-3] = [
            "",
            "With `OccupancyGrid.precompute_jumps()` (JPS+; the same queries on the same grid, "
            "after the online ones), against warthog's `jps2+`:",
            "",
            PLUS_HEADER,
            *(plus_line(r) for r in rows),
        ]
    out.with_suffix(".md").write_text("\n".join(md))
    print("\n".join(md[-3:]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
