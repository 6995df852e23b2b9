"""Ctrl-C latency of uavplan's long calls: each call is started in a fresh interpreter, SIGINT is
raised 0.5 s later from a thread, and the time from the signal to the KeyboardInterrupt is
printed (median of --repeats runs). The target is 0.2 s; the tests only assert a generous bound.

    python benchmarks/interrupt_latency.py [--repeats 3] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

# Each entry: setup code (run before the timer starts), then one long call (seconds, not
# milliseconds, on any machine).
CALLS: dict[str, tuple[str, str]] = {
    "astar (one query, Dijkstra, 4000^2)": (
        "g = np.zeros((4000, 4000), bool); g[2000, 1:] = True; g = uavplan.OccupancyGrid(g)",
        "uavplan.astar(g, (0, 3999), (3999, 3999), heuristic='zero')",
    ),
    "astar radius=40 (exact inflation, 3000^2)": (
        "g = np.zeros((3000, 3000), bool); g[::97, ::89] = True",
        "uavplan.astar(g, (1500, 1450), (1600, 1450), radius=40.0)",
    ),
    "astar_many (16 Dijkstra queries, 1500^2, parallel)": (
        "g = uavplan.OccupancyGrid(np.zeros((1500, 1500), bool))",
        "uavplan.astar_many(g, [(0, 0)] * 16, [(1499, 1499)] * 16, heuristic='zero')",
    ),
    "astar_adaptive (3D, 300^3)": (
        "g = np.zeros((300, 300, 300), bool); g[150, 1:, :] = True",
        "uavplan.methods.astar_adaptive(g, (0, 299, 0), (299, 299, 0), beta=10**9)",
    ),
    "rrt* (3D, enclosed goal, 10^7 samples)": (
        "g = np.zeros((120, 120, 60), bool); g[90:99, 90:99, 20:29] = True; g[91:98, 91:98, 21:28] = False",
        "uavplan.methods.rrt(g, (5, 5, 5), (94, 94, 24), variant='rrt_star', max_samples=10**7)",
    ),
    "aco (3D, parallel ants)": (
        "g = np.zeros((200, 200, 50), bool); g[100, :190, :] = True",
        "uavplan.methods.aco(g, (5, 5, 5), (195, 5, 5), ants=64, iterations=10**5, max_steps=150)",
    ),
    "prune_floyd radius=1 (random walk of 10^5 points)": (
        ("rng = np.random.default_rng(0); g = rng.random((400, 400)) < 0.02\n"
         "steps = np.array([(1, 0), (-1, 0), (0, 1), (0, -1)])[rng.integers(0, 4, 100000)]\n"
         "path = np.clip(200 + np.cumsum(steps, axis=0), 0, 399).astype(float)"),
        "uavplan.postprocess.prune_floyd(g, path, radius=1.0)",
    ),
    "bspline (radius 1, 20000 waypoints)": (
        ("g = np.zeros((400, 400), bool); g[::23, ::29] = True\n"
         "t = np.linspace(0, 60 * np.pi, 20000)\n"
         "path = np.stack([200 + 150 * np.sin(t) * np.cos(t / 40), 200 + 150 * np.cos(t)], 1)"),
        "uavplan.postprocess.bspline(g, path, radius=1.0, samples_per_segment=50)",
    ),
    "clearance (3D, 200^3, 1000 points far from the one obstacle)": (
        ("g = np.zeros((200, 200, 200), bool); g[0, 0, 0] = True\n"
         "path = 100 + np.random.default_rng(0).random((1000, 3))"),
        "uavplan.clearance(g, path)",
    ),
    "inflate (distance transform, 400^3)": (
        "g = uavplan.OccupancyGrid(np.zeros((400, 400, 400), bool))",
        "[g.inflate(3.0) for _ in range(10**6)]",
    ),
    "paper terrain (1000^3)": ("", "uavplan.maps.paper_3d(1, size=1000)"),
    "fusion (64 scenarios, 1200^2, parallel)": (
        ("g = np.zeros((1200, 1200), bool); g[600, 20:] = True\n"
         "f = uavplan.methods.fusion\n"
         "obs = [[f.MovingObstacle.bounce(radius=2.0, position=(300.0 + k, 600.0), velocity=(0.0, 1.0))] for k in range(64)]"),
        "f.run_fusion_many(g, (10, 10), (1190, 1190), obs)",
    ),
}

# Python's own SIGINT handler first: a run started as a background job inherits SIGINT ignored.
CHILD = """
import signal, sys, threading, time
import numpy as np
import uavplan
signal.signal(signal.SIGINT, signal.default_int_handler)
{setup}
fired = []
def fire():
    fired.append(time.perf_counter())
    signal.raise_signal(signal.SIGINT)
threading.Timer(0.5, fire).start()
t0 = time.perf_counter()
try:
    {call}
except KeyboardInterrupt:
    print("latency", time.perf_counter() - fired[0])
else:
    print("finished", time.perf_counter() - t0)
"""


def latency(setup: str, call: str) -> float | str:
    code = CHILD.format(setup=setup, call=call)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=False)
    words = out.stdout.split()
    if out.returncode != 0 or len(words) != 2:
        return f"failed ({out.returncode}): {out.stderr.strip().splitlines()[-1:]}"
    if words[0] != "latency":
        return f"finished in {float(words[1]):.2f} s before the signal"
    return float(words[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--only", nargs="*", default=None, help="names (substrings) of the calls to run")
    args = parser.parse_args()
    print(f"| call | signal -> KeyboardInterrupt (median of {args.repeats}) |")
    print("|---|---|")
    for name, (setup, call) in CALLS.items():
        if args.only and not any(o in name for o in args.only):
            continue
        runs = [latency(setup, call) for _ in range(args.repeats)]
        times = [r for r in runs if isinstance(r, float)]
        problems = [r for r in runs if isinstance(r, str)]
        cell = f"{statistics.median(times) * 1e3:.0f} ms (max {max(times) * 1e3:.0f} ms)" if times else ""
        print(f"| {name} | {cell} {'; '.join(problems)} |", flush=True)


if __name__ == "__main__":
    main()
