"""Radiation against capytaine (linear potential flow by boundary elements, from the package
registry), the independent reference: hull's own boundary-element coefficients
(``hull.natural_radiation``, what ``World`` uses by default) against capytaine's on the same
meshes, and free decay in ``World`` with the defaults against capytaine's natural periods and
logarithmic decrements, for a floating hemisphere, a box barge and a Wigley hull."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np
import numpy.typing as npt
import pytest
import trimesh

import hull

capytaine = pytest.importorskip("capytaine")

RHO = 1000.0
WATER = hull.FlatWater(density=RHO)


@dataclass(frozen=True)
class Body:
    name: str
    hull: hull.Hull
    mass: float
    com: npt.NDArray[np.float64]


def _bodies() -> list[Body]:
    sphere = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=3, radius=1.0))
    barge = hull.Hull.from_trimesh(trimesh.creation.box(extents=(20.0, 4.0, 8.0)).subdivide_to_size(2.0))
    wigley = hull.Hull.wigley(10.0, 1.0, 0.625, 0.5, 24, 8)
    return [
        # Half-density sphere: a hemisphere under water; the centre of mass 0.2 m below the
        # centre keeps it upright.
        Body("hemisphere", sphere, RHO * sphere.volume / 2.0, np.array([0.0, -0.2, 0.0])),
        # 20 x 8 m, 2 m draft, centre of mass at the waterline.
        Body("barge", barge, RHO * 20.0 * 8.0 * 2.0, np.zeros(3)),
        # 10 x 1 m, its design draft 0.625 m, centre of mass 0.3 m under the waterline.
        Body("wigley", wigley, RHO * 10.0 * 1.0 * 0.625 * 4.0 / 9.0, np.array([0.0, -0.3, 0.0])),
    ]


@pytest.fixture(scope="module")
def coefficients() -> dict[str, tuple[Body, hull.RadiationCoefficients, hull.RadiationCoefficients]]:
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # capytaine's mesh-resolution advice
        for b in _bodies():
            ours = hull.natural_radiation(b.hull, b.mass, b.com, water=WATER)
            theirs = hull.radiation_from_capytaine(b.hull, b.mass, b.com, water=WATER)
            out[b.name] = (b, ours, theirs)
    return out


def test_hulls_coefficients_match_capytaines(coefficients: dict) -> None:
    # Two boundary-element solutions of the same problem on the same triangles: natural
    # periods within 2 %, damping ratios within 5 % (roll's, tiny, within 10 %).
    for name, (_, ours, theirs) in coefficients.items():
        for dof in ours.periods:
            t, t_ref = ours.periods[dof], theirs.periods[dof]
            z, z_ref = ours.damping_ratios[dof], theirs.damping_ratios[dof]
            print(f"{name} {dof}: T {t:.4f} s (capytaine {t_ref:.4f}), zeta {z:.5f} ({z_ref:.5f})")
            assert abs(t / t_ref - 1.0) < 0.02, (name, dof, t, t_ref)
            assert abs(z / z_ref - 1.0) < (0.10 if dof == "rx" else 0.05), (name, dof, z, z_ref)


def _rotation(axis: int, degrees: float) -> npt.NDArray[np.float64]:
    q = np.zeros(4)
    q[axis] = math.sin(math.radians(degrees) / 2.0)
    q[3] = math.cos(math.radians(degrees) / 2.0)
    return q


def _period_and_decrement(t: npt.NDArray[np.float64], x: npt.NDArray[np.float64]) -> tuple[float, float]:
    """Mean period from upward crossings of the final mean (with hysteresis), and the mean
    logarithmic decrement over the first three cycles."""
    mean = float(x[len(x) // 2 :].mean())
    s = x - mean
    band = 0.25 * float(np.abs(s[len(s) // 2 :]).max())
    crossings, peaks = [], []
    armed, peak = False, -np.inf
    for i in range(len(s) - 1):
        peak = max(peak, s[i])
        armed = armed or s[i] < -band
        if armed and s[i] < 0.0 <= s[i + 1]:
            crossings.append(t[i] - s[i] * (t[i + 1] - t[i]) / (s[i + 1] - s[i]))
            peaks.append(peak)
            armed, peak = False, -np.inf
    period = float(np.diff(crossings).mean())
    maxima = peaks[1:]  # the first window holds the release, not a peak
    n = min(len(maxima) - 1, 3)
    return period, math.log(maxima[0] / maxima[n]) / n


def _decay(b: Body, coordinate: Callable[[hull.RunResult], npt.NDArray[np.float64]], offset: dict, seconds: float) -> tuple[float, float]:
    rest = hull.equilibrium(b.hull, b.mass, b.com, WATER)
    world = hull.World(water=WATER, dt=1.0 / 60.0)
    rotation = offset.get("rotation", rest.rotation)
    world.add_body(b.hull, b.mass, center_of_mass=b.com, position=rest.position + offset.get("position", np.zeros(3)), rotation=rotation)
    run = world.run(seconds)
    return _period_and_decrement(np.asarray(run.time), coordinate(run))


def _heave(r: hull.RunResult) -> npt.NDArray[np.float64]:
    return np.asarray(r.position)[:, 0, 1]


def _angle(axis: int) -> Callable[[hull.RunResult], npt.NDArray[np.float64]]:
    def angle(r: hull.RunResult) -> npt.NDArray[np.float64]:
        q = np.asarray(r.rotation)[:, 0, :]
        return 2.0 * np.arctan2(q[:, axis], q[:, 3])

    return angle


DECAYS = {
    # body: [(dof, coordinate, release)]
    "hemisphere": [
        ("y", _heave, {"position": np.array([0.0, -0.1, 0.0])}),
        ("rz", _angle(2), {"rotation": _rotation(2, 1.0)}),
    ],
    "barge": [
        ("y", _heave, {"position": np.array([0.0, -0.1, 0.0])}),
        ("rx", _angle(0), {"rotation": _rotation(0, 1.0)}),
        ("rz", _angle(2), {"rotation": _rotation(2, 0.5)}),
    ],
    "wigley": [
        ("y", _heave, {"position": np.array([0.0, -0.03, 0.0])}),
        ("rz", _angle(2), {"rotation": _rotation(2, 0.5)}),
    ],
}


def test_free_decay_in_world_with_the_defaults_matches_capytaine(coefficients: dict) -> None:
    # Every default term on, radiation from hull's own solve: periods within 5 % and
    # logarithmic decrements within 20 % of capytaine's.
    for name, decays in DECAYS.items():
        b, _, theirs = coefficients[name]
        for dof, coordinate, release in decays:
            period, decrement = _decay(b, coordinate, release, 6.0 * theirs.periods[dof])
            zeta = theirs.damping_ratios[dof]
            expected = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta * zeta)
            print(f"{name} {dof}: period {period:.4f} s (capytaine {theirs.periods[dof]:.4f}), decrement {decrement:.4f} ({expected:.4f})")
            assert abs(period / theirs.periods[dof] - 1.0) < 0.05, (name, dof, period, theirs.periods[dof])
            assert abs(decrement / expected - 1.0) < 0.20, (name, dof, decrement, expected)
