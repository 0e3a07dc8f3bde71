"""The backend switch of fuzzynav.kernels: numpy by default, numba on request, one-line errors."""

from __future__ import annotations

import subprocess
import sys

import pytest

from fuzzynav import kernels


def test_default_is_numpy_and_lookup_falls_back() -> None:
    code = (
        "from fuzzynav import kernels\n"
        "def f(): return 1\n"
        "kernels.register('f', lambda: 2)\n"
        "print(kernels.active(), kernels.lookup('f', f)(), kernels.lookup('g', f)())\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["numpy", "1", "1"]


def test_unknown_backend_is_one_line() -> None:
    with pytest.raises(kernels.KernelsError, match=r"expected one of numpy, numba, got 'cuda'"):
        kernels.use("cuda")
    assert kernels.active() in kernels.BACKENDS


def test_numba_backend_uses_registered_twins() -> None:
    pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")
    code = (
        "from fuzzynav import kernels\n"
        "def f(): return 1\n"
        "kernels.use('numba')\n"
        "kernels.register('f', lambda: 2)\n"
        "print(kernels.active(), kernels.lookup('f', f)(), kernels.lookup('g', f)())\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["numba", "2", "1"]


def test_environment_chooses_the_backend() -> None:
    code = "from fuzzynav import kernels\nprint(kernels.from_env())\n"
    env = {"FUZZYNAV_KERNELS": "bogus", "PATH": ""}
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=False
    )
    assert done.returncode != 0
    assert "got 'bogus'" in done.stderr
