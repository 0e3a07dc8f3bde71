"""A ring of range sensors: beams of one or more rays, exact ranges, noise and drop-outs.

A :class:`RangeSensor` has ``n_beams`` beams evenly spaced over its field of view, beam
``i`` at bearing ``a_i = (i - n_beams // 2) * spacing`` in the robot frame (beam
``n_beams // 2`` points straight ahead; over 360 degrees ``spacing = 2 pi / n_beams``, so
the ring has no duplicate beam). A beam is a cone of width ``cone`` modelled by
``rays_per_beam`` rays at offsets evenly spread over ``[-cone/2, cone/2]``; its true range
is the nearest surface along any of them (:func:`fuzzynav.sensors.rays.cast_rays`). A
reading is then::

    rho_i = clip(rho_true,i + sigma_i * z_i, range_min, range_max),
    sigma_i = sigma_abs + sigma_rel * rho_true,i,        z_i ~ N(0, 1)

for a return (``rho_true,i < range_max``); a miss reads ``range_max`` without noise; with
probability ``dropout`` a reading drops out and reads ``range_max`` too. A reading of
``range_max`` (after noise) is *no return* (``valid = False``). All random numbers come
from the episode's ``rng``: ``m`` normals and ``m`` uniforms per scan, always drawn (so the
stream does not depend on what the beams hit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.sensors.rays import cast_rays, ray_circle_ranges
from fuzzynav.sensors.scan import Scan

if TYPE_CHECKING:
    from fuzzynav.geometry import Shapes

__all__ = ["RangeSensor", "SensorSpecError"]

FloatArray = NDArray[np.float64]


class SensorSpecError(InputValueError):
    """A sensor's parameters are out of range."""


def _readonly(arr: FloatArray) -> FloatArray:
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True, eq=False)
class RangeSensor:
    """A ring of range sensors (see the module docstring for the reading model).

    Attributes:
        name: ``"sonar"``, ``"lidar"`` or another label.
        n_beams: number of beams ``m`` (>= 1).
        field_of_view: angle covered by the beams [rad], in ``(0, 2 pi]``; ``2 pi`` is a
            full ring.
        cone: angular width of one beam [rad] (0: a thin ray).
        rays_per_beam: rays modelling one cone (1 when ``cone = 0``).
        range_min, range_max: [m], ``0 <= range_min < range_max``.
        sigma_abs: noise standard deviation, constant part [m].
        sigma_rel: noise standard deviation per metre of range [-].
        dropout: probability that a reading drops out (reads ``range_max``), in [0, 1].
    """

    name: str
    n_beams: int
    field_of_view: float
    cone: float
    rays_per_beam: int
    range_min: float
    range_max: float
    sigma_abs: float
    sigma_rel: float
    dropout: float = 0.0
    angles: FloatArray = field(init=False, repr=False)
    _directions: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._check()
        m, k = self.n_beams, self.rays_per_beam
        angles = (np.arange(m, dtype=np.float64) - m // 2) * self.spacing
        offsets = np.linspace(-self.cone / 2, self.cone / 2, k) if k > 1 else np.zeros(1)
        ray_angles = (angles[:, None] + offsets[None, :]).ravel()
        directions = np.column_stack((np.cos(ray_angles), np.sin(ray_angles)))
        object.__setattr__(self, "angles", _readonly(angles))
        object.__setattr__(self, "_directions", _readonly(directions))

    def _check(self) -> None:
        where = f"sensor {self.name!r}"
        checks = (
            ("n_beams", isinstance(self.n_beams, int) and self.n_beams >= 1, "an integer >= 1"),
            ("field_of_view", 0.0 < self.field_of_view <= 2.0 * math.pi, "in (0, 2 pi]"),
            ("cone", 0.0 <= self.cone < math.pi, "in [0, pi)"),
            (
                "rays_per_beam",
                isinstance(self.rays_per_beam, int) and self.rays_per_beam >= 1,
                "an integer >= 1",
            ),
            ("range_min", 0.0 <= self.range_min < self.range_max, "in [0, range_max)"),
            ("range_max", math.isfinite(self.range_max), "a finite number"),
            ("sigma_abs", self.sigma_abs >= 0.0, "a number >= 0"),
            ("sigma_rel", self.sigma_rel >= 0.0, "a number >= 0"),
            ("dropout", 0.0 <= self.dropout <= 1.0, "in [0, 1]"),
        )
        for key, ok, expected in checks:
            if not ok:
                raise SensorSpecError(
                    f"{where}: {key}: expected {expected}, got {getattr(self, key)!r}"
                )

    @property
    def spacing(self) -> float:
        """Angle between neighbouring beams [rad]."""
        if self.full_circle:
            return 2.0 * math.pi / self.n_beams
        return self.field_of_view / max(self.n_beams - 1, 1)

    @property
    def full_circle(self) -> bool:
        """The beams cover 360 degrees (the last beam neighbours the first)."""
        return self.field_of_view >= 2.0 * math.pi

    @property
    def noiseless(self) -> RangeSensor:
        """The same sensor without noise and drop-outs (for tests and synthetic scans)."""
        return RangeSensor(
            self.name,
            self.n_beams,
            self.field_of_view,
            self.cone,
            self.rays_per_beam,
            self.range_min,
            self.range_max,
            0.0,
            0.0,
            0.0,
        )

    def true_ranges(  # noqa: PLR0917  # the pose and the circles, in equation order
        self,
        x: float,
        y: float,
        theta: float,
        circle_x: FloatArray,
        circle_y: FloatArray,
        circle_radius: FloatArray,
    ) -> FloatArray:
        """Exact range per beam (nearest surface over its rays) [m], ``inf`` for a miss.

        Args:
            x, y: sensor origin (the robot's centre) [m]; theta: heading [rad].
            circle_x, circle_y, circle_radius: obstacles [m], shape ``(n,)``.

        Returns:
            Shape ``(n_beams,)``; not clipped, no noise.
        """
        t = cast_rays(
            x, y, theta, self._directions, circle_x, circle_y, circle_radius, self.range_max
        )
        return self._per_beam(t)

    def shape_ranges(self, x: float, y: float, theta: float, shapes: Shapes) -> FloatArray:
        """Exact range per beam to walls, polygons and a map (``inf`` for a miss) [m].

        The rays are those of :meth:`true_ranges`, turned into the world frame and cast
        with :meth:`fuzzynav.geometry.Shapes.cast`; combine with ``np.minimum``.
        """
        c, s = math.cos(theta), math.sin(theta)
        d = self._directions
        world = np.column_stack((c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]))
        return self._per_beam(shapes.cast(x, y, world, self.range_max))

    def _per_beam(self, t: FloatArray) -> FloatArray:
        """Ray ranges ``(n_beams * rays_per_beam,)`` -> nearest per beam ``(n_beams,)``."""
        if self.rays_per_beam > 1:
            return np.asarray(t.reshape(self.n_beams, self.rays_per_beam).min(axis=1))
        return t

    def exact_scan(self, centres: FloatArray, radius: FloatArray) -> Scan:
        """A noiseless scan among circles given in the robot frame (a synthetic scan).

        Args:
            centres: circle centres in the robot frame [m], shape ``(n, 2)``.
            radius: radii [m], shape ``(n,)``.

        Returns:
            Readings ``clip(rho_true, range_min, range_max)``, valid where ``rho_true <
            range_max``; no noise, no drop-outs, no random numbers.
        """
        t = self._per_beam(ray_circle_ranges(self._directions, centres, radius))
        valid = t < self.range_max
        ranges = np.where(valid, np.clip(t, self.range_min, self.range_max), self.range_max)
        return self.make_scan(ranges, valid)

    def read(
        self, true_ranges: FloatArray, rng: np.random.Generator
    ) -> tuple[FloatArray, NDArray[np.bool_]]:
        """Readings from exact ranges: noise, drop-outs, clipping (module docstring).

        Args:
            true_ranges: shape ``(n_beams,)`` [m], ``inf`` for a miss.
            rng: the episode's generator (``n_beams`` normals then ``n_beams`` uniforms).

        Returns:
            ``(ranges, valid)``: readings in ``[range_min, range_max]`` and the return flags.
        """
        m = self.n_beams
        z = rng.standard_normal(m)
        u = rng.random(m)
        ranges = self.noisy(true_ranges, z, u)
        return ranges, ranges < self.range_max

    def noisy(self, true_ranges: FloatArray, z: FloatArray, u: FloatArray) -> FloatArray:
        """Readings from exact ranges, normals ``z`` and uniforms ``u`` (any equal shapes).

        The arithmetic of :meth:`read` (module docstring), elementwise: a reading is below
        ``range_max`` exactly when it is a return (``range_min < range_max``).
        """
        hit = true_ranges < self.range_max
        safe = np.where(hit, true_ranges, self.range_max)
        noisy = safe + (self.sigma_abs + self.sigma_rel * safe) * z
        ok = hit & (noisy < self.range_max) & (u >= self.dropout)
        return np.where(ok, np.clip(noisy, self.range_min, self.range_max), self.range_max)

    def scan(  # noqa: PLR0917  # the pose and the circles, in equation order
        self,
        x: float,
        y: float,
        theta: float,
        circle_x: FloatArray,
        circle_y: FloatArray,
        circle_radius: FloatArray,
        rng: np.random.Generator,
    ) -> Scan:
        """One scan at pose ``(x, y, theta)``: :meth:`true_ranges` then :meth:`read`."""
        ranges, valid = self.read(
            self.true_ranges(x, y, theta, circle_x, circle_y, circle_radius), rng
        )
        return self.make_scan(ranges, valid)

    def make_scan(self, ranges: FloatArray, valid: NDArray[np.bool_]) -> Scan:
        """Wrap readings of this sensor into a read-only :class:`Scan`."""
        ranges.setflags(write=False)
        valid.setflags(write=False)
        return Scan(
            self.angles,
            ranges,
            valid,
            self.range_min,
            self.range_max,
            self.spacing,
            self.cone,
            self.full_circle,
        )
