"""The deprecated short module names ``uavplan.fusion`` and ``uavplan.terrain`` (removed after one
release): :func:`module` gives the module a short name stands for, with a ``DeprecationWarning``."""
from __future__ import annotations

import importlib
import warnings
from types import ModuleType

#: Short name -> the module it stands for.
MODULES = {"fusion": "uavplan.methods.fusion", "terrain": "uavplan.maps.terrain"}


def module(short: str, *, stacklevel: int = 3) -> ModuleType:
    """The module ``uavplan.<short>`` stands for, after warning that the short name is deprecated."""
    warnings.warn(
        f"uavplan.{short} is deprecated and will be removed: import {MODULES[short]} instead",
        DeprecationWarning,
        stacklevel=stacklevel,
    )
    return importlib.import_module(MODULES[short])


def reexport(namespace: dict, short: str) -> list[str]:
    """Fills a shim module's ``namespace`` with the public names of the module ``short`` stands
    for (as ``from ... import *``) and returns them, for its ``__all__``."""
    real = module(short, stacklevel=4)
    namespace.update({name: getattr(real, name) for name in real.__all__})
    return list(real.__all__)
