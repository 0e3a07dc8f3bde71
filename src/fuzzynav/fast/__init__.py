"""Compiled (numba) twins of the simulator's hot loops: the extra ``fuzzynav[fast]``.

:func:`install` registers every twin with :mod:`fuzzynav.kernels`; the core never imports
this package (``fuzzynav.kernels.use("numba")`` does, on request). Each submodule holds
the twins of one area and a ``register()`` that installs them. Compilation is cached on
disk (``cache=True``), so a process pays it once per machine and version.
"""

from __future__ import annotations

import importlib

__all__ = ["install"]

#: The submodules of twins, each with a ``register()``.
AREAS: tuple[str, ...] = (
    "rays",  # fuzzynav.fast.rays: the batched sensor perception
    "fuzzy",  # fuzzynav.fast.fuzzy: the Mamdani engine's batched evaluation
    "controllers",  # fuzzynav.fast.controllers: the batched controllers' column loops
    "dwa",  # fuzzynav.fast.dwa: the batched dynamic window
    "vfh",  # fuzzynav.fast.vfh: the batched vector field histogram
    "sim",  # fuzzynav.fast.sim: the batched simulator's observe and advance
)


def install() -> None:
    """Register every compiled twin (imports numba; compiles lazily on first call)."""
    for area in AREAS:
        importlib.import_module(f"{__name__}.{area}").register()
