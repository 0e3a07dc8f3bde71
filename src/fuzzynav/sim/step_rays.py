"""Range sensors' exact ranges for many robots at once (the batched twin of ``true_ranges``).

:meth:`fuzzynav.sensors.RangeSensor.true_ranges` casts one robot's rays among its circles
(:func:`fuzzynav.sensors.rays.cast_rays`). :func:`batch_true_ranges` does the same for the
``n`` rows of a :class:`~fuzzynav.sim.batch.BatchPerception`: the circles in each robot's
frame, ``c_body = R(-theta) (c - p)``, cast by
:func:`fuzzynav.sensors.batch_rays.batch_ray_ranges` (the batched sensor perception's
caster: each row against its own circles, culled to each circle's cone of beams, compiled
with ``--kernels numba``), then the nearest of each beam's rays. A row's result does not
depend on the batch it is in. The tests compare it with ``true_ranges``.

:func:`batch_read` is :meth:`RangeSensor.read` for many rows: each row draws from its own
generator exactly what ``read`` draws (``m`` normals, then ``m`` uniforms), and the noise,
drop-out and clipping equations (:meth:`RangeSensor.noisy`) are applied to all rows at
once; the tests check it equal to ``read`` row by row.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.sensor import RangeSensor
from fuzzynav.sim.batch import BatchPerception

__all__ = ["batch_read", "batch_true_ranges"]

FloatArray = NDArray[np.float64]


def batch_true_ranges(
    sensor: RangeSensor,
    perception: BatchPerception,
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray,
) -> FloatArray:
    """Exact range per beam for every row [m], ``inf`` for a miss, shape ``(n, n_beams)``.

    Args:
        sensor: the beams (its noise is not applied here; see ``RangeSensor.read``).
        perception: the rows' obstacles (``obstacle_x``, ``obstacle_y``,
            ``obstacle_radius``, ``mask``, each ``(n, m)``).
        x, y, theta: the sensors' poses, shape ``(n,)``.
    """
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    dx = perception.obstacle_x - x[:, None]
    dy = perception.obstacle_y - y[:, None]
    t = batch_ray_ranges(
        sensor._directions,  # the sensor's prepared ray directions
        c * dx + s * dy,
        c * dy - s * dx,
        perception.obstacle_radius,
        perception.mask,
    )  # every circle (no reach): a hit beyond range_max reads its distance, as before
    if sensor.rays_per_beam > 1:
        n = t.shape[0]
        return np.asarray(t.reshape(n, sensor.n_beams, sensor.rays_per_beam).min(axis=2))
    return t


def batch_read(
    sensor: RangeSensor, true_ranges: FloatArray, rngs: list[np.random.Generator]
) -> FloatArray:
    """:meth:`RangeSensor.read` of every row (row ``j`` draws from ``rngs[j]``), readings only.

    Args:
        sensor: the sensor (its noise and drop-out).
        true_ranges: ``(n, n_beams)`` exact ranges [m], ``inf`` for a miss.
        rngs: one generator per row.

    Returns:
        ``(n, n_beams)`` readings in ``[range_min, range_max]`` (``range_max``: no return).
    """
    m = sensor.n_beams
    n = true_ranges.shape[0]
    z = np.empty((n, m))
    u = np.empty((n, m))
    for j, rng in enumerate(rngs):
        rng.standard_normal(out=z[j])
        rng.random(out=u[j])
    return sensor.noisy(true_ranges, z, u)
