"""The ``uavplan`` command line: plan on a map file, reproduce the paper's tables."""
from __future__ import annotations

import argparse
import functools
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

__all__ = ["main"]


def _point(text: str) -> tuple[float, ...]:
    """``--start``/``--goal``/``--via``: 2 or 3 numbers (cells, or metres with ``--units m``)."""
    try:
        point = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas such as 3,4 or 3,4,5, got {text!r}") from None
    if len(point) not in (2, 3):
        raise argparse.ArgumentTypeError(f"expected 2 or 3 coordinates, got {text!r}")
    return point


def _load_map(args: argparse.Namespace):
    """(grid, metric frame or None) of the map file: MovingAI .map/.3dmap, a .npy array
    (nonzero = blocked, or ``>= --threshold``), a ROS map_server .yaml or an OctoMap .bt/.ot
    (those two carry their frame); ``--threshold`` and ``--unknown-as-free`` where the format
    has values and unknown cells."""
    from . import OccupancyGrid, maps

    p = Path(args.map)
    if not p.is_file():
        raise FileNotFoundError(f"map: no such file {str(p)!r}")
    unknown = "free" if args.unknown_as_free else None
    if p.suffix == ".npy":
        import numpy as np

        values = np.load(p, allow_pickle=False)
        if args.threshold is None and unknown is None:
            return values, None
        return OccupancyGrid(values, threshold=args.threshold, unknown=unknown).to_numpy(), None
    if p.suffix in (".yaml", ".yml"):
        m = maps.load_ros_map(p, unknown_as_free=args.unknown_as_free)
        if args.threshold is None:
            return m.grid, m.frame
        if not 0 < args.threshold <= 100:
            raise ValueError(f"--threshold: a ROS map's values are 0..100 (-1 unknown); expected 0 < threshold <= 100, got {args.threshold}")
        grid = OccupancyGrid(m.occupancy, threshold=args.threshold, unknown=unknown or "blocked")
        return grid.to_numpy(), m.frame
    if args.threshold is not None:
        raise ValueError(f"--threshold: {p.name} is read as blocked or free; a threshold applies to .npy values and ROS maps")
    if p.suffix in (".bt", ".ot"):
        m = maps.load_octomap(p, unknown_as_free=args.unknown_as_free)
        return m.grid, m.frame
    if args.unknown_as_free:
        raise ValueError(f"--unknown-as-free: a MovingAI map such as {p.name} has no unknown cells")
    return maps.load_movingai(p), None


METHODS = ("shortest", "astar", "traditional_2d", "improved_2d", "plan_3d", "mission_3d")
OUTPUTS = {".plan": "QGroundControl plan", ".waypoints": "MAVLink QGC WPL 110", ".geojson": "GeoJSON route"}
#: ``--out`` suffixes that write the planned path itself (in the ``--units``) or its figure.
PATH_OUTPUTS = {".csv": "path, CSV", ".npy": "path, NumPy", ".png": "figure"}
CURVED = ("improved_2d", "plan_3d", "mission_3d")


@dataclass(frozen=True)
class _Query:
    """The ``plan`` command's arguments, every one checked before planning and in cells."""

    start: tuple[int, ...]
    goal: tuple[int, ...]
    via: tuple[tuple[int, ...], ...]
    radius: float
    max_curvature: Optional[float]
    metres: Any  # the MapFrame paths are written in with --units m, else None
    cell: Optional[float]  # metres per cell for flying, None when nothing is flown
    vehicle: Any
    earth: Any  # the GeoFrame of --origin, None when nothing needs it
    outputs: tuple[Path, ...]


def _plan(args: argparse.Namespace) -> int:
    grid, frame = _load_map(args)
    query = _checked(args, grid, frame)
    grid = _with_layers(args, grid, query.earth)
    result, waypoints, curve = _run_method(args, grid, query)
    print(f"method:     {args.method}" + (f" ({result.algorithm})" if hasattr(result, "algorithm") else ""))
    print(f"status:     {result.status}")
    if result.found:
        if hasattr(result, "cost"):
            print(f"cost:       {result.cost:.6f}")
        print(f"length:     {result.length:.6f} cells" + _also_metres(result.length, query.metres))
        print(f"turning:    {result.turning_angle_deg:.1f} deg")
        print(f"clearance:  {result.min_clearance:.4f} cells" + _also_metres(result.min_clearance, query.metres))
    elif getattr(result, "message", ""):
        print(f"message:    {result.message}")
    if hasattr(result, "expanded"):
        print(f"expanded:   {result.expanded}")
    print(f"time:       {result.elapsed_s * 1e3:.3f} ms")
    if not result.found:
        return 1
    for out in query.outputs:
        if out.suffix in PATH_OUTPUTS:
            _write_path(out, grid, curve, query.metres, f"{Path(args.map).name}: {args.method}")
    if query.vehicle is not None:
        return _fly(args, query, frame, grid, waypoints, curve)
    return 0


def _also_metres(cells: float, frame) -> str:
    """`` (x m)`` of a distance in cells with ``--units m``, else nothing."""
    return "" if frame is None else f" ({cells * frame.resolution:.4f} m)"


def _checked(args: argparse.Namespace, grid, frame) -> _Query:
    """Every ``plan`` argument checked against the map before any search (exit 2 on a bad one)."""
    import numpy as np

    from .experiments.mission import QUADROTOR

    shape = np.shape(grid)
    if args.units == "m":
        if frame is None:
            raise ValueError(
                f"--units m: {Path(args.map).name} has no metric frame (MovingAI and .npy maps are in cells); "
                "give cells, or a ROS .yaml / OctoMap map"
            )
        if args.cell_size is not None:
            raise ValueError(f"--cell-size: with --units m the map's frame gives the metres per cell ({frame.resolution} m)")
        if frame.ndim == 3 and frame.vertical_resolution != frame.resolution:
            raise ValueError("--units m: the map's cells are not cubes; give cells")
        to_cells = functools.partial(_metric_cell, frame=frame, shape=shape)
        scale = frame.resolution
    else:
        to_cells, scale = _integral_cell, 1.0
    if args.radius < 0 or not math.isfinite(args.radius):
        raise ValueError(f"--radius: expected a finite number >= 0 ({args.units}), got {args.radius}")
    if args.acceptance_radius < 0 or not math.isfinite(args.acceptance_radius):
        raise ValueError(f"--acceptance-radius: expected a finite number >= 0 (metres), got {args.acceptance_radius}")
    if args.via and args.method != "mission_3d":
        raise ValueError("--via: only mission_3d visits waypoints")
    if args.max_curvature is not None:
        if args.method not in CURVED:
            raise ValueError(f"--max-curvature: only {', '.join(CURVED)} smooth within a curvature bound, not {args.method}")
        if not (args.max_curvature > 0 and math.isfinite(args.max_curvature)):
            raise ValueError(f"--max-curvature: expected a finite number > 0 (1/{args.units}), got {args.max_curvature}")
    outputs = tuple(args.out)
    for out in outputs:
        _check_output(out, len(shape))
    missions = [o for o in outputs if o.suffix in OUTPUTS]
    vehicle = _vehicle_of(args.vehicle) if args.vehicle is not None else (QUADROTOR if missions else None)
    cell = None
    if vehicle is not None:
        cell = args.cell_size if args.cell_size is not None else (frame.resolution if frame is not None else None)
        if cell is None:
            raise ValueError("--cell-size: this map has no metric frame; give the cell size in metres")
    needs_earth = "--out" if missions else "--geofence" if args.geofence is not None else None
    return _Query(
        start=to_cells("--start", args.start),
        goal=to_cells("--goal", args.goal),
        via=tuple(to_cells("--via", v) for v in args.via),
        radius=args.radius / scale,
        max_curvature=None if args.max_curvature is None else args.max_curvature * scale,
        metres=frame if args.units == "m" else None,
        cell=cell,
        vehicle=vehicle,
        earth=None if needs_earth is None else _earth(args, frame, needs_earth),
        outputs=outputs,
    )


def _integral_cell(flag: str, point: tuple[float, ...]) -> tuple[int, ...]:
    """A point given in cells: integers (the cell's centre)."""
    if not all(v.is_integer() for v in point):
        raise ValueError(f"{flag}: cells are integers such as 3,4; got {_text(point)} (give metres with --units m)")
    return tuple(int(v) for v in point)


def _metric_cell(flag: str, point: tuple[float, ...], frame, shape: tuple[int, ...]) -> tuple[int, ...]:
    """The cell whose square (cube) holds ``point`` metres of the map's frame; outside the map
    is a ValueError naming the flag."""
    import numpy as np

    if len(point) != frame.ndim:
        raise ValueError(f"{flag}: this map's frame has {frame.ndim} axes, got {len(point)} coordinates {_text(point)} m")
    cell = tuple(int(v) for v in np.floor(frame.to_cells([point])[0] + 0.5))
    if not all(0 <= c < n for c, n in zip(cell, shape)):
        raise ValueError(f"{flag}: {_text(point)} m lies in cell {cell}, outside the map of {shape} cells")
    return cell


def _text(point: tuple[float, ...]) -> str:
    return ",".join(f"{v:g}" for v in point)


def _check_output(out: Path, ndim: int) -> None:
    """An ``--out`` file that can be written: a known suffix, an existing folder, and for a
    figure a 2D map and matplotlib."""
    import importlib.util

    if out.suffix not in OUTPUTS and out.suffix not in PATH_OUTPUTS:
        accepted = ", ".join([*PATH_OUTPUTS, *OUTPUTS])
        raise ValueError(f"--out: expected a file ending in {accepted}, got {out.name!r}")
    if not out.parent.is_dir():
        raise ValueError(f"--out: the folder {str(out.parent)!r} of {out.name} does not exist")
    if out.suffix == ".png":
        if ndim != 2:
            raise ValueError(f"--out: a figure ({out.name}) is drawn for 2D maps; write a 3D path as .csv or .npy")
        if importlib.util.find_spec("matplotlib") is None:
            raise ModuleNotFoundError(f"--out {out.name}: a figure needs matplotlib; install it with pip install 'uavplan[plot]'")


def _vehicle_of(limits: dict):
    """The :class:`uavplan.flight.Vehicle` of ``--vehicle``'s pairs; unknown or missing names
    and refused values are a ValueError naming ``--vehicle``."""
    import dataclasses

    from .flight import Vehicle

    names = [f.name for f in dataclasses.fields(Vehicle)]
    unknown = sorted(set(limits) - set(names))
    if unknown:
        raise ValueError(f"--vehicle: unknown limit(s) {', '.join(unknown)}; accepted: {', '.join(names)}")
    required = [f.name for f in dataclasses.fields(Vehicle) if f.default is dataclasses.MISSING]
    missing = [n for n in required if n not in limits]
    if missing:
        raise ValueError(f"--vehicle: missing {', '.join(missing)}; the limits {', '.join(required)} are required")
    try:
        return Vehicle(**limits)
    except ValueError as e:
        raise ValueError(f"--vehicle: {e}") from None


def _with_layers(args: argparse.Namespace, grid, earth):
    """The grid to plan on: ``--geofence`` zones blocked (no-fly), and with ``--costs`` a
    :class:`uavplan.CostGrid` of those costs, ``inf`` where the map or a zone blocks."""
    import numpy as np

    if args.geofence is None and args.costs is None:
        return grid
    blocked = np.asarray(grid) != 0
    if args.geofence is not None:
        from .costs import geofence

        blocked = blocked | np.isinf(geofence(blocked.shape, earth, args.geofence))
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


def _run_method(args: argparse.Namespace, grid, q: _Query):
    """(result, mission waypoints, the path to fly) of ``--method``."""
    from . import methods
    from .search import astar, shortest_path

    curvature = {} if q.max_curvature is None else {"max_curvature": q.max_curvature}
    if args.method == "shortest":
        r = shortest_path(grid, q.start, q.goal, corner_cutting=args.corner_cutting, radius=q.radius)
        return r, r.path, r.path
    if args.method == "astar":
        r = astar(grid, q.start, q.goal, heuristic=args.heuristic, corner_cutting=args.corner_cutting, radius=q.radius)
        return r, r.path, r.path
    if args.method == "traditional_2d":
        r = methods.traditional_2d(grid, q.start, q.goal, corner_cutting=args.corner_cutting, radius=q.radius)
        return r, r.raw, r.raw
    if args.method == "improved_2d":
        r = methods.improved_2d(grid, q.start, q.goal, corner_cutting=args.corner_cutting, radius=q.radius, **curvature)
        return r, (r.pruned if r.pruned is not None else r.raw), r.path
    if args.method == "plan_3d":
        r = methods.plan_3d(grid, q.start, q.goal, radius=q.radius, **curvature)
        return r, r.waypoints, r.path
    r = methods.mission_3d(grid, [q.start, *q.via, q.goal], radius=q.radius, **curvature)
    return r, r.waypoints, r.path


def _write_path(out: Path, grid, path, metres, title: str) -> None:
    """The planned path as CSV (a header naming the columns and their unit) or .npy, in metres
    of the map's frame with ``--units m`` (else cells), or its figure (:func:`uavplan.plot.plot_path`)."""
    import numpy as np

    points = np.asarray(path, dtype=np.float64)
    if out.suffix == ".png":
        import matplotlib

        matplotlib.use("Agg")
        from .plot import plot_path

        from ._core import CostGrid

        ax = plot_path(grid.occupancy if isinstance(grid, CostGrid) else grid, points, title=title)
        ax.figure.savefig(out, dpi=150, bbox_inches="tight")
        import matplotlib.pyplot as plt

        plt.close(ax.figure)
    else:
        values = points if metres is None else metres.to_metres(points)
        unit = "cell" if metres is None else "m"
        if out.suffix == ".npy":
            np.save(out, values)
        else:
            header = ",".join(f"{axis}_{unit}" for axis in "xyz"[: values.shape[1]])
            np.savetxt(out, values, delimiter=",", header=header, comments="", fmt="%.10g")
    print(f"written:    {out} ({PATH_OUTPUTS[out.suffix]}{'' if out.suffix == '.png' else ', ' + ('metres' if metres is not None else 'cells')})")


def _fly(args: argparse.Namespace, q: _Query, frame, grid, waypoints, curve) -> int:
    """The trajectory of the vehicle along the path and the ``--out`` mission files."""
    from . import export
    from .flight import time_parametrize

    vertical = frame.vertical_resolution if frame is not None and args.cell_size is None else None
    trajectory = time_parametrize(curve, q.vehicle, cell_size=q.cell, vertical_cell=vertical)
    print(f"duration:   {trajectory.duration:.3f} s over {trajectory.length:.3f} m")
    print(f"feasible:   {'yes' if trajectory.feasible else 'no'}")
    for v in trajectory.violations[:10]:
        print(f"violation:  {v}")
    if len(trajectory.violations) > 10:
        print(f"violation:  ... {len(trajectory.violations) - 10} more")
    altitude = {"altitude": args.altitude} if waypoints.shape[1] == 2 else {}
    # Legs shorter than the acceptance radius merge only where the merged leg keeps the radius.
    legs = {"acceptance_radius": args.acceptance_radius, "grid": grid, "radius": q.radius}
    missions = [o for o in q.outputs if o.suffix in (".plan", ".waypoints")]
    if missions:
        _print_legs(export.mission_waypoints(waypoints, q.earth, **legs), q.earth, args.acceptance_radius)
    for out in (o for o in q.outputs if o.suffix in OUTPUTS):
        if out.suffix == ".waypoints":
            export.write_waypoints(waypoints, q.earth, out, takeoff_altitude=args.altitude, end="land", **legs, **altitude)
        elif out.suffix == ".plan":
            export.write_qgc_plan(
                waypoints, q.earth, out, vehicle=q.vehicle, takeoff_altitude=args.altitude, end="land",
                geofence=args.geofence, **legs, **altitude,
            )
        else:
            export.write_geojson(trajectory, q.earth, out, altitude=args.altitude if waypoints.shape[1] == 2 else 0.0)
        print(f"written:    {out} ({OUTPUTS[out.suffix]})")
    return 0 if trajectory.feasible else 3


def _print_legs(waypoints, earth, acceptance_radius: float) -> None:
    """The mission's legs, and how many stayed shorter than the acceptance radius (merging them
    would have passed closer than the radius to an obstacle)."""
    import numpy as np

    lengths = np.linalg.norm(np.diff(earth.to_enu(waypoints), axis=0), axis=1)
    short = int((lengths[:-1] < acceptance_radius).sum())
    note = f"; {short} shorter than the acceptance radius kept: merged, they would pass closer than --radius to an obstacle" if short else ""
    print(f"legs:       {len(lengths)}, {lengths.min():.2f} to {lengths.max():.2f} m{note}")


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
    plan.add_argument("--start", type=_point, required=True, help="start, x,y or x,y,z: a cell, or metres with --units m")
    plan.add_argument("--goal", type=_point, required=True, help="goal, x,y or x,y,z: a cell, or metres with --units m")
    plan.add_argument("--via", type=_point, action="append", default=[], help="a waypoint between them (mission_3d; repeat)")
    plan.add_argument(
        "--units",
        default="cells",
        choices=("cells", "m"),
        help="what --start, --goal, --via, --radius and --max-curvature are in, and the unit of a written .csv/.npy "
        "path: cells (default), or m, metres of the map's own frame (ROS .yaml, OctoMap); a point in metres plans "
        "from the cell whose square holds it",
    )
    plan.add_argument(
        "--method",
        default="shortest",
        choices=METHODS,
        help="shortest (default: uavplan.shortest_path, jump-point search in 2D), astar, the paper's methods 1 "
        "(traditional_2d, improved_2d) and 3 (plan_3d, mission_3d)",
    )
    plan.add_argument("--radius", type=float, default=0.0, help="UAV radius (cells, or metres with --units m): every returned path keeps it")
    plan.add_argument(
        "--threshold",
        type=float,
        default=None,
        help="values >= this are blocked: a .npy of probabilities or costs, or a ROS map's 0..100 (default: nonzero "
        "blocked; a ROS map's own occupied_thresh)",
    )
    plan.add_argument(
        "--unknown-as-free", action="store_true", help="plan through unknown cells (ROS -1, OctoMap unknown, .npy negative or NaN)"
    )
    plan.add_argument(
        "--max-curvature",
        type=float,
        default=None,
        help="smooth within this curvature bound (1/cells, or 1/m with --units m; improved_2d, plan_3d, mission_3d)",
    )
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
    plan.add_argument(
        "--out",
        type=Path,
        action="append",
        default=[],
        help="write (repeat for several): the path as .csv (a header names the columns and unit) or .npy, in --units; "
        "its figure as .png; the mission as .plan (QGroundControl), .waypoints (QGC WPL 110) or .geojson",
    )
    plan.add_argument(
        "--acceptance-radius",
        type=float,
        default=2.0,
        help="metres at which a mission's waypoint counts as reached (param 2, default 2); legs shorter than it are merged",
    )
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
        an option is refused (the error is printed to stderr; ``plan`` checks every argument
        before it searches), 3 when a flown path breaks a vehicle limit.

    Raises
    ------
    SystemExit
        From argparse, for arguments it cannot parse and for ``--help``.

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.cli import main
    >>> main(["plan", str(data.path("random-32-32-20.map")), "--start", "0,0", "--goal", "31,31"])  # doctest: +ELLIPSIS
    method:     shortest (jps)
    status:     found
    ...
    0
    >>> main(["plan", str(data.path("depot.yaml")), "--units", "m", "--start", "1.5,1.5",
    ...       "--goal", "28,13.5", "--radius", "0.25"])  # doctest: +ELLIPSIS
    method:     shortest (jps)
    status:     found
    cost:       629.411255
    length:     629.411255 cells (31.4706 m)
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
