"""Figures, read from results only; matplotlib (``pip install uavplan[plot]``) is imported inside
the functions that draw, never when uavplan is imported.

- :func:`plot_path`: any grid with any :class:`uavplan.PlanResult`, method result or path.
- :mod:`.method1`: method 1's maps with their stages, and Table 1's five-direction rule.
- :mod:`.method2`: the fusion's flights among moving obstacles, and their animation.
- :mod:`.method3`: the 3D terrain with the planners' paths.
- :mod:`.flight`: a mission on its map and its trajectory's speed profile.
- :mod:`.unknown`: the flight into the unknown over the map as revealed.
"""
from . import flight, method1, method2, method3
from .method1 import five_directions_figure, maps_figure, plot_five_directions, plot_map
from .path import plot_path

__all__ = [
    "five_directions_figure",
    "flight",
    "maps_figure",
    "method1",
    "method2",
    "method3",
    "plot_five_directions",
    "plot_map",
    "plot_path",
]
