"""fuzzynav's ORCA against RVO2 (pyrvo, C++) on scripted crossings, in a separate venv.

pyrvo runs in ``.venv-rvo`` (``make .venv-rvo/.installed``), whose interpreter ``make test``
passes as ``FUZZYNAV_RVO_PYTHON``. RVO2 computes in single precision (``float``), so the
paths agree to about 1e-6 m per step and drift apart slowly where the linear programs are
near-degenerate; the stated tolerance is 1 mm over the whole crossing (12-40 s; measured:
below 0.2 mm).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tests.motion import crossings

SCRIPT = Path(__file__).with_name("rvo_crossings.py")
TOLERANCE = 1e-3  # m, largest distance between the two paths of any agent at any step


def _rvo2(job: crossings.Job) -> np.ndarray:
    python = os.environ.get("FUZZYNAV_RVO_PYTHON")
    if not python or not Path(python).exists():
        pytest.fail("FUZZYNAV_RVO_PYTHON is not set or missing: run `make test`")
    done = subprocess.run(
        [python, str(SCRIPT)],
        input=json.dumps(job),
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return np.array(json.loads(done.stdout))


@pytest.mark.parametrize("make", [crossings.head_on, crossings.four_crossing, crossings.doorway])
def test_orca_follows_rvo2(make: object) -> None:
    job = make()  # type: ignore[operator]
    ours = crossings.run_fuzzynav(job)
    theirs = _rvo2(job)
    assert ours.shape == theirs.shape
    gap = np.hypot(*(ours - theirs).transpose(2, 0, 1))
    assert gap.max() < TOLERANCE, (
        f"largest gap {gap.max():.2e} m at step {gap.argmax() // gap.shape[1]}"
    )
    # The crossings are real: every moving agent arrived, and no two discs overlapped
    # (to rounding), though some came within a few millimetres.
    agents = job["agents"]
    moving = [i for i, a in enumerate(agents) if a["max_speed"] > 0]
    goals = np.array([agents[i]["goal"] for i in moving])
    assert np.hypot(*(ours[-1, moving] - goals).T).max() < 0.05
    gaps = [
        np.hypot(*(ours[:, i] - ours[:, j]).T).min() - agents[i]["radius"] - agents[j]["radius"]
        for i in moving
        for j in range(len(agents))
        if j != i
    ]
    assert -1e-9 < min(gaps) < 0.05
