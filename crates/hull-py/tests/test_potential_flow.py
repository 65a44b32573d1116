"""Free decay in ``World`` with radiation coefficients from capytaine (linear potential flow,
boundary elements) against capytaine's own natural periods and damping ratios: a floating
hemisphere in heave (and its coefficients against the published analytic ones), a box barge
in heave, pitch and roll.

capytaine is the independent reference; the test checks that hull's coupling (the added
mass folded into the generalised mass, the damping on the relative velocity, the forces at
the lead pose) moves the body as the coefficients say. Periods within 5 %, logarithmic
decrements within 20 %."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

import hull

capytaine = pytest.importorskip("capytaine")

RHO = 1000.0
WATER = hull.FlatWater(density=RHO)


def _heave(r: hull.RunResult) -> np.ndarray:
    return np.asarray(r.position)[:, 0, 1]


def _angle(r: hull.RunResult, axis: int) -> np.ndarray:
    """The rotation angle about body ``axis`` (0 = x, 2 = z) from the scalar-last quaternions."""
    q = np.asarray(r.rotation)[:, 0, :]
    return 2.0 * np.arctan2(q[:, axis], q[:, 3])


def _period_and_decrement(t: np.ndarray, x: np.ndarray) -> tuple[float, float]:
    """Mean period from upward crossings of the final mean, and the mean logarithmic decrement
    of the first successive maxima."""
    mean = x[len(x) // 2 :].mean()
    s = x - mean
    up = np.where((s[:-1] < 0) & (s[1:] >= 0))[0]
    crossings = t[up] - s[up] * (t[up + 1] - t[up]) / (s[up + 1] - s[up])
    period = float(np.diff(crossings).mean())
    peaks = [s[a:b].max() for a, b in zip(up[:-1], up[1:])]
    n = min(len(peaks) - 1, 3)
    decrement = math.log(peaks[0] / peaks[n]) / n
    return period, decrement


def _decay(h: hull.Hull, mass: float, com: np.ndarray, coefficients: hull.RadiationCoefficients, offset: dict) -> hull.RunResult:
    rest = hull.equilibrium(h, mass, com, WATER)
    world = hull.World(water=WATER, dt=1.0 / 60.0)
    params = hull.Params(damping=False, viscous=False, pressure_drag=False, suction=False, slamming=False, air=False)
    position = rest.position + offset.get("position", np.zeros(3))
    rotation = offset.get("rotation", rest.rotation)
    world.add_body(
        h,
        mass,
        center_of_mass=com,
        position=position,
        rotation=rotation,
        params=params,
        added_mass=coefficients.added_mass,
        radiation_damping=coefficients.damping,
    )
    seconds = 6.0 * max(coefficients.periods.values())
    return world.run(seconds)


def _rotation(axis: int, degrees: float) -> np.ndarray:
    q = np.zeros(4)
    q[axis] = math.sin(math.radians(degrees) / 2.0)
    q[3] = math.cos(math.radians(degrees) / 2.0)
    return q


def _check(name: str, measured: tuple[float, float], coefficients: hull.RadiationCoefficients, dof: str) -> None:
    period, decrement = measured
    expected_period = coefficients.periods[dof]
    zeta = coefficients.damping_ratios[dof]
    expected_decrement = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta * zeta)
    print(f"{name} {dof}: period {period:.4f} s vs capytaine {expected_period:.4f} s; decrement {decrement:.4f} vs {expected_decrement:.4f}")
    assert abs(period / expected_period - 1.0) < 0.05, (name, dof, period, expected_period)
    assert abs(decrement / expected_decrement - 1.0) < 0.20, (name, dof, decrement, expected_decrement)


def test_hemisphere_heave_decays_as_capytaine_says() -> None:
    # A sphere of radius 1 m at half the water's density floats as a hemisphere; its centre
    # of mass 0.2 m below the centre keeps it upright.
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=3, radius=1.0))
    mass = RHO * 2.0 / 3.0 * math.pi
    com = np.array([0.0, -0.2, 0.0])
    c = hull.radiation_from_capytaine(h, mass, com, water=WATER)
    # The published heave coefficients of the hemisphere (Hulme 1982) near its natural
    # frequency, k R = 1.05: added mass 0.43 and damping 0.39 of ρ 2/3 π R³ (times ω):
    # capytaine's within 10 %.
    nu = c.frequencies["y"] ** 2 / WATER.gravity
    assert 0.9 < nu < 1.2
    displaced = RHO * 2.0 / 3.0 * math.pi
    assert abs(c.added_mass[1, 1] / displaced / 0.43 - 1.0) < 0.1, c.added_mass[1, 1] / displaced
    heave = _decay(h, mass, com, c, {"position": np.array([0.0, -0.1, 0.0])})
    _check("hemisphere", _period_and_decrement(np.asarray(heave.time), _heave(heave)), c, "y")


def test_box_barge_heave_pitch_and_roll_decay_as_capytaine_says() -> None:
    # 20 × 4 × 8 m box (x long, y up), 2 m draft: centre of mass at the waterline.
    box = trimesh.creation.box(extents=(20.0, 4.0, 8.0)).subdivide_to_size(1.0)
    h = hull.Hull.from_trimesh(box)
    mass = RHO * 20.0 * 8.0 * 2.0
    com = np.array([0.0, 0.0, 0.0])
    c = hull.radiation_from_capytaine(h, mass, com, water=WATER)
    heave = _decay(h, mass, com, c, {"position": np.array([0.0, -0.1, 0.0])})
    _check("barge", _period_and_decrement(np.asarray(heave.time), _heave(heave)), c, "y")
    rest = hull.equilibrium(h, mass, com, WATER)
    roll = _decay(h, mass, com, c, {"rotation": _rotation(0, 3.0)})
    _check("barge", _period_and_decrement(np.asarray(roll.time), _angle(roll, 0)), c, "rx")
    pitch = _decay(h, mass, com, c, {"rotation": _rotation(2, 0.5)})
    _check("barge", _period_and_decrement(np.asarray(pitch.time), _angle(pitch, 2)), c, "rz")
    assert rest.draft == pytest.approx(2.0, rel=1e-6)
