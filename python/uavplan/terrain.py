"""Deprecated: the short name of :mod:`uavplan.maps.terrain`; import that module instead.

Kept for one release so that ``import uavplan.terrain`` keeps working, with a ``DeprecationWarning``.
"""
from ._deprecated import reexport

__all__ = reexport(globals(), "terrain")
