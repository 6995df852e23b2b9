"""Readers for the MovingAI benchmark files: grids (.map), voxel maps (.3dmap) and scenarios.

Formats: Sturtevant 2012 (2D) and Brewer & Sturtevant 2018 (3D); see movingai.com.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["Scenario", "load_movingai", "load_movingai_scenarios", "movingai_dir", "movingai_dir_searched"]

# Terrain characters of the .map format; '@', 'O' (out of bounds), 'T' (trees) and 'W' (water,
# not enterable from ordinary terrain) are blocked, '.', 'G' and 'S' (swamp) are free.
_TERRAIN = np.zeros(256, dtype=bool)
_TERRAIN[np.frombuffer(b".GS@OTW", dtype=np.uint8)] = True
_BLOCKED = np.zeros(256, dtype=bool)
_BLOCKED[np.frombuffer(b"@OTW", dtype=np.uint8)] = True

_DECIMAL = re.compile(r"[0-9]+(?:\.([0-9]*))?")


@dataclass(frozen=True)
class Scenario:
    """One MovingAI benchmark problem and its published optimal cost.

    Attributes
    ----------
    start, goal : tuple of int
        Cells ``(x, y)`` or ``(x, y, z)``.
    optimal : float
        The published optimal length (octile: 8-connected, no corner cutting).
    decimals : int
        How many digits the file prints after the point of ``optimal``.
    bucket : int or None
        The 2D bucket, as written in the file (None in 3D).
    map_name : str or None
        The map's name, as written in the file.

    Examples
    --------
    >>> from uavplan import data, maps
    >>> s = maps.load_movingai_scenarios(data.path("random-32-32-20-random-1.scen"))[0]
    >>> s.start, s.goal, s.optimal, s.decimals, s.map_name
    ((5, 16), (31, 24), 31.3137085, 8, 'random-32-32-20.map')
    """

    start: tuple[int, ...]
    goal: tuple[int, ...]
    optimal: float
    decimals: int
    bucket: int | None = None
    map_name: str | None = None


def load_movingai(path: str | os.PathLike[str]) -> np.ndarray:
    """Load a MovingAI map as a bool array, True = blocked.

    The format is told by the header line.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.map`` grid (header ``type octile``) or a ``.3dmap`` voxel list (header
        ``voxel X Y Z``).

    Returns
    -------
    numpy.ndarray of bool
        A ``.map`` gives shape (width, height) indexed ``[x, y]``: the file's first grid row
        (just after ``map``) is y = 0 and the character at column x of a row is cell
        ``[x, y]``, as in the ``.scen`` coordinates (so the array is the file's text
        transposed; draw it with ``uavplan.plot.plot_path(grid, path, y_axis="down")`` to see
        it as the file shows it). A ``.3dmap`` gives shape (X, Y, Z) indexed ``[x, y, z]``.

    Raises
    ------
    ValueError
        If the file is not a MovingAI map (the message names the file and line).
    FileNotFoundError
        If ``path`` is not a file (the message names the argument and the file).
    OSError
        If the file cannot be read.

    Notes
    -----
    Which characters are blocked (``@OTW``) and which free (``.GS``) follows the benchmark's
    definition; the y-axis reading is in docs/interpretation.md, "Foundation".

    Examples
    --------
    >>> from uavplan import data, maps
    >>> grid = maps.load_movingai(data.path("random-32-32-20.map"))
    >>> grid.shape, grid.dtype, int(grid.sum())
    ((32, 32), dtype('bool'), 205)
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(
            f"path: no MovingAI map {str(path)!r} ({'a directory' if path.is_dir() else 'no such file'}); "
            "expected a .map or .3dmap file"
        )
    data = path.read_bytes()
    head = data.partition(b"\n")[0]
    kind = head.split()[:1]
    if kind == [b"type"]:
        return _load_grid(path, data.replace(b"\r\n", b"\n").split(b"\n"))
    if kind == [b"voxel"]:
        return _load_voxels(path, data)
    raise ValueError(
        f"{path}:1: not a MovingAI map: expected a 'type octile' or 'voxel X Y Z' header, "
        f"got {head!r}"
    )


def load_movingai_scenarios(path: str | os.PathLike[str]) -> list[Scenario]:
    """Load a ``.scen`` (2D) or ``.3dscen`` (3D) scenario file, in file order.

    2D lines are ``bucket map width height sx sy gx gy optimal`` (tab-separated, older or newer
    generation); 3D files name the map on line 2, then ``sx sy sz gx gy gz optimal ratio``.

    Parameters
    ----------
    path : str or os.PathLike
        The scenario file.

    Returns
    -------
    list of Scenario
        One per problem line.

    Raises
    ------
    ValueError
        If the file is not UTF-8, has no ``version N`` header, or a line cannot be read (the
        message names the file and line).
    OSError
        If the file cannot be read.

    Examples
    --------
    >>> import uavplan
    >>> from uavplan import data, maps
    >>> grid = maps.load_movingai(data.path("random-32-32-20.map"))
    >>> scenarios = maps.load_movingai_scenarios(data.path("random-32-32-20-random-1.scen"))
    >>> s = scenarios[-1]
    >>> bool(abs(uavplan.astar(grid, s.start, s.goal).cost - s.optimal) < 10 ** -s.decimals)
    True
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text ({exc})") from None
    lines = text.replace("\r\n", "\n").split("\n")
    if not re.fullmatch(r"version [0-9.]+", lines[0].strip()):
        raise ValueError(f"{path}:1: expected a 'version N' header, got {lines[0]!r}")
    body = [(lineno, line) for lineno, line in enumerate(lines[1:], 2) if line.strip()]
    map_name = None
    if body and len(body[0][1].split()) == 1:
        map_name = body.pop(0)[1].strip()
    scenarios = []
    for lineno, line in body:
        try:
            if map_name is None:
                scenarios.append(_scenario_2d(line))
            else:
                scenarios.append(_scenario_3d(line, map_name))
        except ValueError as exc:
            raise ValueError(f"{path}:{lineno}: {exc}: {line!r}") from None
    return scenarios


def movingai_dir() -> Path | None:
    """Directory of the MovingAI benchmark maps, or None if it cannot be found.

    ``$UAVPLAN_MOVINGAI_DIR`` if set, else the first ``shared/maps/movingai`` found walking up
    from the working directory and then from this file (the repository's sibling
    ``../shared``).

    Returns
    -------
    pathlib.Path or None
        The folder holding ``2d/`` and ``3d/``, or None.

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> from uavplan.maps import movingai_dir
    >>> with mock.patch.dict(os.environ, {"UAVPLAN_MOVINGAI_DIR": "/data/movingai"}):
    ...     print(movingai_dir().as_posix())
    /data/movingai
    """
    env = os.environ.get("UAVPLAN_MOVINGAI_DIR")
    if env:
        return Path(env)
    for origin in _search_from():
        for parent in (origin, *origin.parents):
            candidate = parent / "shared" / "maps" / "movingai"
            if candidate.is_dir():
                return candidate
    return None


def _search_from() -> tuple[Path, Path]:
    """Where :func:`movingai_dir` starts walking up: the working directory, then this package."""
    return Path.cwd(), Path(__file__).resolve().parent


def movingai_dir_searched() -> str:
    """Where :func:`movingai_dir` looked and how to point it at the maps, as a sentence.

    For messages that say the maps were not found (the tests' skip reason, the reports').

    Returns
    -------
    str
        ``$UAVPLAN_MOVINGAI_DIR``'s value (or that it is unset) and the two folders whose
        parents were searched for ``shared/maps/movingai``, with the variable to set.

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> from uavplan.maps.movingai import movingai_dir_searched
    >>> with mock.patch.dict(os.environ, {"UAVPLAN_MOVINGAI_DIR": "/data/movingai"}):
    ...     print(movingai_dir_searched())
    looked at $UAVPLAN_MOVINGAI_DIR=/data/movingai; set UAVPLAN_MOVINGAI_DIR to the folder holding 2d/ and 3d/
    """
    env = os.environ.get("UAVPLAN_MOVINGAI_DIR")
    if env:
        where = f"$UAVPLAN_MOVINGAI_DIR={env}"
    else:
        cwd, package = _search_from()
        where = (
            f"shared/maps/movingai in {cwd} and every parent, then in {package} and every parent "
            "($UAVPLAN_MOVINGAI_DIR is unset)"
        )
    return f"looked at {where}; set UAVPLAN_MOVINGAI_DIR to the folder holding 2d/ and 3d/"


def _load_grid(path: Path, lines: list[bytes]) -> np.ndarray:
    header: dict[bytes, bytes] = {}
    for index, line in enumerate(lines):
        words = line.split()
        if words == [b"map"]:
            break
        if len(words) != 2 or words[0] not in (b"type", b"height", b"width") or words[0] in header:
            raise ValueError(
                f"{path}:{index + 1}: expected 'type T', 'height H', 'width W' or 'map', "
                f"got {line!r}"
            )
        header[words[0]] = words[1]
    else:
        raise ValueError(f"{path}: no 'map' line ending the header")
    try:
        height, width = int(header[b"height"]), int(header[b"width"])
    except (KeyError, ValueError):
        raise ValueError(f"{path}: header needs integer 'height' and 'width' lines") from None
    rows = lines[index + 1 :]
    while rows and not rows[-1]:
        rows.pop()
    first_row = index + 2  # 1-based file line of grid row y = 0
    if len(rows) != height:
        raise ValueError(
            f"{path}:{first_row + min(len(rows), height)}: expected {height} grid rows "
            f"(header 'height {height}'), found {len(rows)}"
        )
    short = next((y for y, row in enumerate(rows) if len(row) != width), None)
    if short is not None:
        raise ValueError(
            f"{path}:{first_row + short}: expected {width} characters (header 'width {width}'), "
            f"got {len(rows[short])}: {rows[short]!r}"
        )
    cells = np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(height, width)
    unknown = ~_TERRAIN[cells]
    if unknown.any():
        y, x = np.argwhere(unknown)[0]
        raise ValueError(
            f"{path}:{first_row + y}: unknown terrain {chr(cells[y, x])!r} at x={x} "
            f"(expected one of '.GS@OTW'): {rows[y]!r}"
        )
    return np.ascontiguousarray(_BLOCKED[cells].T)


def _load_voxels(path: Path, data: bytes) -> np.ndarray:
    head, _, body = data.partition(b"\n")
    words = head.split()
    if len(words) != 4 or not all(w.isdigit() and int(w) > 0 for w in words[1:]):
        raise ValueError(f"{path}:1: expected 'voxel X Y Z' with positive sizes, got {head!r}")
    shape = tuple(int(w) for w in words[1:])
    coords, line_index = _parse_int_triples(path, body)
    outside = np.flatnonzero((coords >= np.array(shape)).any(axis=1))
    if outside.size:
        lineno = line_index[outside[0]]
        raise ValueError(
            f"{path}:{lineno + 2}: voxel outside the {shape} box: {_line(body, lineno)!r}"
        )
    grid = np.zeros(shape, dtype=bool)
    grid[coords[:, 0], coords[:, 1], coords[:, 2]] = True
    return grid


def _parse_int_triples(path: Path, body: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Parse lines of three non-negative integers; returns the (n, 3) values and each row's line.

    Vectorised over bytes: the voxel files have up to ~220k lines.
    """
    buf = np.frombuffer(body, dtype=np.uint8)
    digit = (buf >= ord("0")) & (buf <= ord("9"))
    newline = buf == ord("\n")
    line_of = np.cumsum(newline) - newline  # 0-based line (after the header) of every byte
    bad = ~(digit | newline | (buf == ord(" ")) | (buf == ord("\t")) | (buf == ord("\r")))
    if bad.any():
        lineno = line_of[np.argmax(bad)]
        raise ValueError(
            f"{path}:{lineno + 2}: expected three non-negative integers 'x y z', "
            f"got {_line(body, lineno)!r}"
        )
    is_start = digit.copy()
    is_start[1:] &= ~digit[:-1]
    is_end = digit.copy()
    is_end[:-1] &= ~digit[1:]
    starts = np.flatnonzero(is_start)
    lengths = np.flatnonzero(is_end) + 1 - starts
    token_line = line_of[starts]
    per_line = np.bincount(token_line)
    wrong = np.flatnonzero((per_line != 0) & (per_line != 3))
    long = token_line[lengths > 18]  # more digits than int64 holds
    if wrong.size or long.size:
        lineno = min(wrong[:1].tolist() + long[:1].tolist())
        raise ValueError(
            f"{path}:{lineno + 2}: expected three non-negative integers 'x y z', "
            f"got {_line(body, lineno)!r}"
        )
    values = np.zeros(starts.size, dtype=np.int64)
    for k in range(int(lengths.max(initial=0))):
        more = lengths > k
        values[more] = values[more] * 10 + (buf[starts[more] + k] - ord("0"))
    return values.reshape(-1, 3), token_line[::3]


def _line(body: bytes, index: int) -> bytes:
    return body.split(b"\n")[index].rstrip(b"\r")


def _scenario_2d(line: str) -> Scenario:
    fields = line.split("\t") if "\t" in line else line.split()
    if len(fields) != 9:
        raise ValueError(
            f"expected 9 fields 'bucket map width height sx sy gx gy optimal', got {len(fields)}"
        )
    bucket, _width, _height, sx, sy, gx, gy = _ints([fields[0], *fields[2:8]])
    optimal, decimals = _decimal(fields[8])
    return Scenario((sx, sy), (gx, gy), optimal, decimals, bucket=bucket, map_name=fields[1])


def _scenario_3d(line: str, map_name: str) -> Scenario:
    fields = line.split()
    if len(fields) != 8:
        raise ValueError(f"expected 8 fields 'sx sy sz gx gy gz optimal ratio', got {len(fields)}")
    coords = _ints(fields[:6])
    optimal, decimals = _decimal(fields[6])
    _decimal(fields[7])  # the ratio column: validated, not kept
    return Scenario(tuple(coords[:3]), tuple(coords[3:]), optimal, decimals, map_name=map_name)


def _ints(fields: list[str]) -> list[int]:
    for field in fields:
        if not (field.isascii() and field.isdigit()):
            raise ValueError(f"expected a non-negative integer, got {field!r}")
    return [int(field) for field in fields]


def _decimal(field: str) -> tuple[float, int]:
    match = _DECIMAL.fullmatch(field.strip())
    if match is None:
        raise ValueError(f"expected a non-negative decimal number, got {field!r}")
    return float(field), len(match.group(1) or "")
