"""Deprecated: the short name of :mod:`uavplan.methods.fusion`; import that module instead.

Kept for one release so that ``from uavplan import fusion`` and ``import uavplan.fusion`` keep
working with a ``DeprecationWarning``; it re-exports the public names of :mod:`uavplan.methods.fusion`.
"""
import warnings

from .methods.fusion import *  # noqa: F403 -- the deprecated name re-exports the module's public names
from .methods.fusion import __all__  # noqa: F401

warnings.warn(
    "uavplan.fusion is deprecated and will be removed: import uavplan.methods.fusion instead",
    DeprecationWarning,
    stacklevel=2,
)
