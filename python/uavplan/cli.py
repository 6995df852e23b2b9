"""The ``uavplan`` command line: plan on a map file, reproduce the paper's tables."""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Optional

__all__ = ["main"]


def _cell(text: str) -> tuple[int, ...]:
    try:
        cell = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected integers separated by commas such as 3,4 or 3,4,5, got {text!r}") from None
    if len(cell) not in (2, 3):
        raise argparse.ArgumentTypeError(f"expected 2 or 3 coordinates, got {text!r}")
    return cell


def _load_map(path: str):
    """(grid, metric frame or None) of a map file: MovingAI .map/.3dmap, a .npy array (nonzero =
    blocked), a ROS map_server .yaml or an OctoMap .bt/.ot (those two carry their frame)."""
    from . import maps

    p = Path(path)
    if p.suffix == ".npy":
        import numpy as np

        return np.load(p, allow_pickle=False), None
    if p.suffix in (".yaml", ".yml"):
        m = maps.load_ros_map(p)
        return m.grid, m.frame
    if p.suffix in (".bt", ".ot"):
        m = maps.load_octomap(p)
        return m.grid, m.frame
    return maps.load_movingai(p), None


METHODS = ("shortest", "astar", "traditional_2d", "improved_2d", "plan_3d", "mission_3d")
OUTPUTS = {".plan": "QGroundControl plan", ".waypoints": "MAVLink QGC WPL 110", ".geojson": "GeoJSON route"}


def _plan(args: argparse.Namespace) -> int:
    grid, frame = _load_map(args.map)
    grid = _with_layers(args, grid, frame)
    result, waypoints, curve = _run_method(args, grid)
    print(f"method:     {args.method}" + (f" ({result.algorithm})" if hasattr(result, "algorithm") else ""))
    print(f"status:     {result.status}")
    if result.found:
        if hasattr(result, "cost"):
            print(f"cost:       {result.cost:.6f}")
        print(f"length:     {result.length:.6f}")
        print(f"turning:    {result.turning_angle_deg:.1f} deg")
        print(f"clearance:  {result.min_clearance:.4f} cells")
    if hasattr(result, "expanded"):
        print(f"expanded:   {result.expanded}")
    print(f"time:       {result.elapsed_s * 1e3:.3f} ms")
    if not result.found:
        return 1
    if args.out is not None or args.vehicle is not None:
        return _fly(args, frame, waypoints, curve)
    return 0


def _with_layers(args: argparse.Namespace, grid, frame):
    """The grid to plan on: ``--geofence`` zones blocked (no-fly), and with ``--costs`` a
    :class:`uavplan.CostGrid` of those costs, ``inf`` where the map or a zone blocks."""
    import numpy as np

    if args.geofence is None and args.costs is None:
        return grid
    blocked = np.asarray(grid) != 0
    if args.geofence is not None:
        from .costs import geofence

        blocked = blocked | np.isinf(geofence(blocked.shape, _earth(args, frame, "--geofence"), args.geofence))
    if args.costs is None:
        return blocked
    if args.method not in ("shortest", "astar"):
        raise ValueError(f"--costs: plan on a cost grid with --method shortest or astar, not {args.method}")
    from . import CostGrid

    costs = np.load(args.costs, allow_pickle=False)
    if costs.shape != blocked.shape:
        raise ValueError(f"--costs: {args.costs.name} has shape {costs.shape}, the map {blocked.shape}; index it like the map, [x, y]")
    return CostGrid(np.where(blocked, np.inf, costs.astype(np.float64)), model=args.cost_model)


def _earth(args: argparse.Namespace, frame, flag: str):
    """Where the map is on the Earth: ``--origin`` with the map's frame or ``--cell-size``."""
    from .geo import GeoFrame

    if args.origin is None:
        raise ValueError(f"{flag}: needs the map's place on the Earth, --origin LAT,LON,ALT")
    cell = args.cell_size if args.cell_size is not None else (frame.resolution if frame is not None else None)
    if cell is None:
        raise ValueError("--cell-size: this map has no metric frame; give the cell size in metres")
    lat, lon, alt = args.origin
    if frame is not None and args.cell_size is None:
        return GeoFrame.on_map(frame, lat, lon, alt)
    return GeoFrame(lat, lon, alt, cell)


def _run_method(args: argparse.Namespace, grid):
    """(result, mission waypoints, the path to fly) of ``--method``."""
    from . import methods
    from .search import astar, shortest_path

    if args.via and args.method != "mission_3d":
        raise ValueError("--via: only mission_3d visits waypoints")
    radius = args.radius
    if args.method == "shortest":
        r = shortest_path(grid, args.start, args.goal, corner_cutting=args.corner_cutting, radius=radius)
        return r, r.path, r.path
    if args.method == "astar":
        r = astar(grid, args.start, args.goal, heuristic=args.heuristic, corner_cutting=args.corner_cutting, radius=radius)
        return r, r.path, r.path
    if args.method == "traditional_2d":
        r = methods.traditional_2d(grid, args.start, args.goal, corner_cutting=args.corner_cutting, radius=radius)
        return r, r.raw, r.raw
    if args.method == "improved_2d":
        r = methods.improved_2d(grid, args.start, args.goal, corner_cutting=args.corner_cutting, radius=radius)
        return r, (r.pruned if r.pruned is not None else r.raw), r.path
    if args.method == "plan_3d":
        r = methods.plan_3d(grid, args.start, args.goal, radius=radius)
        return r, r.waypoints, r.path
    r = methods.mission_3d(grid, [args.start, *args.via, args.goal], radius=radius)
    return r, r.waypoints, r.path


def _fly(args: argparse.Namespace, frame, waypoints, curve) -> int:
    """The trajectory of ``--vehicle`` along the path and, with ``--out``, the mission file."""
    from . import export
    from .experiments.mission import QUADROTOR
    from .flight import Vehicle, time_parametrize

    cell = args.cell_size if args.cell_size is not None else (frame.resolution if frame is not None else None)
    if cell is None:
        raise ValueError("--cell-size: this map has no metric frame; give the cell size in metres")
    vehicle = QUADROTOR if args.vehicle is None else Vehicle(**args.vehicle)
    vertical = frame.vertical_resolution if frame is not None and args.cell_size is None else None
    trajectory = time_parametrize(curve, vehicle, cell_size=cell, vertical_cell=vertical)
    print(f"duration:   {trajectory.duration:.3f} s over {trajectory.length:.3f} m")
    print(f"feasible:   {'yes' if trajectory.feasible else 'no'}")
    for v in trajectory.violations[:10]:
        print(f"violation:  {v}")
    if len(trajectory.violations) > 10:
        print(f"violation:  ... {len(trajectory.violations) - 10} more")
    if args.out is None:
        return 0 if trajectory.feasible else 3
    kind = args.out.suffix
    if kind not in OUTPUTS:
        raise ValueError(f"--out: expected a file ending in {', '.join(OUTPUTS)}, got {args.out.name!r}")
    earth = _earth(args, frame, "--out")
    altitude = {"altitude": args.altitude} if waypoints.shape[1] == 2 else {}
    if kind == ".waypoints":
        export.write_waypoints(waypoints, earth, args.out, takeoff_altitude=args.altitude, end="land", **altitude)
    elif kind == ".plan":
        export.write_qgc_plan(
            waypoints, earth, args.out, cruise_speed=vehicle.max_speed, takeoff_altitude=args.altitude, end="land",
            geofence=args.geofence, **altitude,
        )
    else:
        export.write_geojson(trajectory, earth, args.out, altitude=args.altitude if waypoints.shape[1] == 2 else 0.0)
    print(f"written:    {args.out} ({OUTPUTS[kind]})")
    return 0 if trajectory.feasible else 3


def _floats(count: int):
    def parse(text: str) -> tuple[float, ...]:
        try:
            values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {count} numbers separated by commas, got {text!r}") from None
        if len(values) != count:
            raise argparse.ArgumentTypeError(f"expected {count} numbers separated by commas, got {text!r}")
        return values

    return parse


def _vehicle(text: str) -> dict:
    """``max_speed=5,max_accel=2,...``: the keyword arguments of :class:`uavplan.flight.Vehicle`."""
    out = {}
    for part in text.split(","):
        key, _, value = part.partition("=")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected name=number pairs such as max_speed=5,max_accel=2, got {part!r}") from None
    return out


def _reproduce(args: argparse.Namespace) -> int:
    from . import experiments

    tables = [t.strip() for t in args.tables.split(",") if t.strip()]
    if args.seeds is not None:
        return _reproduce_seeds(args, tables)
    command = "uavplan reproduce" + (" --quick" if args.quick else "") + (f" --seed {args.seed}" if args.seed else "")
    with _executor(args.scheduler) as executor:
        result = experiments.reproduce(
            tables,
            out=args.out,
            quick=args.quick,
            seed=args.seed,
            executor=executor,
            progress=not args.quiet,
            movingai=args.movingai,
            echo=lambda text: print(text + "\n", flush=True),
            command=command,
        )
    print("Report times: " + ", ".join(f"{r.name} {r.seconds:.1f} s" for r in result.reports if r.status == "done"))
    print(f"Total: {result.seconds:.1f} s for {len(result.reports)} reports ({len(result.skipped)} skipped, {len(result.failed)} failed).")
    if args.out is not None:
        print(f"Written to {args.out}: summary.md, claims.json and every report's CSV files and figures.")
    if result.failed:
        print("Failed: " + ", ".join(f"{r.name} ({r.message.strip().splitlines()[-1]})" for r in result.failed), file=sys.stderr)
        return 1
    return 0


def _reproduce_seeds(args: argparse.Namespace, tables: list[str]) -> int:
    from . import experiments

    if args.seed:
        raise ValueError("--seed and --seeds: choose one")
    seeds = _seed_list(args.seeds)
    command = "uavplan reproduce" + (" --quick" if args.quick else "") + f" --seeds {','.join(map(str, seeds))}"
    with _executor(args.scheduler) as executor:
        record, runs = experiments.reproduce_seeds(
            tables,
            out=args.out,
            seeds=seeds,
            quick=args.quick,
            executor=executor,
            progress=not args.quiet,
            movingai=args.movingai,
            echo=lambda text: print(text, flush=True),
            command=command,
        )
    print(experiments.claims.stability_line(record))
    if args.out is not None:
        print(f"Written to {args.out}: stability.md, stability.json and claims-seed<N>.json for every seed.")
    failed = sorted({r.name for run in runs for r in run.failed})
    if failed:
        print("Failed: " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


def _seed_list(text: str) -> list[int]:
    try:
        seeds = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise ValueError(f"--seeds: expected comma-separated integers such as 0,1,2, got {text!r}") from None
    if not seeds:
        raise ValueError(f"--seeds: expected at least one seed, got {text!r}")
    return seeds


class _executor:
    """The Dask executor of ``--scheduler ADDRESS`` (closed afterwards), or None for local runs."""

    def __init__(self, address: Optional[str]) -> None:
        self.address, self.client = address, None

    def __enter__(self):
        if self.address is None:
            return None
        try:
            from dask.distributed import Client
        except ModuleNotFoundError:
            raise ModuleNotFoundError("--scheduler: needs dask.distributed; install it with pip install 'uavplan[dask]'") from None
        self.client = Client(self.address)
        return self.client.get_executor()

    def __exit__(self, *exc: object) -> None:
        if self.client is not None:
            self.client.close()


def _claims(args: argparse.Namespace) -> int:
    from .experiments import claims_markdown, load_claims
    from .experiments.claims import run_times_line
    from .experiments.runner import GROUPS

    if args.all and args.baselines:
        raise ValueError("--all and --baselines: choose one table")
    which = "baselines" if args.baselines else "all" if args.all else "headline"
    reports = GROUPS["baselines"] if args.baselines else None
    beside = Path(args.claims).with_name("stability.json")
    seeds = load_claims(beside) if beside.is_file() else None
    table = claims_markdown(load_claims(args.claims), headline_only=not args.all, reports=reports, stability=seeds)
    if args.update is None:
        print(table)
        return 0
    path = Path(args.update)
    text = _replace_block(path, path.read_text(encoding="utf-8"), CLAIM_BLOCKS[which], table)
    quick = Path(args.claims).with_name("claims-quick.json")
    if which == "headline" and RUN_TIMES[0] in text and quick.is_file():
        text = _replace_block(path, text, RUN_TIMES, run_times_line(load_claims(args.claims), load_claims(quick)))
    path.write_text(text, encoding="utf-8")
    print(f"updated the claim table in {path}")
    return 0


def _replace_block(path: Path, text: str, markers: tuple[str, str], body: str) -> str:
    start_marker, end_marker = markers
    start, end = text.find(start_marker), text.find(end_marker)
    if start < 0 or end < start:
        raise ValueError(f"--update: {path} has no {start_marker} ... {end_marker} block")
    return text[: start + len(start_marker)] + "\n" + body + "\n" + text[end:]


# The generated claim tables sit between these lines: the README's headline claims, its
# baselines comparisons, and docs/interpretation.md's list of every claim.
CLAIM_BLOCKS = {
    "headline": ("<!-- claims: generated by `uavplan claims docs/results/claims.json --update README.md` -->", "<!-- end of claims -->"),
    "baselines": (
        "<!-- baselines: generated by `uavplan claims docs/results/claims.json --baselines --update docs/guide/baselines.md` -->",
        "<!-- end of baselines -->",
    ),
    "all": (
        "<!-- all claims: generated by `uavplan claims docs/results/claims.json --all --update docs/interpretation.md` -->",
        "<!-- end of all claims -->",
    ),
}
# The README's set-up times, from claims.json and the quick run's claims-quick.json beside it
# (updated with the headline claims).
RUN_TIMES = ("<!-- run times: generated by `uavplan claims docs/results/claims.json --update README.md` -->", "<!-- end of run times -->")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="uavplan", description="UAV path planning on occupancy grids.")
    sub = parser.add_subparsers(dest="command", required=True)

    plan = sub.add_parser(
        "plan",
        help="plan one path on a map (MovingAI, .npy, ROS .yaml, OctoMap .bt/.ot); optionally fly it and write a mission file",
    )
    plan.add_argument("map", help="a MovingAI .map/.3dmap, a .npy array (nonzero = blocked), a ROS map_server .yaml or an OctoMap .bt/.ot")
    plan.add_argument("--start", type=_cell, required=True, help="start cell, x,y or x,y,z")
    plan.add_argument("--goal", type=_cell, required=True, help="goal cell, x,y or x,y,z")
    plan.add_argument("--via", type=_cell, action="append", default=[], help="a waypoint between them (mission_3d; repeat)")
    plan.add_argument(
        "--method",
        default="shortest",
        choices=METHODS,
        help="shortest (default: uavplan.shortest_path, jump-point search in 2D), astar, the paper's methods 1 "
        "(traditional_2d, improved_2d) and 3 (plan_3d, mission_3d)",
    )
    plan.add_argument("--radius", type=float, default=0.0, help="UAV radius in cells: every returned path keeps it")
    plan.add_argument(
        "--costs",
        type=Path,
        default=None,
        help="a .npy of costs per unit length indexed like the map [x, y] (inf = blocked): plan on uavplan.CostGrid "
        "(--method shortest or astar); the map's blocked cells stay blocked",
    )
    plan.add_argument("--cost-model", default="mean", choices=("mean", "enter"), help="how --costs price a step (default mean)")
    plan.add_argument(
        "--geofence",
        type=Path,
        default=None,
        help="a GeoJSON file of WGS84 no-fly polygons (needs --origin): every cell whose square meets one is blocked, "
        "and a .plan --out carries them as exclusion polygons (uavplan[geofence])",
    )
    plan.add_argument("--corner-cutting", action="store_true", help="allow diagonal moves past blocked corners")
    plan.add_argument(
        "--heuristic",
        default="octile",
        choices=("octile", "euclidean", "manhattan", "chebyshev", "zero"),
        help="for --method astar: octile, euclidean, chebyshev and zero are admissible and give a shortest path; "
        "manhattan overestimates diagonal moves, so its path may be longer than the shortest",
    )
    plan.add_argument(
        "--vehicle",
        type=_vehicle,
        default=None,
        help="fly the path: uavplan.flight.Vehicle limits as max_speed=5,max_accel=2,max_climb_rate=2,max_descent_rate=1[,...] "
        "(default with --out: a small quadrotor); prints the trajectory's duration and every limit it breaks "
        "(exit code 3 when it breaks one)",
    )
    plan.add_argument("--cell-size", type=float, default=None, help="metres per cell (default: the map's own resolution)")
    plan.add_argument("--origin", type=_floats(3), default=None, help="LAT,LON,ALT of the map frame's origin (cell 0,0 without a frame)")
    plan.add_argument("--altitude", type=float, default=10.0, help="metres above home for a 2D path and the takeoff (default 10)")
    plan.add_argument("--out", type=Path, default=None, help="write the mission: .plan (QGroundControl), .waypoints (QGC WPL 110) or .geojson")
    plan.set_defaults(run=_plan)

    rep = sub.add_parser("reproduce", help="reproduce the paper's tables as markdown, CSV and PNG figures")
    rep.add_argument(
        "--tables",
        default="all",
        help="comma-separated table numbers 1-11, report names and/or groups (baselines) (default: all)",
    )
    rep.add_argument("--out", type=Path, default=None, help="directory for summary.md, claims.json, CSV files and PNG figures")
    rep.add_argument("--quick", action="store_true", help="fewer seeded maps, scenarios and seeds, smaller 3D maps: every table in about a minute")
    rep.add_argument("--seed", type=int, default=0, help="base of every seeded generator (default 0: the published results)")
    rep.add_argument(
        "--seeds",
        default=None,
        help="comma-separated seeds (e.g. 0,1,2): run the reports once per seed and write every claim's verdict per seed "
        "to stability.md and stability.json",
    )
    rep.add_argument(
        "--movingai",
        type=Path,
        default=None,
        help="folder of the MovingAI benchmark (holding 3d/) for the movingai3d report; default $UAVPLAN_MOVINGAI_DIR",
    )
    rep.add_argument("--scheduler", default=None, help="run the seeded sweeps on this dask.distributed scheduler (uavplan[dask])")
    rep.add_argument("--quiet", action="store_true", help="no progress output")
    rep.set_defaults(run=_reproduce)

    cl = sub.add_parser("claims", help="the paper's claims of a claims.json as a markdown table")
    cl.add_argument(
        "claims", type=Path, help="a claims.json written by uavplan reproduce --out (with the stability.json beside it, if any)"
    )
    cl.add_argument("--all", action="store_true", help="every claim, not only the README's headline claims")
    cl.add_argument("--baselines", action="store_true", help="the verdicts of the baselines reports (the README's baselines table)")
    cl.add_argument("--update", type=Path, default=None, help="rewrite the generated claim table of this file (README.md, docs/interpretation.md)")
    cl.set_defaults(run=_claims)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the ``uavplan`` command line (``plan``, ``reproduce``, ``claims``).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 on success, 1 when ``plan`` found no path, 2 when a map, a cell or
        an option is refused (the error is printed to stderr).

    Raises
    ------
    SystemExit
        From argparse, for arguments it cannot parse and for ``--help``.

    Examples
    --------
    >>> from uavplan.cli import main
    >>> main(["plan", "tests/data/random-32-32-20.map", "--start", "0,0", "--goal", "31,31"])  # doctest: +ELLIPSIS
    method:     shortest (jps)
    status:     found
    ...
    0
    """
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ValueError, TypeError, IndexError, FileNotFoundError, ModuleNotFoundError) as exc:
        print(f"uavplan {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
