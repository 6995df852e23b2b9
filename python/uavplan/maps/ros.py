"""ROS 2D occupancy maps (``map_server`` / nav2 format: a YAML file and its PGM or PNG image).

Pixels are read as nav2's ``map_io`` reads them: the shade is the mean of the colour channels
(in ``trinary`` mode the alpha channel joins the mean when the image has one) over the image's
maximum value; the occupancy is ``1 - shade`` (``shade`` with ``negate``). ``trinary``:
occupancy > ``occupied_thresh`` is occupied (100), < ``free_thresh`` free (0), anything between
unknown (-1). ``scale``: a pixel that is not opaque is unknown, then the same thresholds, and in
between the linear 0..100 value ``rint((p - free) / (occupied - free) * 100)``. ``raw``: the
pixel value itself (``round(shade * 255)``), unknown unless in 0..100. Image row 0 is the top
of the map (the largest y). Images are read with Pillow and the YAML with PyYAML (the ``ros``
extra).

Costs (``as_costs=True``): a nav2 costmap reaches a file or a topic as these 0..100 values
through nav2's ``Costmap2DPublisher`` translation table (0 -> 0, 1..252 ->
``1 + 97 (c - 1) // 251``, 253 inscribed -> 99, 254 lethal -> 100, 255 unknown -> -1), so the
values are mapped back to the smallest nav2 cost with that translation and read by
:func:`uavplan.costs.from_nav2` (99, 100 and unknown blocked).
"""
from __future__ import annotations

import importlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from ..geo import MapFrame

__all__ = ["RosMap", "load_ros_map", "occupancy_costs"]

MODES = ("trinary", "scale", "raw")
# Image suffixes map_server reads: a path with one of these given as the YAML is named in the error.
_IMAGES = (".pgm", ".png", ".bmp", ".jpg", ".jpeg", ".tif", ".tiff", ".gif")
_REQUIRED = ("image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate")


@dataclass(frozen=True)
class RosMap:
    """A ROS ``map_server`` map read by :func:`load_ros_map`.

    Attributes
    ----------
    grid : numpy.ndarray of bool
        The cells to plan on, indexed ``[x, y]`` (y up): occupied ones blocked, unknown ones
        blocked too unless the map was loaded with ``unknown_as_free=True``.
    occupancy : numpy.ndarray of int8
        The ROS values ``[x, y]``: -1 unknown and 0..100
        (``uavplan.OccupancyGrid(m.occupancy, threshold=t, unknown=...)`` re-reads it at another
        threshold).
    frame : uavplan.geo.MapFrame
        Its metric frame: ``resolution`` (metres per cell) and the ``origin`` x, y and yaw of
        the YAML.
    mode : {"trinary", "scale", "raw"}
        The YAML's mode.
    image : pathlib.Path
        The image file read (the bag, for :func:`uavplan.maps.read_bag_map`).
    costs : numpy.ndarray of float64 or None
        With ``as_costs=True``: the costs ``[x, y]`` of the values read as a nav2 costmap
        (:func:`occupancy_costs`), ``inf`` blocked; None otherwise.

    Examples
    --------
    >>> from uavplan import data, maps
    >>> m = maps.load_ros_map(data.path("tb3_sandbox.yaml"))
    >>> m.mode, m.grid.shape == m.occupancy.shape, bool(m.unknown.any()), m.frame.origin
    ('trinary', True, True, (-10.0, -10.0))
    """

    grid: np.ndarray = field(repr=False)
    occupancy: np.ndarray = field(repr=False)
    frame: MapFrame
    mode: str
    image: Path
    costs: Optional[np.ndarray] = field(default=None, repr=False)

    @property
    def unknown(self) -> np.ndarray:
        """Where the map says nothing (occupancy -1): a bool array indexed ``[x, y]``."""
        return self.occupancy < 0


def occupancy_costs(occupancy: Any, *, unknown_as_free: bool = False, weight: float = 1.0) -> np.ndarray:
    """Costs of ROS occupancy values that carry a nav2 costmap (the module's "Costs").

    Each value 0..100 goes back to the smallest nav2 cost its publisher translates to it
    (``1 + ceil(251 (v - 1) / 97)`` for 1..98, 99 -> 253, 100 -> 254, -1 -> 255), then through
    :func:`uavplan.costs.from_nav2`.

    Parameters
    ----------
    occupancy : array_like of int
        ROS values: -1 unknown, 0..100.
    unknown_as_free : bool, default False
        Unknown cells cost 0 instead of being blocked.
    weight : float, default 1.0
        As for :func:`uavplan.costs.from_nav2`: the cost of nav2's 252 (occupancy 98).

    Returns
    -------
    numpy.ndarray of float64
        Shaped like ``occupancy``.

    Raises
    ------
    ValueError
        If a value is not -1 or in 0..100.

    Examples
    --------
    >>> from uavplan.maps.ros import occupancy_costs
    >>> occupancy_costs([[0, 1, 50, 98, 99, 100, -1]]).round(4).tolist()
    [[0.0, 0.004, 0.5079, 1.0, inf, inf, inf]]
    """
    from ..costs import NAV2_INSCRIBED, NAV2_LETHAL, NAV2_UNKNOWN, from_nav2

    v = np.asarray(occupancy)
    if not np.issubdtype(v.dtype, np.integer) or ((v < -1) | (v > 100)).any():
        raise ValueError("occupancy: expected ROS values, integers -1 (unknown) or 0..100")
    v = v.astype(np.int64)
    nav2 = np.where(v > 0, 1 + -((-251 * (v - 1)) // 97), 0)
    nav2[v == 99] = NAV2_INSCRIBED
    nav2[v == 100] = NAV2_LETHAL
    nav2[v < 0] = NAV2_UNKNOWN
    return from_nav2(nav2, weight=weight, unknown=0.0 if unknown_as_free else math.inf)


def load_ros_map(
    yaml_path: Union[str, os.PathLike[str]], *, unknown_as_free: bool = False, as_costs: bool = False
) -> RosMap:
    """Read a ROS ``map_server`` YAML and its image into a grid indexed ``[x, y]``.

    Image column x is x, image row 0 (the top) is the largest y. Needs the ``ros`` extra
    (PyYAML and Pillow).

    Parameters
    ----------
    yaml_path : str or os.PathLike
        The map's YAML; its ``image`` is read relative to it unless absolute.
    unknown_as_free : bool, default False
        Plan through unknown cells (occupancy -1) instead of blocking them (in the costs too:
        they cost 0).
    as_costs : bool, default False
        Also read the values as a nav2 costmap into ``costs`` (:func:`occupancy_costs`).

    Returns
    -------
    RosMap
        The grid, the ROS values and the metric frame.

    Raises
    ------
    FileNotFoundError
        If the YAML or its image does not exist.
    ImportError
        If PyYAML or Pillow is missing (the message says ``pip install 'uavplan[ros]'``).
    ValueError
        If ``yaml_path`` is not a YAML text file (an image such as ``depot.pgm`` given instead
        of its YAML is named as such), or the YAML is not a ``map_server`` mapping: missing keys, a bad ``mode``, ``origin``,
        ``negate`` or thresholds (the message names the file and the key).

    Notes
    -----
    The values follow nav2's ``map_io`` for each mode: a pixel's occupancy is
    ``p = 1 - shade`` (``shade`` with ``negate``), the mean of its channels over their maximum;
    in "trinary" it is 100 above ``occupied_thresh``, 0 below ``free_thresh`` and -1 between,
    "scale" maps the band between linearly to 0..100, "raw" takes the pixel value itself.

    Examples
    --------
    >>> from uavplan import data, maps
    >>> m = maps.load_ros_map(data.path("depot.yaml"))
    >>> m.grid.shape, m.frame.resolution, m.frame.origin
    ((604, 307), 0.05, (0.0, 0.0))
    >>> sandbox = maps.load_ros_map(data.path("tb3_sandbox.yaml"))
    >>> free = maps.load_ros_map(data.path("tb3_sandbox.yaml"), unknown_as_free=True)
    >>> bool(free.grid.sum() < sandbox.grid.sum())
    True
    >>> import numpy as np
    >>> costed = maps.load_ros_map(data.path("depot.yaml"), as_costs=True)
    >>> bool((np.isinf(costed.costs) == costed.grid).all())     # a trinary map: free or blocked
    True
    """
    yaml = _ros_extra("yaml", "PyYAML")
    path = Path(yaml_path)
    if not path.is_file():
        raise FileNotFoundError(f"yaml_path: no such file {str(path)!r}")
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, yaml.YAMLError) as e:
        image = " (an image: give the YAML that names it as its image)" if path.suffix.lower() in _IMAGES else ""
        raise ValueError(
            f"yaml_path: {str(path)!r} is not a map_server YAML text file{image}; expected the .yaml "
            f"whose image, resolution and origin describe the map ({type(e).__name__}: {e})"
        ) from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: expected a mapping of map_server keys, got {type(doc).__name__}")
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise ValueError(f"{path}: missing key(s) {', '.join(missing)} (a map_server YAML needs {', '.join(_REQUIRED)})")
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise ValueError(f"{path}: mode must be one of {', '.join(MODES)}, got {mode!r}")
    origin = doc["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise ValueError(f"{path}: origin must be [x, y, yaw], got {origin!r}")
    occupied, free = (_number(path, k, doc[k]) for k in ("occupied_thresh", "free_thresh"))
    if not 0.0 <= free < occupied <= 1.0:
        raise ValueError(f"{path}: expected 0 <= free_thresh < occupied_thresh <= 1, got {free} and {occupied}")
    negate = doc["negate"]
    if negate not in (0, 1, True, False):
        raise ValueError(f"{path}: negate must be 0 or 1, got {negate!r}")
    frame = MapFrame(
        _number(path, "resolution", doc["resolution"]),
        origin=(_number(path, "origin", origin[0]), _number(path, "origin", origin[1])),
        yaw_deg=math.degrees(_number(path, "origin", origin[2])),
    )
    image = Path(doc["image"])
    if not image.is_absolute():
        image = path.parent / image
    if not image.is_file():
        raise FileNotFoundError(f"{path}: image {str(image)!r} does not exist")
    values = _occupancy(image, mode, bool(negate), occupied, free)
    occupancy = np.ascontiguousarray(values[::-1].T)
    grid = occupancy == 100
    if not unknown_as_free:
        grid |= occupancy < 0
    costs = _frozen(occupancy_costs(occupancy, unknown_as_free=unknown_as_free)) if as_costs else None
    return RosMap(grid=_frozen(grid), occupancy=_frozen(occupancy), frame=frame, mode=mode, image=image, costs=costs)


def _ros_extra(module: str, package: str) -> Any:
    """``module`` of the ``ros`` extra (PyYAML, Pillow), or an ImportError saying how to install it."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError:
        raise ImportError(f"uavplan.maps.load_ros_map needs {package}: pip install 'uavplan[ros]'") from None


def _number(path: Path, key: str, value: Any) -> float:
    """A numeric key's value. PyYAML reads YAML 1.1, where a float needs a dot (``5e-2`` is a
    string); nav2 reads the same scalar as a number (yaml-cpp's ``as<double>``), so a string
    that Python's ``float`` reads is taken as that number."""
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise ValueError(f"{path}: {key} must be a finite number, got the string {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{path}: {key} must be a finite number, got {value!r}")
    return float(value)


def _occupancy(image: Path, mode: str, negate: bool, occupied: float, free: float) -> np.ndarray:
    """The ROS values (int8, image rows and columns) of every pixel, as nav2's map_io computes them."""
    Image = _ros_extra("PIL.Image", "Pillow")
    try:
        with Image.open(image) as img:
            img.load()
            bands = img.getbands()
            pixels = np.asarray(img)
            mode_name = img.mode
    except Image.UnidentifiedImageError:
        raise ValueError(f"image: {str(image)!r} is not an image Pillow can read") from None
    top = 65535.0 if mode_name.startswith("I;16") or pixels.dtype == np.uint16 else 255.0
    pixels = pixels.astype(np.float64).reshape(pixels.shape[0], pixels.shape[1], -1)
    alpha = pixels[:, :, bands.index("A")] if "A" in bands else None
    colour = pixels[:, :, [i for i, b in enumerate(bands) if b != "A"]]
    if colour.shape[2] == 1:
        colour = np.repeat(colour, 3, axis=2)  # grey is r = g = b, as map_io averages three channels
    channels = colour if alpha is None or mode != "trinary" else np.concatenate([colour, alpha[:, :, None]], axis=2)
    shade = channels.mean(axis=2) / top
    occ = shade if negate else 1.0 - shade
    out = np.full(shade.shape, -1, dtype=np.int8)
    if mode == "raw":
        value = np.round(shade * 255.0)
        inside = (value >= 0) & (value <= 100)
        out[inside] = value[inside].astype(np.int8)
        return out
    out[occ > occupied] = 100
    out[occ < free] = 0
    if mode == "scale":
        between = (occ <= occupied) & (occ >= free)
        out[between] = np.rint((occ[between] - free) / (occupied - free) * 100.0).astype(np.int8)
        if alpha is not None:
            out[alpha < top] = -1
    return out


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a
