#!/usr/bin/env python3
"""uavplan.flight.min_snap side by side with the PyPI minimum-snap solvers, and its certificates.

Part 1 (``solve``): the solve time with fixed durations (1 s a piece, at rest at both ends,
minimum snap, degree 7) through 10, 50 and 200 random 3D waypoints, against
``spline-trajectory`` (MINCO, C++; ``SepticSpline3D``) and ``minsnap-trajectories`` (Bry & Roy's
closed form, NumPy/SciPy), with the largest position difference between the solutions. Targets
(issue 23): within 2x of spline-trajectory; at least 1000x faster than minsnap-trajectories at 50
and 200 waypoints. uavplan's time is the public call (argument checks, solve, certificates,
violation samples, arrays).

Part 2 (``certify``): with corridors and allocated durations, the paper's mission paths (Tables
10-11: A* then Bezier on the three 500^3 terrains, cell 1 m) and 100 hold-out 3D paths (B-splines
of pruned A* paths on 40x40x12 random maps, cell 3 m, radius 0.25 cells): how many are certified,
how many report their failures, and the brute-force violations among the certified ones (dense
samples' distance to the blocked cubes, finite-difference speeds, accelerations, climb and
descent rates). Target: every trajectory certified or its failure reported; 0 violations.

    python benchmarks/min_snap.py                 # both parts, the 500^3 maps
    python benchmarks/min_snap.py --size 100      # the missions on 100^3 maps (quick)
    python benchmarks/min_snap.py --part solve
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np
import uavplan
from uavplan.flight import Vehicle, min_snap

QUAD = Vehicle(max_speed=8.0, max_accel=2.5, max_climb_rate=2.0, max_descent_rate=1.5, max_lateral_accel=3.0)
FAST = Vehicle(max_speed=1e6, max_accel=1e6, max_climb_rate=1e6, max_descent_rate=1e6)


def best_time(call, budget: float = 1.0, min_runs: int = 3) -> float:
    """Least wall time of ``call`` over repeated runs within ``budget`` seconds (at least
    ``min_runs``)."""
    best, spent, runs = math.inf, 0.0, 0
    while runs < min_runs or spent < budget:
        t0 = time.perf_counter()
        call()
        dt = time.perf_counter() - t0
        best, spent, runs = min(best, dt), spent + dt, runs + 1
    return best


def solve_part(sizes=(10, 50, 200), slow_cap: int = 200) -> list[dict]:
    import spline_trajectory as st
    from minsnap_trajectories import Waypoint, generate_trajectory

    rng = np.random.default_rng(0)
    rows = []
    for n in sizes:
        q = np.cumsum(rng.uniform(-3, 3, size=(n, 3)), axis=0)
        durations = np.ones(n - 1)
        times = np.arange(n, dtype=float)
        ours = min_snap(q, FAST, durations=durations)
        t_ours = best_time(lambda: min_snap(q, FAST, durations=durations))
        bc = st.BoundaryConditions3D()
        spline = st.SepticSpline3D(list(times), q, bc)
        t_st = best_time(lambda: st.SepticSpline3D(list(times), q, bc))
        probe = np.linspace(0, n - 1, 997)
        diff_st = float(np.abs(spline.evaluate_batch(probe, st.Deriv.Pos) - ours.evaluate(probe)).max())
        row = {"waypoints": n, "uavplan_ms": 1e3 * t_ours, "spline_trajectory_ms": 1e3 * t_st, "diff_spline_trajectory_m": diff_st}
        if n <= slow_cap:
            zero = np.zeros(3)
            refs = [
                Waypoint(float(t), p, velocity=zero, acceleration=zero, jerk=zero) if i in (0, n - 1) else Waypoint(float(t), p)
                for i, (t, p) in enumerate(zip(times, q))
            ]

            def peer():
                return generate_trajectory(refs, degree=7, idx_minimized_orders=4, num_continuous_orders=4, algorithm="closed-form")

            t0 = time.perf_counter()
            traj = peer()
            t_ms = time.perf_counter() - t0
            if n <= 10:
                t_ms = min(t_ms, best_time(peer, budget=2.0))
            from minsnap_trajectories import compute_trajectory_derivatives

            pos = compute_trajectory_derivatives(traj, probe, 1)[0]
            row.update(minsnap_trajectories_ms=1e3 * t_ms, diff_minsnap_trajectories_m=float(np.abs(pos - ours.evaluate(probe)).max()))
        row["ratio_to_spline_trajectory"] = row["uavplan_ms"] / row["spline_trajectory_ms"]
        if "minsnap_trajectories_ms" in row:
            row["speedup_over_minsnap_trajectories"] = row["minsnap_trajectories_ms"] / row["uavplan_ms"]
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def brute_force(tr, grid: np.ndarray, radius: float, cell: np.ndarray) -> list[str]:
    """The radius and limit violations found by dense sampling (empty: none)."""
    found = []
    n = max(2000, 50 * len(tr.durations))
    t = np.linspace(0.0, tr.duration, n + 1)
    dt = tr.duration / n
    p = tr.evaluate(t)
    pts = p / cell
    # Exact point distances to the blocked cubes near each sample and to the outside.
    shape = np.array(grid.shape, float)
    border = np.minimum(pts + 0.5, shape - 0.5 - pts).min(axis=1)
    reach = radius + 1.0
    worst = border.min()
    idx = np.floor(pts + 0.5).astype(int)
    span = int(math.ceil(reach))
    offsets = np.array(np.meshgrid(*[np.arange(-span, span + 1)] * 3, indexing="ij")).reshape(3, -1).T
    for off in offsets:
        c = idx + off
        ok = ((c >= 0) & (c < np.array(grid.shape))).all(axis=1)
        c, q = c[ok], pts[ok]
        hit = grid[c[:, 0], c[:, 1], c[:, 2]]
        if hit.any():
            gap = np.maximum(np.abs(q[hit] - c[hit]) - 0.5, 0.0)
            worst = min(worst, float(np.sqrt((gap**2).sum(axis=1)).min()))
    if worst < radius * (1 - 1e-9) - 1e-9 or (radius == 0 and worst <= 0):
        found.append(f"clearance {worst:.6g} < {radius}")
    v = np.diff(p, axis=0) / dt
    a = np.diff(p, 2, axis=0) / dt**2
    lim = tr.vehicle
    amax = min(lim.max_accel, lim.max_lateral_accel or lim.max_accel)
    for name, value, bound in (
        ("speed", np.linalg.norm(v, axis=1).max(), lim.max_speed),
        ("accel", np.linalg.norm(a, axis=1).max(), amax),
        ("climb", v[:, 2].max(), lim.max_climb_rate),
        ("descent", (-v[:, 2]).max(), lim.max_descent_rate),
    ):
        if value > bound * (1 + 1e-6) + 1e-9:
            found.append(f"{name} {value:.6g} > {bound}")
    return found


def summarise(label: str, cases: list[tuple]) -> dict:
    certified = sum(1 for tr, _ in cases if tr.certified)
    reported = sum(1 for tr, _ in cases if not tr.certified and tr.failures)
    silent = sum(1 for tr, _ in cases if not tr.certified and not tr.failures)
    violations = sum(len(v) for tr, v in cases if tr.certified)
    kinds: dict[str, int] = {}
    for tr, _ in cases:
        for f in tr.failures:
            kinds[f.kind] = kinds.get(f.kind, 0) + 1
    row = {
        "set": label,
        "trajectories": len(cases),
        "certified": certified,
        "failures_reported": reported,
        "unreported": silent,
        "brute_force_violations_among_certified": violations,
        "failure_kinds": kinds,
        "pieces_mean": float(np.mean([len(tr.durations) for tr, _ in cases])) if cases else None,
    }
    return row


def certify_part(size: int, holdout: int = 100) -> list[dict]:
    from uavplan.maps.terrain import paper_3d, paper_3d_queries
    from uavplan.methods.terrain_3d import mission_3d

    rows = []
    cases, times = [], []
    queries = paper_3d_queries(size)
    for k in (1, 2, 3):
        grid = paper_3d(k, size=size)
        res = mission_3d(grid, queries.mission, "astar")
        if not len(res.path):
            print(json.dumps({"mission": k, "status": res.status}))
            continue
        dense = grid.to_numpy()
        t0 = time.perf_counter()
        tr = min_snap(res.path, QUAD, grid=grid)
        times.append(time.perf_counter() - t0)
        cases.append((tr, brute_force(tr, dense, 0.0, np.ones(3))))
        print(json.dumps({"mission": k, "waypoints": len(res.path), "pieces": len(tr.durations), "certified": tr.certified,
                          "failures": [str(f) for f in tr.failures[:3]], "brute_force": cases[-1][1], "solve_s": times[-1],
                          "duration_s": tr.duration}), flush=True)
    rows.append({**summarise(f"missions {size}^3", cases), "solve_s_mean": float(np.mean(times)) if times else None})
    print(json.dumps(rows[-1]), flush=True)
    cases, times = [], []
    radius, cell = 0.25, np.array([3.0, 3.0, 3.0])
    seed = 1000
    while len(cases) < holdout:
        rng = np.random.default_rng(seed)
        seed += 1
        grid = rng.random((40, 40, 12)) < 0.15
        start, goal = (1, 1, 1), (38, 38, 10)
        grid[start], grid[goal] = False, False
        res = uavplan.astar(grid, start, goal, radius=radius)
        if not res.found:
            continue
        pruned = uavplan.postprocess.prune_floyd(grid, res.path, radius=radius)
        smooth = uavplan.postprocess.bspline(grid, pruned, radius=radius)
        path = smooth.points
        t0 = time.perf_counter()
        tr = min_snap(path, QUAD, grid=grid, radius=radius, cell_size=3.0)
        times.append(time.perf_counter() - t0)
        cases.append((tr, brute_force(tr, grid, radius, cell)))
    rows.append({**summarise("hold-out 40x40x12", cases), "solve_s_mean": float(np.mean(times))})
    print(json.dumps(rows[-1]), flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--part", choices=("solve", "certify", "both"), default="both")
    ap.add_argument("--size", type=int, default=500, help="cells a side of the mission maps (paper: 500)")
    ap.add_argument("--holdout", type=int, default=100)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "min_snap.json")
    args = ap.parse_args()
    out = {}
    if args.part in ("solve", "both"):
        out["solve"] = solve_part()
    if args.part in ("certify", "both"):
        out["certify"] = certify_part(args.size, args.holdout)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1) + "\n")
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
