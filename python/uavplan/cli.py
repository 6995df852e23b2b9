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


def _load_grid(path: str):
    from . import maps

    p = Path(path)
    if p.suffix == ".npy":
        import numpy as np

        return np.load(p, allow_pickle=False)
    return maps.load_movingai(p)


def _plan(args: argparse.Namespace) -> int:
    from .planning import astar

    grid = _load_grid(args.map)
    result = astar(grid, args.start, args.goal, heuristic=args.heuristic, corner_cutting=args.corner_cutting)
    print(f"status:     {result.status}")
    if result.found:
        print(f"cost:       {result.cost:.6f}")
        print(f"length:     {result.length:.6f}")
        print(f"turning:    {result.turning_angle_deg:.1f} deg")
    print(f"expanded:   {result.expanded}")
    print(f"time:       {result.elapsed_s * 1e3:.3f} ms")
    return 0 if result.found else 1


def _reproduce(args: argparse.Namespace) -> int:
    from . import experiments

    tables = [t.strip() for t in args.tables.split(",") if t.strip()]
    print(experiments.reproduce(tables, out=args.out, progress=not args.quiet))
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="uavplan", description="UAV path planning on occupancy grids.")
    sub = parser.add_subparsers(dest="command", required=True)

    plan = sub.add_parser("plan", help="plan one path on a MovingAI .map/.3dmap or a .npy grid")
    plan.add_argument("map", help="a MovingAI .map or .3dmap file, or a .npy array (nonzero = blocked)")
    plan.add_argument("--start", type=_cell, required=True, help="start cell, x,y or x,y,z")
    plan.add_argument("--goal", type=_cell, required=True, help="goal cell, x,y or x,y,z")
    plan.add_argument("--corner-cutting", action="store_true", help="allow diagonal moves past blocked corners")
    plan.add_argument("--heuristic", default="octile", choices=("octile", "euclidean", "manhattan", "chebyshev", "zero"))
    plan.set_defaults(run=_plan)

    rep = sub.add_parser("reproduce", help="reproduce the paper's tables as markdown, CSV and PNG figures")
    rep.add_argument(
        "--tables",
        default="all",
        help="comma-separated table numbers 1-11 and/or report names (default: all)",
    )
    rep.add_argument("--out", type=Path, default=None, help="directory for CSV files and PNG figures")
    rep.add_argument("--quiet", action="store_true", help="no progress output")
    rep.set_defaults(run=_reproduce)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ValueError, TypeError, IndexError, FileNotFoundError, ModuleNotFoundError) as exc:
        print(f"uavplan {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
