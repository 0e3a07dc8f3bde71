"""The simulator's hot loops, computed with numpy or with compiled twins.

The core computes with numpy, always available and the reference. The optional extra
``fuzzynav[fast]`` installs numba, and :func:`use` with ``"numba"`` (the command line's
``--kernels numba``, or ``FUZZYNAV_KERNELS=numba`` in the environment) replaces named hot
functions by compiled twins from :mod:`fuzzynav.fast`. Nothing in the core imports numba:
a hot function asks :func:`lookup` for its compiled twin by name and falls back to itself.

A compiled twin computes what its numpy original computes, to the bound stated in its
test (bit for bit where the operations allow). Which backend ran is part of a run's
configuration, so ``--resume`` never mixes them. See ``docs/scaling.md``.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from typing import Any, TypeVar

from fuzzynav.errors import FuzzynavError

__all__ = ["BACKENDS", "ENV", "KernelsError", "active", "from_env", "lookup", "register", "use"]

#: The backends, the first the default.
BACKENDS = ("numpy", "numba")
#: The environment variable that chooses the backend of a fresh process.
ENV = "FUZZYNAV_KERNELS"
#: One line: what to install for the compiled kernels.
NUMBA_MISSING = "--kernels numba: needs the Python package 'numba' (pip install 'fuzzynav[fast]')"

F = TypeVar("F", bound=Callable[..., Any])

_compiled: dict[str, Callable[..., Any]] = {}
_active = "numpy"


class KernelsError(FuzzynavError, ValueError):
    """An unknown backend, or the compiled one without numba installed."""


def register(name: str, function: Callable[..., Any]) -> None:
    """Make ``function`` the compiled twin of the hot function called ``name``.

    Called by :func:`fuzzynav.fast.install`, never by the core.
    """
    _compiled[name] = function


def lookup(name: str, default: F) -> F:
    """The compiled twin of ``name`` when the numba backend is active, else ``default``."""
    if _active == "numpy":
        return default
    found = _compiled.get(name)
    return default if found is None else found  # type: ignore[return-value]


def active() -> str:
    """The backend in use: ``"numpy"`` or ``"numba"``."""
    return _active


def use(backend: str) -> None:
    """Compute with ``backend`` from now on, in this process.

    Raises:
        KernelsError: ``backend`` is not one of :data:`BACKENDS`, or it is ``"numba"`` and
            numba is not installed (one line: what to install).
    """
    global _active  # noqa: PLW0603 - the process-wide choice, like numpy's own state
    if backend not in BACKENDS:
        raise KernelsError(f"--kernels: expected one of {', '.join(BACKENDS)}, got {backend!r}")
    if backend == "numba":
        try:
            importlib.import_module("numba")
        except ImportError:
            raise KernelsError(NUMBA_MISSING) from None
        importlib.import_module("fuzzynav.fast").install()
    _active = backend


def from_env() -> str:
    """Apply ``$FUZZYNAV_KERNELS`` (default numpy) and return the backend now in use."""
    use(os.environ.get(ENV, "numpy").strip() or "numpy")
    return _active
