"""``--kernels numpy|numba``: the backend of the hot loops (:mod:`fuzzynav.kernels`).

The default is ``$FUZZYNAV_KERNELS``, else ``numpy``. ``numba`` without the extra
``fuzzynav[fast]`` is one line saying what to install (exit 2). The choice is made in this
process with :func:`fuzzynav.kernels.use`; a command that starts workers passes it on
(``fuzzynav bench`` stores it in its configuration, each task applies it).
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from fuzzynav import kernels

__all__ = ["add_kernels_option", "kernels_from_options"]


def add_kernels_option(parser: Any) -> None:
    """Add ``--kernels {numpy,numba}`` to ``parser``."""
    parser.add_argument(
        "--kernels",
        choices=kernels.BACKENDS,
        default=None,
        help=f"backend of the hot loops (${kernels.ENV}, else numpy); numba: the fast extra",
    )


def kernels_from_options(args: argparse.Namespace) -> str:
    """The backend of ``args`` (or the environment's), applied in this process.

    It is also written to ``$FUZZYNAV_KERNELS``, so that worker processes started from here
    (``fuzzynav paper``'s pool, however it starts them) compute with it too.

    Raises:
        KernelsError: an unknown backend in the environment, or numba is not installed.
    """
    chosen = getattr(args, "kernels", None)
    if chosen is None:
        chosen = os.environ.get(kernels.ENV, "").strip() or kernels.BACKENDS[0]
    kernels.use(chosen)
    os.environ[kernels.ENV] = chosen
    return chosen
