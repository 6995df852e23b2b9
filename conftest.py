"""Root pytest setup for the doctests: the docstring examples under python/uavplan and the
user guide's pages (docs/guide/*.md, docs/getting_started.md) run with ``--doctest-modules``.

A module whose optional extra is not installed is not collected (its examples would fail on
the import, not on what they show); the examples run from the clone's root so that the data
files they read (tests/data) are found; figures use the Agg backend.
"""
from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent
os.environ.setdefault("MPLBACKEND", "Agg")


def _missing(*modules: str) -> bool:
    return any(importlib.util.find_spec(m) is None for m in modules)


# Module (relative to the root) -> the distributions its examples import.
_EXTRAS = {
    "python/uavplan/plot": ("matplotlib",),
    "python/uavplan/maps/octomap.py": ("pyoctomap",),
    "python/uavplan/maps/elevation.py": ("rasterio",),
    "python/uavplan/maps/ros.py": ("yaml", "PIL"),
    "python/uavplan/geo.py": ("pymap3d",),
    "python/uavplan/export.py": ("pymap3d", "shapely", "rosbags", "yaml", "PIL"),
    "python/uavplan/maps/bag.py": ("rosbags", "yaml", "PIL"),
    "python/uavplan/costs.py": ("pymap3d", "shapely"),
    "python/uavplan/experiments/mission.py": ("pymap3d", "yaml", "PIL", "pyoctomap"),
    "python/uavplan/baselines/ompl.py": ("ompl",),
    "docs/guide/maps_in.md": ("yaml", "PIL", "pyoctomap", "rosbags"),
    "docs/guide/missions_out.md": ("yaml", "PIL", "pymap3d", "shapely"),
}
collect_ignore = [path for path, needs in _EXTRAS.items() if _missing(*needs)]
# Never collected as doctests: the docs' own configuration, the gallery (sphinx runs it) and the
# deprecated short module names, whose import warns (tests/test_data.py checks them).
collect_ignore += ["docs/conf.py", "examples", "python/uavplan/fusion.py", "python/uavplan/terrain.py"]


@pytest.fixture(autouse=True)
def _doctests_run_from_the_root(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch):
    if type(request.node).__name__ != "DoctestItem":  # pytest's doctest items (any version)
        yield
        return
    monkeypatch.chdir(ROOT)
    yield
    # The plotting examples leave their figures to the reader; close them so that pyplot's
    # more-than-20-figures warning (an error here) never fires.
    import sys

    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
