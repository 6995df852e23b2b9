"""Deprecated: the short name of :mod:`uavplan.methods.fusion`; import that module instead.

Kept for one release so that ``import uavplan.fusion`` keeps working, with a ``DeprecationWarning``.
"""
from ._deprecated import reexport

__all__ = reexport(globals(), "fusion")
