"""Deprecated: the short name of :mod:`uavplan.maps.terrain`; import that module instead.

Kept for one release so that ``from uavplan import terrain`` and ``import uavplan.terrain`` keep
working with a ``DeprecationWarning``; it re-exports the public names of :mod:`uavplan.maps.terrain`.
"""
import warnings

from .maps.terrain import *  # noqa: F403 -- the deprecated name re-exports the module's public names
from .maps.terrain import __all__  # noqa: F401

warnings.warn(
    "uavplan.terrain is deprecated and will be removed: import uavplan.maps.terrain instead",
    DeprecationWarning,
    stacklevel=2,
)
