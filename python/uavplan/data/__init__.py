"""Sample maps shipped inside the package, so that examples, notebooks and doctests run anywhere.

Every file is a byte-for-byte copy of a public map (its source, commit and licence are in
``SOURCES.md`` beside this module; the licence texts are the ``LICENSE-*.txt`` files):

- ``depot.yaml`` / ``depot.pgm``: nav2's depot, a ROS ``map_server`` map (604 x 307 cells of 5 cm), Apache-2.0;
- ``tb3_sandbox.yaml`` / ``tb3_sandbox.pgm``: nav2's TurtleBot 3 sandbox, with unknown space, Apache-2.0;
- ``geb079.bt``: OctoMap's scan of a building floor (a binary OctoMap ``.bt``), New BSD;
- ``random-32-32-20.map`` with ``random-32-32-20-random-1.scen``, and ``room-64-64-8.map``:
  Moving AI MAPF benchmark maps and scenarios (from nathansttt/hog2, MIT).

The loaders in :mod:`uavplan.maps` read them by path: ``maps.load_ros_map(data.path("depot.yaml"))``.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["names", "path"]

_FOLDER = Path(__file__).resolve().parent
_MAPS = (".yaml", ".pgm", ".bt", ".map", ".scen")


def names() -> tuple[str, ...]:
    """The file names of the shipped sample maps, sorted.

    Returns
    -------
    tuple of str
        Every name :func:`path` accepts.

    Examples
    --------
    >>> from uavplan import data
    >>> "depot.yaml" in data.names() and "geb079.bt" in data.names()
    True
    """
    return tuple(sorted(p.name for p in _FOLDER.iterdir() if p.suffix in _MAPS))


def path(name: str) -> Path:
    """The path of a shipped sample map, to hand to a loader of :mod:`uavplan.maps`.

    The files are installed with the package as ordinary files (a wheel is unpacked on
    install), so the path can be opened directly and a ROS ``.yaml`` finds its ``.pgm`` beside it.

    Parameters
    ----------
    name : str
        A file name from :func:`names`, e.g. ``"depot.yaml"``, ``"geb079.bt"`` or
        ``"random-32-32-20.map"``.

    Returns
    -------
    pathlib.Path
        The absolute path of the file.

    Raises
    ------
    TypeError
        If ``name`` is not a string.
    ValueError
        If ``name`` is not one of :func:`names` (the message lists them).

    Examples
    --------
    >>> from uavplan import data, maps
    >>> grid = maps.load_movingai(data.path("random-32-32-20.map"))
    >>> grid.shape
    (32, 32)
    >>> maps.load_ros_map(data.path("depot.yaml")).grid.shape
    (604, 307)
    """
    if not isinstance(name, str):
        raise TypeError(f"name: expected a file name (str) from uavplan.data.names(), got {type(name).__name__}")
    if name not in names():
        raise ValueError(f"name: no shipped map called {name!r}; accepted: {', '.join(names())}")
    return _FOLDER / name
