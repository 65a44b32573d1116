"""Regression tests for what the Python API fuzz (test_fuzz_api.py) found: integer
arguments that raised OverflowError, a run length that overflowed the allocator, a sea
state that tried to allocate 2^40 components, wave queries that returned NaN at huge times,
and an equilibrium search that could loop for ever."""

from __future__ import annotations

import pytest

import hull


def test_integer_and_overflow_arguments_are_hull_errors(box_hull: hull.Hull) -> None:
    world = hull.World()
    body = world.add_body(box_hull, 500.0)
    body.add_thruster((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 100.0)
    with pytest.raises(hull.ArgumentError, match="^n: expected a non-negative integer below 2.64, got -1$"):
        world.step(-1)
    with pytest.raises(hull.ArgumentError, match="^n: .*got a bool"):
        world.step(True)
    with pytest.raises(hull.ArgumentError, match="^index: expected a non-negative integer"):
        body.set_throttle(-1, 0.5)
    with pytest.raises(hull.ArgumentError, match="^index: expected a non-negative integer"):
        body.set_rudder_angle(2**70, 0.1)
    with pytest.raises(hull.ArgumentError, match="64 GB"):
        world.run(1e300)
    with pytest.raises(hull.WaterError, match="components"):
        hull.Sea.jonswap(1.0, 6.0, components=10**9)
    with pytest.raises(hull.ArgumentError, match="^seed: expected a non-negative integer"):
        hull.Sea.jonswap(1.0, 6.0, seed=-3)
    with pytest.raises(hull.ArgumentError, match="^components: expected a non-negative integer"):
        hull.Sea.pierson_moskowitz(1.0, 6.0, components="8")
    with pytest.raises(hull.WaterError, match="not finite"):
        hull.AiryWaves([0.3], [12.0]).height(0.0, 0.0, 1e308)
    with pytest.raises(hull.WaterError, match="not finite"):
        hull.AiryWaves([0.3], [12.0]).velocity((0.0, -1.0, 0.0), 1e308)
    with pytest.raises(hull.ArgumentError, match="max_iterations"):
        hull.equilibrium(box_hull, 100.0, max_iterations=0)
    with pytest.raises(hull.ArgumentError, match="tolerance"):
        hull.equilibrium(box_hull, 100.0, tolerance=float("nan"))
    with pytest.raises(hull.ArgumentError, match="heel"):
        hull.equilibrium(box_hull, 100.0, heel_deg=float("inf"))


def test_analysis_helpers_refuse_what_they_cannot_solve(box_hull: hull.Hull) -> None:
    # Found with warnings as errors: a weight that overflows or underflows made the
    # equilibrium residuals NaN, and complex input was cast to real with only a warning.
    for mass in (1.8e307, 5e-324):
        with pytest.raises(hull.ArgumentError, match="mass"):
            hull.equilibrium(box_hull, mass)
        with pytest.raises(hull.ArgumentError, match="mass"):
            hull.gz_curve(box_hull, mass, None, [0.0, 10.0])
    with pytest.raises(hull.ArgumentError, match="center_of_mass: expected 3 real numbers, got dtype complex"):
        hull.equilibrium(box_hull, 100.0, [0.0, 1j, 0.0])
    with pytest.raises(hull.ArgumentError, match="heel_deg: expected real numbers"):
        hull.gz_curve(box_hull, 100.0, None, [0.0, 1j])


def test_world_refuses_what_f32_cannot_hold(box_hull: hull.Hull) -> None:
    """The world steps in f32: a step that is zero or infinite there, and positions,
    velocities, gravity or a seabed beyond f32's range, would reach rapier as zeros and
    infinities. They are refused by name, as `BoatBatch` refuses them."""
    for dt in (1e-50, 1e300, 1e-40):
        with pytest.raises(hull.ArgumentError, match=r"^dt: expected a positive time step \(s\) that is normal in f32"):
            hull.World(dt=dt)
    with pytest.raises(hull.ArgumentError, match=r"^gravity: expected values within ±3.4e38 \(f32\)"):
        hull.World(gravity=(0.0, -1e39, 0.0))
    with pytest.raises(hull.ArgumentError, match=r"^seabed: expected a level within ±3.4e38 m \(f32\)"):
        hull.World(seabed=-1e39)
    world = hull.World(dt=1e-3)
    assert world.dt == pytest.approx(1e-3)
    with pytest.raises(hull.ArgumentError, match=r"^position: expected values within ±3.4e38 \(f32\)"):
        world.add_body(box_hull, 500.0, position=(0.0, 1e39, 0.0))
    body = world.add_body(box_hull, 500.0)
    for name in ("position", "linear_velocity", "angular_velocity"):
        with pytest.raises(hull.ArgumentError, match=rf"^{name}: expected values within ±3.4e38 \(f32\)"):
            setattr(body, name, (1e39, 0.0, 0.0))
    world.step(3)
    assert all(abs(x) < 1e3 for x in body.position)
    with pytest.raises(hull.ArgumentError, match=r"^dt: expected a positive time step \(s\) that is normal in f32"):
        hull.BoatBatch(box_hull, 500.0, 2, dt=1e-50)
    # Its scalar gravity too: 1e39 would be an infinite gravity in every boat's world.
    with pytest.raises(hull.ArgumentError, match=r"^gravity: expected g ≥ 0 .* within f32's range"):
        hull.BoatBatch(box_hull, 500.0, 2, gravity=1e39)
    assert len(hull.BoatBatch(box_hull, 500.0, 2, gravity=3.0e38)) == 2
