#!/usr/bin/env python3
"""Time uavplan.astar against the grid planners users would pick instead, on the same maps.

Peers: pyastar2d, python-tcod (tcod.path), pathfinding, scikit-image (skimage.graph.MCP_Geometric),
scipy.sparse.csgraph.dijkstra and networkx.astar_path, each run on the move rule(s) it can express:
no corner cutting (the MovingAI rule) and corner cutting allowed. Every returned path is checked
(free cells, 8/26-adjacent steps, the table's diagonal rule) and its cost compared with uavplan's.
How to run it and how to read the tables: benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import importlib.metadata
import itertools
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from abc import ABC, abstractmethod
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import uavplan
from uavplan.maps import load_movingai, load_movingai_scenarios, movingai_dir

CONVENTIONS = {False: "no-corner-cutting", True: "corner-cutting"}


@dataclass(frozen=True)
class Config:
    """What to run. The defaults are the full benchmark; `quick()` is the one-minute subset."""

    sizes: tuple[int, ...] = (256, 1024, 2048)
    densities: tuple[float, ...] = (0.2, 0.3)
    size_3d: int = 256
    density_3d: float = 0.2
    movingai_2d: tuple[str, ...] | None = None  # map stems; None = every .map with a .scen
    movingai_3d: tuple[str, ...] = ("Simple", "Complex", "DA1", "BC1", "A1")
    scenarios: int = 3  # scenario lines taken per MovingAI map: the longest ones, except ...
    # ... on these maps, where they are spread evenly through the file: their longest lines
    # take tcod over the cap (minutes per query).
    spread_scenarios: tuple[str, ...] = ("DA1", "BC1", "A1")
    repeat_small: int = 5
    repeat_large: int = 3
    large_cells: int = 512 * 512  # maps with at least this many cells get repeat_large runs
    cap_s: float = 60.0  # a peer whose single query takes longer is reported "skipped: > cap"
    networkx_max_cells: int = 512 * 512
    seed: int = 20240601
    include_3d: bool = True
    # One call from an array (setup included), the huge grid, the inner loop and threads.
    one_shot_sizes: tuple[int, ...] = (1024, 2048, 4096)
    one_shot_repeat: int = 3
    scipy_one_shot_max_cells: int = 2048 * 2048  # its graph of a 4096² map takes gigabytes
    large_size: int = 20000
    expansion_size: int = 2048
    expansion_repeat: int = 5
    many_queries: int = 16

    @classmethod
    def quick(cls) -> Config:
        return cls(
            sizes=(256,),
            size_3d=64,
            movingai_2d=("arena", "room-64-64-8", "Berlin_1_256"),
            movingai_3d=("Simple",),
            scenarios=1,
            repeat_small=3,
            repeat_large=1,
            one_shot_sizes=(1024,),
            one_shot_repeat=1,
            expansion_size=512,
            expansion_repeat=3,
            many_queries=8,
        )


# ----------------------------------------------------------------------------------------------
# Problems


@dataclass(frozen=True, eq=False)
class Query:
    start: tuple[int, ...]
    goal: tuple[int, ...]
    published: float | None = None  # MovingAI optimal length (no corner cutting)


@dataclass(frozen=True, eq=False)
class Problem:
    name: str
    origin: str
    blocked: np.ndarray  # bool, C-contiguous, indexed [x, y] or [x, y, z]; True = blocked
    queries: tuple[Query, ...]

    @property
    def cells(self) -> int:
        return self.blocked.size


def random_problem(size: int, density: float, ndim: int, seed: int) -> Problem:
    """Uniform random obstacles, the two opposite corner 2x2(x2) blocks cleared, corner to corner.

    If the goal is unreachable the next attempt of the same seed sequence is drawn, so the map
    is a deterministic function of (seed, ndim, size, density).
    """
    start, goal = (0,) * ndim, (size - 1,) * ndim
    attempt = 0
    while True:
        rng = np.random.default_rng([seed, ndim, size, round(density * 100), attempt])
        blocked = rng.random((size,) * ndim) < density
        blocked[(slice(0, 2),) * ndim] = False
        blocked[(slice(size - 2, size),) * ndim] = False
        # Reachable without corner cutting implies reachable with it (a superset of moves).
        if uavplan.astar(blocked, start, goal).found:
            return Problem(
                f"random {size}{'²' if ndim == 2 else '³'} {density:.0%}",
                f"uniform random, seed sequence [{seed}, {ndim}, {size}, "
                f"{round(density * 100)}, {attempt}]",
                blocked,
                (Query(start, goal),),
            )
        attempt += 1


def movingai_problems(cfg: Config, ndim: int) -> list[Problem]:
    """MovingAI maps with `cfg.scenarios` of their scenario lines each, smallest map first."""
    root = movingai_dir()
    if root is None:
        print("MovingAI maps not found (set UAVPLAN_MOVINGAI_DIR); skipping them", file=sys.stderr)
        return []
    problems = []
    if ndim == 2:
        maps = sorted((root / "2d").glob("*.map"))
        wanted = cfg.movingai_2d
    else:
        maps = [root / "3d" / f"{name}.3dmap" for name in cfg.movingai_3d]
        wanted = None
    for map_path in maps:
        stem = map_path.name.split(".")[0]
        if wanted is not None and stem not in wanted:
            continue
        scen_paths = sorted(map_path.parent.glob(stem + "*scen"))
        if len(scen_paths) != 1:
            print(f"{map_path}: expected one scenario file, found {scen_paths}", file=sys.stderr)
            continue
        scenarios = load_movingai_scenarios(scen_paths[0])
        k = min(cfg.scenarios, len(scenarios))
        if stem in cfg.spread_scenarios:
            chosen = [scenarios[len(scenarios) * (2 * i + 1) // (2 * k)] for i in range(k)]
            how = f"{k} lines evenly spaced through"
        else:
            chosen = sorted(scenarios, key=lambda s: -s.optimal)[:k]
            how = f"the {k} longest lines of"
        problems.append(
            Problem(
                stem,
                f"MovingAI {map_path.name}, {how} {scen_paths[0].name}",
                load_movingai(map_path),
                tuple(Query(tuple(s.start), tuple(s.goal), s.optimal) for s in chosen),
            )
        )
    return sorted(problems, key=lambda p: p.cells)


# ----------------------------------------------------------------------------------------------
# Moves and path checking (shared by every peer: one definition of each convention)


def directions(ndim: int) -> list[tuple[int, ...]]:
    """The 8 (2D) or 26 (3D) unit moves."""
    return [d for d in itertools.product((-1, 0, 1), repeat=ndim) if any(d)]


def shifted(free: np.ndarray, offset: tuple[int, ...]) -> np.ndarray:
    """out[p] = free[p + offset], False where p + offset leaves the grid."""
    out = np.zeros_like(free)
    src = tuple(slice(max(o, 0), n + min(o, 0)) for o, n in zip(offset, free.shape))
    dst = tuple(slice(max(-o, 0), n + min(-o, 0)) for o, n in zip(offset, free.shape))
    out[dst] = free[src]
    return out


def move_allowed(free: np.ndarray, move: tuple[int, ...], corner_cutting: bool) -> np.ndarray:
    """Cells from which `move` is legal: target free, and without corner cutting every cell of
    the move's axis-aligned bounding box free (MovingAI rule, api.md)."""
    if corner_cutting:
        return free & shifted(free, move)
    allowed = free.copy()
    for corner in itertools.product(*[(0, m) if m else (0,) for m in move]):
        if any(corner):
            allowed &= shifted(free, corner)
    return allowed


def grid_edges(blocked: np.ndarray, corner_cutting: bool) -> tuple[np.ndarray, ...]:
    """Undirected edge list (src, dst, weight) over C-order cell indices, one entry per pair."""
    free = ~blocked
    strides = np.array(free.strides) // free.itemsize
    src, dst, weight = [], [], []
    for move in directions(blocked.ndim):
        if move < (0,) * blocked.ndim:
            continue  # the reverse move adds the same pair
        cells = np.flatnonzero(move_allowed(free, move, corner_cutting))
        src.append(cells)
        dst.append(cells + int(np.dot(move, strides)))
        weight.append(np.full(cells.size, math.sqrt(np.count_nonzero(move))))
    return np.concatenate(src), np.concatenate(dst), np.concatenate(weight)


def check_path(
    path: np.ndarray | None, blocked: np.ndarray, query: Query, corner_cutting: bool
) -> tuple[str | None, float | None]:
    """(None, cost) for a valid path, else (what is wrong, None). Cost: 1/√2/√3 per step."""
    if path is None:
        return "no path returned", None
    p = np.asarray(path, dtype=np.int64)
    if p.ndim != 2 or p.shape[1] != blocked.ndim or len(p) == 0:
        return f"path has shape {p.shape}", None
    if tuple(p[0]) != query.start or tuple(p[-1]) != query.goal:
        return f"path runs {tuple(p[0])} -> {tuple(p[-1])}", None
    if (p < 0).any() or (p >= blocked.shape).any():
        return "path leaves the grid", None
    hit = np.flatnonzero(blocked[tuple(p.T)])
    if hit.size:
        return f"enters blocked cell {tuple(p[hit[0]])}", None
    steps = np.diff(p, axis=0)
    bad = np.flatnonzero((np.abs(steps) > 1).any(axis=1) | ~steps.any(axis=1))
    if bad.size:
        return f"step {tuple(p[bad[0]])} -> {tuple(p[bad[0] + 1])} is not a unit move", None
    if not corner_cutting:
        for corner in itertools.product((0, 1), repeat=blocked.ndim):
            cells = p[:-1] + steps * np.array(corner)
            cut = np.flatnonzero(blocked[tuple(cells.T)])
            if cut.size:
                return f"step {tuple(p[cut[0]])} -> {tuple(p[cut[0] + 1])} cuts a corner", None
    return None, float(np.sqrt(np.count_nonzero(steps, axis=1)).sum())


# ----------------------------------------------------------------------------------------------
# Peers: each times exactly its library call(s) and maps the result back to (x, y[, z]) cells.


@dataclass(frozen=True)
class Convention:
    short: str  # the table's "solves" column
    detail: str  # the legend: which API, which rules, which costs
    easier: bool = False  # a relaxed problem: its cost is not comparable with the optimum
    available: bool = True


def not_available(reason: str) -> Convention:
    return Convention("n/a", reason, available=False)


@dataclass(frozen=True)
class Run:
    seconds: float  # time.perf_counter around the library call(s)
    path: np.ndarray | None  # (N, ndim) cells in [x, y(, z)] order; None when nothing found
    nodes: int | None = None  # expansions, or nodes reached, as the library exposes them
    reported_cost: float | None = None  # the cost the library itself reports
    elapsed_s: float | None = None  # uavplan: PlanResult.elapsed_s
    generated: int | None = None  # uavplan: PlanResult.generated


class Peer(ABC):
    """One library: which conventions it can express, its build step and its timed query."""

    name = package = ""
    dims: tuple[int, ...] = (2,)
    nodes_kind: str | None = None  # what Run.nodes counts: "expanded", "reached", "settled"

    @abstractmethod
    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        """What this peer solves for the table's convention (or why it cannot)."""

    def skip_reason(self, problem: Problem) -> str | None:
        """Why this peer does not run on `problem` at all, or None."""
        return None

    @abstractmethod
    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        """The one-off conversion / graph building, timed separately from the queries."""

    @abstractmethod
    def solve(self, state: Any, query: Query, corner_cutting: bool) -> Run:
        """One query, timed around the library call(s) only; the path mapped back to ours."""


class UavplanPeer(Peer):
    name = package = "uavplan"
    dims = (2, 3)
    nodes_kind = "expanded"

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        costs = "1, √2, √3" if ndim == 3 else "1, √2"
        short = "corners cut" if corner_cutting else "MovingAI rule"
        return Convention(
            short, f"astar(corner_cutting={corner_cutting}), octile heuristic, costs {costs}"
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        return uavplan.OccupancyGrid(blocked)

    def solve(self, grid: Any, query: Query, corner_cutting: bool) -> Run:
        t0 = time.perf_counter()
        r = uavplan.astar(grid, query.start, query.goal, corner_cutting=corner_cutting)
        seconds = time.perf_counter() - t0
        return Run(
            seconds, r.path if r.found else None, r.expanded, r.cost, r.elapsed_s, r.generated
        )


class PyAstar2dPeer(Peer):
    name = package = "pyastar2d"

    def __init__(self) -> None:
        import pyastar2d

        self.lib = pyastar2d

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        if not corner_cutting:
            return not_available(
                "pyastar2d cannot forbid corner cutting: with allow_diagonal=True any diagonal "
                "into a free cell is taken, and allow_diagonal=False has no diagonals at all"
            )
        return Convention(
            "corners cut, diagonal costs 1 (easier problem)",
            "astar_path(allow_diagonal=True): every move costs the target cell's weight (1), so a "
            "diagonal costs 1, not √2; Chebyshev heuristic. An easier problem: its cost is the "
            "octile length of its path, expected above the optimum",
            easier=True,
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        # pyastar2d's (i, j) are plain array indices, so an [x, y] array takes (x, y) points.
        return np.where(blocked, np.inf, 1.0).astype(np.float32)

    def solve(self, weights: Any, query: Query, corner_cutting: bool) -> Run:
        t0 = time.perf_counter()
        path = self.lib.astar_path(weights, query.start, query.goal, allow_diagonal=True)
        seconds = time.perf_counter() - t0
        return Run(seconds, None if path is None else path.astype(np.int64))


class TcodPeer(Peer):
    """tcod.path with integer edge costs 10⁵·(1, √2, √3) rounded: its distances are int32."""

    name = package = "tcod"
    dims = (2, 3)
    nodes_kind = "reached"
    scale = 100_000

    def __init__(self) -> None:
        import tcod.path

        self.lib = tcod.path
        self.edge_cost = [round(self.scale * math.sqrt(k)) for k in (1, 2, 3)]

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        c1, c2, c3 = self.edge_cost
        costs = f"int costs {c1}, {c2}" + (f", {c3}" if ndim == 3 else "")
        if ndim == 2 and corner_cutting:
            return Convention(
                "corners cut", f"SimpleGraph(cardinal={c1}, diagonal={c2}) + Pathfinder, {costs}"
            )
        rule = (
            "each diagonal edge gated by a condition array (the source cells from which its "
            "bounding box is free; tcod tests a condition at the source) = MovingAI rule"
            if not corner_cutting
            else "no conditions: any move into a free cell"
        )
        heuristic = (
            f"; heuristic octile(x, y) + {c3 - c2}·|dz| (tcod adds z linearly; the largest "
            "admissible weight)"
            if ndim == 3
            else ""
        )
        return Convention(
            "corners cut" if corner_cutting else "MovingAI rule",
            f"CustomGraph with {3**ndim - 1} edges, {rule}; {costs}{heuristic}",
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        # tcod indexes arrays as given (order "C": index = (x, y)); in 3D order "F" reverses the
        # axes internally so that tcod's heuristic "z" is our z. Points stay (x, y[, z]).
        free = ~blocked
        cost = free.astype(np.int8)
        c1, c2, c3 = self.edge_cost
        if blocked.ndim == 2 and corner_cutting:
            return self.lib.SimpleGraph(cost=cost, cardinal=c1, diagonal=c2)
        graph = self.lib.CustomGraph(blocked.shape, order="F" if blocked.ndim == 3 else "C")
        for move in directions(blocked.ndim):
            axes = np.count_nonzero(move)
            if corner_cutting or axes == 1:
                graph.add_edge(move, self.edge_cost[axes - 1], cost=cost)
            else:
                condition = move_allowed(free, move, corner_cutting=False)
                graph.add_edge(move, self.edge_cost[axes - 1], cost=cost, condition=condition)
        graph.set_heuristic(cardinal=c1, diagonal=c2, z=c3 - c2 if blocked.ndim == 3 else 0)
        return graph

    def solve(self, graph: Any, query: Query, corner_cutting: bool) -> Run:
        t0 = time.perf_counter()
        pf = self.lib.Pathfinder(graph)
        pf.add_root(query.start)
        path = pf.path_to(query.goal)
        seconds = time.perf_counter() - t0
        distance = pf.distance
        unreached = np.iinfo(distance.dtype).max
        if distance[query.goal] == unreached:
            return Run(seconds, None)
        reached = int(np.count_nonzero(distance != unreached))
        return Run(seconds, path.astype(np.int64), reached, distance[query.goal] / self.scale)


class PathfindingPeer(Peer):
    name = package = "pathfinding"
    nodes_kind = "expanded"

    def __init__(self, cap_s: float) -> None:
        from pathfinding.core.diagonal_movement import DiagonalMovement
        from pathfinding.core.grid import Grid
        from pathfinding.finder.a_star import AStarFinder
        from pathfinding.finder.finder import ExecutionTimeException

        self.grid_type, self.finder_type = Grid, AStarFinder
        self.timeout = ExecutionTimeException
        self.movement = {
            False: DiagonalMovement.only_when_no_obstacle,
            True: DiagonalMovement.always,
        }
        self.cap_s = cap_s  # its finder's own time_limit enforces the cap

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        movement = "always" if corner_cutting else "only_when_no_obstacle"
        return Convention(
            "corners cut" if corner_cutting else "MovingAI rule",
            f"AStarFinder(diagonal_movement=DiagonalMovement.{movement}), octile heuristic, "
            "costs 1, √2; pure Python",
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        # Grid(matrix) reads matrix[y][x], > 0 = walkable; its nodes carry .x, .y as ours.
        grid = self.grid_type(matrix=(~blocked).T.astype(np.int8).tolist())
        finder = self.finder_type(
            diagonal_movement=self.movement[corner_cutting], time_limit=self.cap_s
        )
        return grid, finder

    def solve(self, state: Any, query: Query, corner_cutting: bool) -> Run:
        grid, finder = state
        grid.cleanup()  # find_path would do this inside the timed call
        grid.dirty = False
        start, goal = grid.node(*query.start), grid.node(*query.goal)
        t0 = time.perf_counter()
        try:
            nodes, runs = finder.find_path(start, goal, grid)
        except self.timeout:
            return Run(time.perf_counter() - t0, None)
        seconds = time.perf_counter() - t0
        path = np.array([(n.x, n.y) for n in nodes], dtype=np.int64) if nodes else None
        return Run(seconds, path, runs, goal.g if nodes else None)


class SkimagePeer(Peer):
    name = package = "scikit-image"
    nodes_kind = "reached"

    def __init__(self) -> None:
        from skimage.graph import MCP_Geometric

        self.mcp = MCP_Geometric

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        if not corner_cutting:
            return not_available(
                "scikit-image's MCP has no move rule beyond cell costs: a diagonal is taken "
                "whenever its target cell is passable"
            )
        return Convention(
            "corners cut",
            "MCP_Geometric(costs, fully_connected=True).find_costs([start], [goal]) + traceback: "
            "Dijkstra without heuristic; a move costs its length × the mean of its two cell costs "
            "(1, √2 here); constructing the MCP (O(cells)) is part of each query",
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        return np.where(blocked, np.inf, 1.0)  # inf = impassable; indexed [x, y] like ours

    def solve(self, costs: Any, query: Query, corner_cutting: bool) -> Run:
        t0 = time.perf_counter()
        mcp = self.mcp(costs, fully_connected=True)
        cumulative, _ = mcp.find_costs([query.start], [query.goal])
        path = mcp.traceback(query.goal)
        seconds = time.perf_counter() - t0
        cost = float(cumulative[query.goal])
        if not math.isfinite(cost):
            return Run(seconds, None)
        reached = int(np.count_nonzero(np.isfinite(cumulative)))
        return Run(seconds, np.array(path, dtype=np.int64), reached, cost)


class ScipyPeer(Peer):
    name = package = "scipy"
    nodes_kind = "settled"

    def __init__(self) -> None:
        from scipy.sparse import coo_array
        from scipy.sparse.csgraph import dijkstra

        self.coo, self.dijkstra = coo_array, dijkstra

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        return Convention(
            "corners cut" if corner_cutting else "MovingAI rule",
            "csgraph.dijkstra(graph, indices=start, return_predecessors=True) on a CSR graph of "
            "the convention's moves (costs 1, √2; built once per map, build time separate); "
            "single-source with no early exit, so it settles every reachable cell",
        )

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        src, dst, weight = grid_edges(blocked, corner_cutting)
        n = blocked.size
        coo = self.coo(
            (
                np.concatenate([weight, weight]),
                (np.concatenate([src, dst]), np.concatenate([dst, src])),
            ),
            shape=(n, n),
        )
        return coo.tocsr(), blocked.shape

    def solve(self, state: Any, query: Query, corner_cutting: bool) -> Run:
        graph, shape = state
        source = int(np.ravel_multi_index(query.start, shape))
        target = int(np.ravel_multi_index(query.goal, shape))
        t0 = time.perf_counter()
        distance, predecessors = self.dijkstra(graph, indices=source, return_predecessors=True)
        seconds = time.perf_counter() - t0
        if not math.isfinite(distance[target]):
            return Run(seconds, None)
        cells = [target]
        while cells[-1] != source:
            cells.append(int(predecessors[cells[-1]]))
        path = np.stack(np.unravel_index(np.array(cells[::-1]), shape), axis=1).astype(np.int64)
        settled = int(np.count_nonzero(np.isfinite(distance)))
        return Run(seconds, path, settled, float(distance[target]))


class NetworkxPeer(Peer):
    name = package = "networkx"

    def __init__(self, max_cells: int) -> None:
        import networkx

        self.lib = networkx
        self.max_cells = max_cells

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        return Convention(
            "corners cut" if corner_cutting else "MovingAI rule",
            "astar_path(graph, heuristic=octile, weight='weight') on an nx.Graph of the "
            "convention's moves (costs 1, √2; built once per map, build time separate)",
        )

    def skip_reason(self, problem: Problem) -> str | None:
        if problem.cells > self.max_cells:
            return f"skipped: map > {self.max_cells} cells (networkx runs on small maps only)"
        return None

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        src, dst, weight = grid_edges(blocked, corner_cutting)
        graph = self.lib.Graph()
        graph.add_weighted_edges_from(zip(src.tolist(), dst.tolist(), weight.tolist()))
        return graph, blocked.shape

    def solve(self, state: Any, query: Query, corner_cutting: bool) -> Run:
        graph, shape = state
        height = shape[1]

        def octile(u: int, v: int) -> float:
            dx, dy = abs(u // height - v // height), abs(u % height - v % height)
            return max(dx, dy) + (math.sqrt(2.0) - 1.0) * min(dx, dy)

        source = int(np.ravel_multi_index(query.start, shape))
        target = int(np.ravel_multi_index(query.goal, shape))
        t0 = time.perf_counter()
        try:
            cells = self.lib.astar_path(graph, source, target, heuristic=octile, weight="weight")
        except self.lib.NetworkXNoPath:
            return Run(time.perf_counter() - t0, None)
        seconds = time.perf_counter() - t0
        path = np.stack(np.unravel_index(np.array(cells), shape), axis=1).astype(np.int64)
        return Run(seconds, path)


def make_peers(cfg: Config) -> tuple[list[Peer], dict[str, str]]:
    """The peers whose library imports (uavplan first: it is the reference), and why others not."""
    factories = [
        (UavplanPeer.name, UavplanPeer),
        (TcodPeer.name, TcodPeer),
        (PathfindingPeer.name, lambda: PathfindingPeer(cfg.cap_s)),
        (SkimagePeer.name, SkimagePeer),
        (ScipyPeer.name, ScipyPeer),
        (NetworkxPeer.name, lambda: NetworkxPeer(cfg.networkx_max_cells)),
        (PyAstar2dPeer.name, PyAstar2dPeer),
    ]
    peers, missing = [], {}
    for name, factory in factories:
        try:
            peers.append(factory())
        except ImportError as exc:
            missing[name] = str(exc)
            print(f"{name} is not installed ({exc}); skipping it", file=sys.stderr)
    return peers, missing


# ----------------------------------------------------------------------------------------------
# Running and recording


@dataclass
class QueryRecord:
    start: tuple[int, ...]
    goal: tuple[int, ...]
    times_s: list[float]  # every run; the table uses the best
    best_s: float
    nodes: int | None
    cost: float | None  # 1/√2/√3 length of the returned path (None: invalid or none)
    reported_cost: float | None
    optimal: float | None  # uavplan's cost under the same convention
    published: float | None
    invalid: str | None  # why the path failed the check
    elapsed_s: float | None = None
    generated: int | None = None


@dataclass
class Row:
    problem: str
    origin: str
    ndim: int
    shape: tuple[int, ...]
    convention: str
    peer: str
    solves: str
    easier: bool
    status: str  # "ok", "n/a", or the reason it did not run
    nodes_kind: str | None
    build_s: float | None = None
    queries: list[QueryRecord] = field(default_factory=list)

    @property
    def time_s(self) -> float:
        return sum(q.best_s for q in self.queries)


def timed_runs(
    peer: Peer, state: Any, query: Query, corner_cutting: bool, repeats: int, cap_s: float
) -> list[Run]:
    """Up to `repeats` runs, fewer when the next one would take the query past `cap_s` in total.

    Garbage collection is off during each timed call (as timeit does); a collection runs before.
    """
    runs: list[Run] = []
    while len(runs) < repeats:
        gc.collect()
        gc.disable()
        try:
            run = peer.solve(state, query, corner_cutting)
        finally:
            gc.enable()
        runs.append(run)
        if run.seconds >= cap_s or sum(r.seconds for r in runs) + run.seconds > cap_s:
            break
    return runs


def run_problem(
    problem: Problem,
    corner_cutting: bool,
    peers: list[Peer],
    cfg: Config,
    cap_hits: dict[tuple[str, int, bool], int],
    repeats: int,
) -> list[Row]:
    ndim = problem.blocked.ndim
    rows: list[Row] = []
    optimal: list[float | None] = [None] * len(problem.queries)
    for peer in peers:
        if ndim not in peer.dims:
            continue
        conv = peer.convention(ndim, corner_cutting)
        row = Row(
            problem.name,
            problem.origin,
            ndim,
            problem.blocked.shape,
            CONVENTIONS[corner_cutting],
            peer.name,
            conv.short,
            conv.easier,
            "ok",
            peer.nodes_kind,
        )
        rows.append(row)
        if not conv.available:
            row.status = "n/a"
            continue
        key = (peer.name, ndim, corner_cutting)
        row.status = peer.skip_reason(problem) or (
            f"skipped: > cap ({cfg.cap_s:g} s on a map of {cap_hits[key]} cells)"
            if key in cap_hits and problem.cells >= cap_hits[key]
            else "ok"
        )
        if row.status != "ok":
            print(f"  {peer.name}: {row.status}", file=sys.stderr)
            continue
        try:
            t0 = time.perf_counter()
            state = peer.prepare(problem.blocked, corner_cutting)
            row.build_s = time.perf_counter() - t0
            for i, query in enumerate(problem.queries):
                runs = timed_runs(peer, state, query, corner_cutting, repeats, cfg.cap_s)
                best = min(runs, key=lambda r: r.seconds)
                if best.seconds >= cfg.cap_s:
                    row.status = f"skipped: > cap ({cfg.cap_s:g} s per query)"
                    cap_hits[key] = min(cap_hits.get(key, problem.cells), problem.cells)
                    row.queries.clear()
                    break
                invalid, cost = check_path(best.path, problem.blocked, query, corner_cutting)
                if peer.name == UavplanPeer.name:
                    optimal[i] = cost
                row.queries.append(
                    QueryRecord(
                        query.start,
                        query.goal,
                        [r.seconds for r in runs],
                        best.seconds,
                        best.nodes,
                        cost,
                        best.reported_cost,
                        optimal[i],
                        query.published,
                        invalid,
                        best.elapsed_s,
                        best.generated,
                    )
                )
            del state
        except Exception as exc:  # a peer failing (e.g. out of memory) must not end the benchmark
            row.status = f"error: {type(exc).__name__}: {exc}"
            row.queries.clear()
        print(f"  {peer.name}: {row.status}, {row.time_s * 1e3:.3g} ms", file=sys.stderr)
    return rows


# ----------------------------------------------------------------------------------------------
# Report


def fmt_ms(seconds: float) -> str:
    ms = seconds * 1e3
    return f"{ms:.3g}" if ms < 1000 else f"{ms:,.0f}"


def fmt_excess(excess: float) -> str:
    return f"{excess:+.2%}" if abs(excess) >= 1e-4 else f"{excess:+.1e}"


def vs_optimal(row: Row) -> str:
    """Per-query cost against uavplan's; the worst excess, and how many queries were optimal."""
    pairs = [(q.cost, q.optimal) for q in row.queries if q.cost is not None and q.optimal]
    if len(pairs) < len(row.queries):
        return "—"
    excess = [c / o - 1.0 for c, o in pairs]
    above = [e for e in excess if e > 1e-9]
    below = [e for e in excess if e < -1e-9]  # a uavplan bug, or a peer bending the rule
    parts = []
    if above:
        parts.append(f"{fmt_excess(max(above))}, non-optimal on {len(above)}/{len(excess)}")
    if below:
        parts.append(f"{fmt_excess(min(below))}, BELOW uavplan on {len(below)}/{len(excess)}")
    return "; ".join(parts) or "optimal"


def uavplan_check(row: Row) -> str:
    """uavplan's row: its cost against the MovingAI published optimum (no corner cutting)."""
    published = [(q.cost, q.published) for q in row.queries if q.published is not None]
    if row.convention != CONVENTIONS[False] or not published:
        return "reference"
    off = [
        c for c, p in published if c is None or not (abs(c - p) <= 0.005 or abs(c - p) <= 1e-5 * p)
    ]
    return (
        "reference, = published"
        if not off
        else f"reference, ≠ published on {len(off)}/{len(published)}"
    )


def table_rows(rows: list[Row], repeats_for: dict[str, int]) -> list[str]:
    lines = [
        ("| map | q | peer | solves | build ms | query ms | × uavplan | expanded | ns/exp | cost "
        "| vs optimal | path |"),
        "|---|---:|---|---|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    marks = {"reached": "†", "settled": "‡", "expanded": ""}
    for problem, group in itertools.groupby(rows, key=lambda r: r.problem):
        group = [r for r in group if r.status != "n/a"]
        base = next((r for r in group if r.peer == UavplanPeer.name and r.status == "ok"), None)
        for k, row in enumerate(group):
            name = problem if k == 0 else ""
            q = len(row.queries) or ""
            if row.status != "ok":
                lines.append(
                    f"| {name} | {q} | {row.peer} | {row.solves} | | {row.status} | | | | | | |"
                )
                continue
            runs = min(len(qr.times_s) for qr in row.queries)
            best_of = "" if runs >= repeats_for[problem] else f" (best of {runs})"
            ratio = f"{row.time_s / base.time_s:.3g}×" if base and base.time_s > 0 else "—"
            nodes = [qr.nodes for qr in row.queries]
            expanded = (
                f"{sum(nodes):,}{marks[row.nodes_kind]}"
                if row.nodes_kind and None not in nodes
                else "—"
            )
            ns = (
                f"{row.time_s / sum(nodes) * 1e9:.0f}"
                if row.nodes_kind == "expanded" and None not in nodes and sum(nodes)
                else ""
            )
            invalid = [qr.invalid for qr in row.queries if qr.invalid]
            valid = (
                "valid"
                if not invalid
                else f"INVALID ({len(invalid)}/{len(row.queries)}: {invalid[0]})"
            )
            costs = [qr.cost for qr in row.queries]
            cost = f"{sum(costs):.2f}" if None not in costs else "—"
            check = uavplan_check(row) if row.peer == UavplanPeer.name else vs_optimal(row)
            if row.easier and check not in ("—", "optimal"):
                check += " (easier problem)"
            build = fmt_ms(row.build_s) if row.build_s is not None else ""
            lines.append(
                f"| {name} | {q} | {row.peer} | {row.solves} | {build} | "
                f"{fmt_ms(row.time_s)}{best_of} | {ratio} | {expanded} | {ns} | {cost} | {check} "
                f"| {valid} |"
            )
    return lines


def summary_rows(rows: list[Row]) -> list[str]:
    """Geometric mean of peer time / uavplan time over the maps where both ran."""
    lines = [
        "| peer | maps run | geo-mean × uavplan | min × | max × | paths valid | optimal |",
        "|---|---:|---:|---:|---:|---|---|",
    ]
    base = {r.problem: r.time_s for r in rows if r.peer == UavplanPeer.name and r.status == "ok"}
    for peer in dict.fromkeys(r.peer for r in rows):
        ran = [r for r in rows if r.peer == peer and r.status == "ok" and base.get(r.problem)]
        if not ran:
            continue
        ratios = [r.time_s / base[r.problem] for r in ran]
        queries = [q for r in ran for q in r.queries]
        valid = sum(q.invalid is None for q in queries)
        optimal = sum(
            q.cost is not None and q.optimal is not None and abs(q.cost / q.optimal - 1) <= 1e-9
            for q in queries
        )
        lines.append(
            f"| {peer} | {len(ran)} | {math.exp(np.mean(np.log(ratios))):.3g}× | "
            f"{min(ratios):.3g}× | {max(ratios):.3g}× | {valid}/{len(queries)} | "
            f"{optimal}/{len(queries)} |"
        )
    return lines


def markdown(rows: list[Row], peers: list[Peer], repeats_for: dict[str, int], cfg: Config) -> str:
    out = []
    titles = {
        False: "no corner cutting (MovingAI rule: a diagonal needs every cell of its bounding box "
        "free)",
        True: "corner cutting allowed (a diagonal needs only its target cell free)",
    }
    for ndim in (2, 3):
        for corner_cutting in (False, True):
            part = [
                r for r in rows if r.ndim == ndim and r.convention == CONVENTIONS[corner_cutting]
            ]
            if not part:
                continue
            costs = "1, √2, √3 (26-connected)" if ndim == 3 else "1, √2 (8-connected)"
            out.append(f"\n## {ndim}D, {titles[corner_cutting]}; costs {costs}\n")
            legend = []
            for peer in peers:
                if ndim in peer.dims:
                    conv = peer.convention(ndim, corner_cutting)
                    legend.append(
                        f"- **{peer.name}**: {'n/a — ' if not conv.available else ''}{conv.detail}"
                    )
            out += legend
            out.append("")
            out += table_rows(part, repeats_for)
            out.append("")
            out += summary_rows(part)
    out.append(
        f"\nquery ms: sum over the map's queries (q) of the best of {cfg.repeat_small} runs "
        f"({cfg.repeat_large} on maps of ≥ {cfg.large_cells} cells; fewer where marked, to keep a "
        f"query within {cfg.cap_s:g} s). build ms: one-off conversion / graph building, not in "
        "query ms. expanded: uavplan's PlanResult.expanded, pathfinding's loop count; "
        "† nodes reached (finite distance) in tcod / scikit-image; ‡ cells settled by scipy's "
        "single-source Dijkstra. ns/exp = query time / expanded. cost: sum of the returned paths' "
        "1/√2/√3 lengths; vs optimal: against uavplan's cost for the same query and convention."
    )
    return "\n".join(out)


def versions(peers: list[Peer], missing: dict[str, str]) -> dict[str, str]:
    out = {"python": platform.python_version(), "numpy": np.__version__}
    for peer in peers:
        try:
            out[peer.name] = importlib.metadata.version(peer.package)
        except importlib.metadata.PackageNotFoundError:
            out[peer.name] = "unknown"
    out.update({name: f"not installed: {why}" for name, why in missing.items()})
    return out


def core_build() -> dict[str, Any]:
    """Which uavplan native module was timed: the lead rebuilds it in place during development."""
    path = Path(uavplan._core.__file__)
    return {
        "path": str(path),
        "modified": time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(path.stat().st_mtime)),
        "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
    }


def run_meta(script: str, argv: list[str] | None) -> dict[str, Any]:
    """What a benchmark run records about itself: its command line, the machine, the timed
    build, the date."""
    return {
        "command": " ".join([script] + (argv if argv is not None else sys.argv[1:])),
        "cpu": cpu_model(),
        "machine": f"{platform.system()} {platform.machine()}, Python {platform.python_version()}",
        "core_build": core_build(),
        "date": time.strftime("%Y-%m-%d %H:%M"),
    }


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def to_json(value: Any) -> Any:
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


# ----------------------------------------------------------------------------------------------
# Cost proportional to the work: one call from an array, a huge grid, the inner loop, threads


class TcodPath2dPeer(Peer):
    """tcod.path.path2d: tcod's one-call A* on an integer cost array (corners cut)."""

    name = "tcod.path2d"
    package = "tcod"

    def __init__(self) -> None:
        import tcod.path

        self.lib = tcod.path

    def convention(self, ndim: int, corner_cutting: bool) -> Convention:
        if not corner_cutting:
            return not_available("path2d has no move rule beyond cell costs")
        return Convention("corners cut", "path2d(cost, cardinal=100000, diagonal=141421)")

    def prepare(self, blocked: np.ndarray, corner_cutting: bool) -> Any:
        return (~blocked).astype(np.int8)

    def solve(self, cost: Any, query: Query, corner_cutting: bool) -> Run:
        t0 = time.perf_counter()
        path = self.lib.path2d(
            cost,
            start_points=[query.start],
            end_points=[query.goal],
            cardinal=100_000,
            diagonal=141_421,
        )
        seconds = time.perf_counter() - t0
        return Run(seconds, path.astype(np.int64) if len(path) else None)


@dataclass
class OneShotRecord:
    problem: str
    convention: str
    peer: str
    status: str  # "ok" or why it did not run
    times_s: list[float] = field(default_factory=list)  # setup + query, every run
    conversion_s: float | None = None  # uavplan: OccupancyGrid(array) alone, best run
    cost: float | None = None
    optimal: float | None = None
    invalid: str | None = None

    @property
    def best_s(self) -> float:
        return min(self.times_s)


def one_shot(cfg: Config) -> list[OneShotRecord]:
    """One call from a NumPy array, each library's own setup (conversion, graph) included."""
    factories = [UavplanPeer, TcodPath2dPeer, TcodPeer, PyAstar2dPeer, ScipyPeer]
    peers = []
    for factory in factories:
        try:
            peers.append(factory())
        except ImportError as exc:
            print(f"one-shot: {factory.name} not installed ({exc})", file=sys.stderr)
    records = []
    for size in cfg.one_shot_sizes:
        for density in cfg.densities:
            problem = random_problem(size, density, 2, cfg.seed)
            query = problem.queries[0]
            for corner_cutting in (False, True):
                print(f"one-shot {problem.name} [{CONVENTIONS[corner_cutting]}]", file=sys.stderr)
                optimal = None
                for peer in peers:
                    if not peer.convention(2, corner_cutting).available:
                        continue
                    rec = OneShotRecord(problem.name, CONVENTIONS[corner_cutting], peer.name, "ok")
                    records.append(rec)
                    if peer.name == ScipyPeer.name and problem.cells > cfg.scipy_one_shot_max_cells:
                        rec.status = f"skipped: map > {cfg.scipy_one_shot_max_cells} cells"
                        continue
                    for _ in range(cfg.one_shot_repeat):
                        gc.collect()
                        gc.disable()
                        try:
                            t0 = time.perf_counter()
                            run = peer.solve(peer.prepare(problem.blocked, corner_cutting), query,
                                             corner_cutting)
                            rec.times_s.append(time.perf_counter() - t0)
                        finally:
                            gc.enable()
                    if peer.name == UavplanPeer.name:
                        conversions = []
                        for _ in range(cfg.one_shot_repeat):
                            t0 = time.perf_counter()
                            uavplan.OccupancyGrid(problem.blocked)
                            conversions.append(time.perf_counter() - t0)
                        rec.conversion_s = min(conversions)
                    rec.invalid, rec.cost = check_path(run.path, problem.blocked, query,
                                                       corner_cutting)
                    if peer.name == UavplanPeer.name:
                        optimal = rec.cost
                    rec.optimal = optimal
    return records


LARGE_GRID_SCRIPT = """
import json, sys, time
import numpy as np
import uavplan
def peak():
    # VmHWM, not ru_maxrss: a child's ru_maxrss starts from its parent's peak.
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmHWM:"))
n = int(sys.argv[1])
blocked = np.zeros((n, n), dtype=bool)
blocked.fill(False)  # every page of the input touched, so that it counts before the call
before = peak()
start, goal = (n // 2, n // 2), (n // 2 + 5, n // 2)
t0 = time.perf_counter()
r = uavplan.astar(blocked, start, goal)
seconds = time.perf_counter() - t0
after = peak()
t0 = time.perf_counter()
uavplan.OccupancyGrid(blocked)
conversion = time.perf_counter() - t0
print(json.dumps({"seconds": seconds, "conversion_s": conversion, "expanded": r.expanded,
                  "found": r.found, "extra_peak_bytes": after - before,
                  "input_bytes": blocked.nbytes, "grid_bytes": (n + 2) ** 2,
                  "memory_bytes": r.memory_bytes}))
"""


def large_grid(cfg: Config) -> dict[str, Any]:
    """A few-expansion query on a huge free grid from an array, in a fresh process (peak RSS)."""
    print(f"large grid {cfg.large_size}²", file=sys.stderr)
    out = subprocess.run(
        [sys.executable, "-c", LARGE_GRID_SCRIPT, str(cfg.large_size)],
        check=True, capture_output=True, text=True,
    )
    return {"size": cfg.large_size, **json.loads(out.stdout)}


def paper_searches() -> list[tuple[str, dict[str, Any]]]:
    """The plain search and the paper's weightings as `_core.search` keywords."""
    return [
        ("plain A*, MovingAI rule", {}),
        ("plain A*, corners cut", {"corner_cutting": True}),
        ("method 1: obstacle ratio + dynamic weight, five directions, Euclidean h",
         {"heuristic": "euclidean", "weighting": "obstacle_ratio", "neighborhood": "five"}),
        ("obstacle ratio + dynamic weight, full neighbourhood, Euclidean h",
         {"heuristic": "euclidean", "weighting": "obstacle_ratio"}),
        ("method 2's global plan: distance ratio + dynamic weight", {"weighting": "distance_ratio"}),
        ("method 3's adaptive weight (2D, w 2 → 1)",
         {"weighting": "adaptive", "max_iterations": 10**7}),
    ]


def expansion_costs(cfg: Config) -> list[dict[str, Any]]:
    """ns per expansion on a prepared grid (its first search done before timing)."""
    problem = random_problem(cfg.expansion_size, 0.2, 2, cfg.seed)
    grid = uavplan.OccupancyGrid(problem.blocked)
    query = problem.queries[0]
    rows = []
    for label, keywords in paper_searches():
        print(f"expansions: {label}", file=sys.stderr)
        uavplan._core.search(grid, query.start, query.goal, **keywords)
        runs = [
            uavplan._core.search(grid, query.start, query.goal, **keywords)
            for _ in range(cfg.expansion_repeat)
        ]
        best = min(r[5] for r in runs)
        expanded = runs[0][3]
        rows.append({"search": label, "keywords": keywords, "expanded": expanded,
                     "cost": runs[0][2], "elapsed_s": [r[5] for r in runs],
                     "ns_per_expansion": best / expanded * 1e9})
    return rows


THREADS_SCRIPT = """
import json, sys, time
import numpy as np
import uavplan
blocked = np.load(sys.argv[1])
pairs = np.load(sys.argv[2])
grid = uavplan.OccupancyGrid(blocked)
starts, goals = [tuple(p) for p in pairs[:, 0]], [tuple(p) for p in pairs[:, 1]]
uavplan.astar_many(grid, starts, goals)
times = []
for _ in range(int(sys.argv[3])):
    t0 = time.perf_counter()
    uavplan.astar_many(grid, starts, goals)
    times.append(time.perf_counter() - t0)
print(json.dumps(times))
"""


def threads_speedup(cfg: Config, tmp: Path) -> dict[str, Any]:
    """astar_many on one prepared grid with RAYON_NUM_THREADS=1 and 2 (fresh processes)."""
    problem = random_problem(cfg.expansion_size, 0.2, 2, cfg.seed)
    rng = np.random.default_rng([cfg.seed, 7])
    free = np.argwhere(~problem.blocked)
    pairs = free[rng.integers(0, len(free), size=(cfg.many_queries, 2))]
    np.save(tmp / "blocked.npy", problem.blocked)
    np.save(tmp / "pairs.npy", pairs)
    out: dict[str, Any] = {"map": problem.name, "queries": cfg.many_queries}
    for threads in (1, 2):
        print(f"astar_many with {threads} thread(s)", file=sys.stderr)
        env = {**os.environ, "RAYON_NUM_THREADS": str(threads)}
        run = subprocess.run(
            [sys.executable, "-c", THREADS_SCRIPT, str(tmp / "blocked.npy"),
             str(tmp / "pairs.npy"), str(cfg.expansion_repeat)],
            check=True, capture_output=True, text=True, env=env,
        )
        out[f"threads_{threads}_s"] = json.loads(run.stdout)
    out["speedup"] = min(out["threads_1_s"]) / min(out["threads_2_s"])
    return out


def work_markdown(shots: list[OneShotRecord], large: dict[str, Any],
                  expansions: list[dict[str, Any]], threads: dict[str, Any],
                  cfg: Config) -> tuple[str, str]:
    """The headline tables of this section (the README shows the first, cut by :func:`readme_headline`) and the one-shot details."""
    out = ["\n## One call from a NumPy array (each library's own setup included)\n"]
    out.append(
        "Wall time of one query from a bool array: uavplan's `astar(array)` converts it; tcod, "
        "pyastar2d and scipy build their cost array or graph. Best of "
        f"{cfg.one_shot_repeat}. × fastest: uavplan / the fastest other peer solving the same "
        "rule (pyastar2d, whose diagonal costs 1, is not one); × pyastar2d: uavplan / "
        "pyastar2d. conversion: `OccupancyGrid(array)` as a share of uavplan's call.\n"
    )
    out += [
        ("| map | rule | uavplan ms | conversion | fastest other peer | its ms | × fastest "
        "| pyastar2d ms | × pyastar2d |"),
        "|---|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    detail = ["\n## One call from a NumPy array, every peer\n",
              "| map | rule | peer | one-shot ms | × uavplan | vs optimal | path |",
              "|---|---|---|---:|---:|---|---|"]
    key = lambda r: (r.problem, r.convention)
    for (problem, convention), group in itertools.groupby(shots, key=key):
        group = list(group)
        base = next(r for r in group if r.peer == UavplanPeer.name)
        ok = [r for r in group if r.status == "ok" and r.invalid is None]
        same = [r for r in ok if r.peer not in (UavplanPeer.name, PyAstar2dPeer.name)]
        fastest = min(same, key=lambda r: r.best_s, default=None)
        easy = next((r for r in ok if r.peer == PyAstar2dPeer.name), None)
        rule = "MovingAI rule" if convention == CONVENTIONS[False] else "corners cut"
        share = f"{base.conversion_s / base.best_s:.0%}" if base.conversion_s else ""
        out.append(
            f"| {problem} | {rule} | {fmt_ms(base.best_s)} | {share} | "
            + (f"{fastest.peer} | {fmt_ms(fastest.best_s)} | {base.best_s / fastest.best_s:.2f}× | "
               if fastest else "— | | | ")
            + (f"{fmt_ms(easy.best_s)} | {base.best_s / easy.best_s:.2f}× |" if easy else "— | |")
        )
        for r in group:
            if r.status != "ok":
                detail.append(f"| {problem} | {rule} | {r.peer} | {r.status} | | | |")
                continue
            check = "optimal" if r.cost and r.optimal and abs(r.cost / r.optimal - 1) <= 1e-9 else (
                f"{fmt_excess(r.cost / r.optimal - 1)}" if r.cost and r.optimal else "—")
            if r.peer == PyAstar2dPeer.name and check != "optimal":
                check += " (easier problem)"
            detail.append(
                f"| {problem} | {rule} | {r.peer} | {fmt_ms(r.best_s)} | "
                f"{r.best_s / base.best_s:.3g}× | {check} | {r.invalid or 'valid'} |"
            )
    n = large["size"]
    out += [
        f"\n## A short query on a huge grid: {n}² free cells from a NumPy array\n",
        ("| query | expanded | wall time incl. conversion | conversion alone | extra peak memory "
        "| input array | grid storage | search memory |"),
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        (f"| ({n // 2}, {n // 2}) → ({n // 2 + 5}, {n // 2}) | {large['expanded']} | "
        f"{large['seconds']:.3f} s | {large['conversion_s']:.3f} s | "
        f"{large['extra_peak_bytes'] / 1e6:,.0f} MB | {large['input_bytes'] / 1e6:,.0f} MB | "
        f"{large['grid_bytes'] / 1e6:,.0f} MB | {large['memory_bytes'] / 1e6:.1f} MB |"),
        ("\nExtra peak memory: the process's peak RSS after the call minus before it (the input "
        "array already in memory), measured in a fresh process."),
    ]
    out += [
        f"\n## Inner loop: ns per expansion on a prepared {cfg.expansion_size}² 20 % grid\n",
        "| search | expanded | ns / expansion |",
        "|---|---:|---:|",
    ]
    out += [f"| {r['search']} | {r['expanded']:,} | {r['ns_per_expansion']:.0f} |"
            for r in expansions]
    out.append(
        f"\nPlanResult.elapsed_s / expanded, best of {cfg.expansion_repeat}, corner to corner; "
        "the grid searched once before timing."
    )
    out += [
        f"\n## astar_many: {threads['queries']} queries on {threads['map']}\n",
        "| 1 thread | 2 threads | speed-up |",
        "|---:|---:|---:|",
        (f"| {min(threads['threads_1_s']) * 1e3:.0f} ms | {min(threads['threads_2_s']) * 1e3:.0f} ms "
        f"| {threads['speedup']:.2f}× |"),
        ("\nRAYON_NUM_THREADS sets the size of the parallel pool; best of "
        f"{cfg.expansion_repeat}, each in a fresh process."),
    ]
    return "\n".join(out), "\n".join(detail)


# ----------------------------------------------------------------------------------------------
# CLI


def parse_args(argv: list[str] | None) -> tuple[Config, Path, Path | None, bool]:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--quick", action="store_true", help="a small subset that runs in under a minute"
    )
    parser.add_argument(
        "--sizes", help="random 2D map sizes, comma-separated (default 256,1024,2048; quick 256)"
    )
    parser.add_argument("--no-3d", action="store_true", help="skip the 3D maps")
    parser.add_argument(
        "--repeat", type=int, help="runs per query, best taken (default 5 small / 3 large maps)"
    )
    parser.add_argument("--cap", type=float, help="per-query time cap in seconds (default 60)")
    parser.add_argument("--scenarios", type=int, help="scenario lines per MovingAI map (default 3)")
    parser.add_argument(
        "--out",
        type=Path,
        default=Path(__file__).resolve().parent / "results" / "peers.json",
        help="JSON results file; the markdown goes beside it as .md "
        "(default benchmarks/results/peers.json)",
    )
    parser.add_argument(
        "--update-readme",
        type=Path,
        help="rewrite the generated benchmark block of this README with the run's headline table",
    )
    parser.add_argument(
        "--recorded",
        action="store_true",
        help="with --update-readme: cut the headline from the recorded run (results/peers.md) and exit, without running",
    )
    args = parser.parse_args(argv)
    if args.recorded and args.update_readme is None:
        parser.error("--recorded: only with --update-readme README.md")
    cfg = Config.quick() if args.quick else Config()
    if args.sizes:
        try:
            sizes = tuple(int(s) for s in args.sizes.split(","))
        except ValueError:
            parser.error(
                f"--sizes: expected comma-separated integers like 256,1024, got {args.sizes!r}"
            )
        if min(sizes) < 4:
            parser.error(f"--sizes: every size must be at least 4, got {args.sizes!r}")
        cfg = replace(cfg, sizes=sizes)
    if args.repeat is not None:
        if args.repeat < 1:
            parser.error(f"--repeat: expected a positive integer, got {args.repeat}")
        cfg = replace(cfg, repeat_small=args.repeat, repeat_large=args.repeat)
    if args.cap is not None:
        if args.cap <= 0:
            parser.error(f"--cap: expected a positive number of seconds, got {args.cap}")
        cfg = replace(cfg, cap_s=args.cap)
    if args.scenarios is not None:
        if args.scenarios < 1:
            parser.error(f"--scenarios: expected a positive integer, got {args.scenarios}")
        cfg = replace(cfg, scenarios=args.scenarios)
    if args.no_3d:
        cfg = replace(cfg, include_3d=False)
    return cfg, args.out, args.update_readme, args.recorded


def problems(cfg: Config) -> Iterator[Problem]:
    for size in cfg.sizes:
        for density in cfg.densities:
            yield random_problem(size, density, 2, cfg.seed)
    yield from movingai_problems(cfg, 2)
    if cfg.include_3d:
        yield random_problem(cfg.size_3d, cfg.density_3d, 3, cfg.seed)
        yield from movingai_problems(cfg, 3)


def command(argv: list[str] | None) -> str:
    return " ".join(["python", "benchmarks/peers.py", *(sys.argv[1:] if argv is None else argv)])


README_START = "<!-- benchmarks: generated by `python benchmarks/peers.py --update-readme README.md` -->"
README_END = "<!-- end of benchmarks -->"


# The README shows the one-call table on the run's largest random maps and the machine line; the
# full tables are docs/benchmarks/peers.md (it includes results/peers.md).
README_SECTION = "## One call from a NumPy array (each library's own setup included)"


def readme_headline(recorded: str) -> str:
    """The README's benchmark headline, cut from a run's markdown (``results/peers.md``): the
    one-call section with only its rows on the largest random map, then the run's machine line."""
    section = recorded.split(README_SECTION, 1)[1].split("\n## ", 1)[0].strip().splitlines()
    rows = [line for line in section if line.startswith("| random ")]
    if not rows:
        raise SystemExit(f"no rows under {README_SECTION!r}")
    largest = max(int(row.split()[2].rstrip("²")) for row in rows)
    kept = [line for line in section if not line.startswith("| random ") or line.startswith(f"| random {largest}² ")]
    machine = next(line for line in recorded.splitlines() if line.startswith("Recorded run: "))
    return "\n".join([README_SECTION.replace("## ", "### ", 1), "", *kept, "", machine])


def update_readme(path: Path, recorded: str) -> None:
    """Replaces the README's generated block with the headline of a run's markdown."""
    text = path.read_text()
    head, sep, rest = text.partition(README_START)
    _, sep2, tail = rest.partition(README_END)
    if not sep or not sep2:
        raise SystemExit(f"{path}: no block between {README_START!r} and {README_END!r}")
    path.write_text(f"{head}{README_START}\n{readme_headline(recorded)}\n{README_END}{tail}")


def main(argv: list[str] | None = None) -> int:
    cfg, out, readme, recorded = parse_args(argv)
    if readme is not None and recorded:
        update_readme(readme, out.with_suffix(".md").read_text())
        return 0
    peers, missing = make_peers(cfg)
    build = core_build()
    started = time.perf_counter()
    rows: list[Row] = []
    repeats_for: dict[str, int] = {}
    cap_hits: dict[tuple[str, int, bool], int] = {}
    for problem in problems(cfg):
        repeats = cfg.repeat_large if problem.cells >= cfg.large_cells else cfg.repeat_small
        repeats_for[problem.name] = repeats
        for corner_cutting in (False, True):
            print(f"{problem.name} [{CONVENTIONS[corner_cutting]}]", file=sys.stderr)
            rows += run_problem(problem, corner_cutting, peers, cfg, cap_hits, repeats)
    with tempfile.TemporaryDirectory() as tmp:
        shots, large = one_shot(cfg), large_grid(cfg)
        expansions, threads = expansion_costs(cfg), threads_speedup(cfg, Path(tmp))
    headline, detail = work_markdown(shots, large, expansions, threads, cfg)
    machine = (
        f"Recorded run: `{command(argv)}` on {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores "
        f"({cpu_model()}), {platform.system()} {platform.machine()}, Python "
        f"{platform.python_version()}."
    )
    headline += "\n\n" + machine
    text = markdown(rows, peers, repeats_for, cfg) + "\n" + headline + "\n" + detail
    print(text)
    for name, why in missing.items():
        print(f"\n{name}: not installed here ({why}); not run.")
    meta = {
        "command": command(argv),
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "wall_s": time.perf_counter() - started,
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "versions": versions(peers, missing),
        "uavplan_core": build,
        "config": asdict(cfg),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    work = {
        "one_shot": [asdict(r) for r in shots],
        "large_grid": large,
        "expansions": expansions,
        "threads": threads,
        "headline_md": headline,
    }
    out.write_text(
        json.dumps(
            {"meta": meta, "rows": [asdict(r) for r in rows], "work": work},
            indent=1,
            default=to_json,
        )
    )
    out.with_suffix(".md").write_text(text + "\n")
    if readme is not None:
        update_readme(readme, text)
    print(f"\nwrote {out} and {out.with_suffix('.md')} in {meta['wall_s']:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
