"""Waves from Python: linear incident-wave pressure against capytaine's Froude-Krylov forces
(the independent reference, from the package registry) and against the sphere's closed form,
finite-depth seas, and height fields whose water moves, refilled in a running World."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from scipy.optimize import brentq

import hull

G = 9.81
RHO = 1025.0
SAMPLES = 16


def _first_harmonic(solver: hull.Solver, water: hull.AiryWaves, position: list[float], period: float) -> np.ndarray:
    """Complex amplitude of the force, ``f ~ Re(F e^{-i w t})``, over one period (16 instants)."""
    total = np.zeros(3, dtype=complex)
    for i in range(SAMPLES):
        t = period * i / SAMPLES
        f = np.asarray(solver.compute(water, position, [0.0, 0.0, 0.0, 1.0], time=t).force)
        total += 2.0 * f * np.exp(1j * 2.0 * math.pi * i / SAMPLES) / SAMPLES
    return total


def test_submerged_sphere_wave_force_decays_as_linear_theory_says() -> None:
    sphere = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=5, radius=1.0))
    solver = hull.Solver(sphere)
    a, wavelength = 0.3, 20.0
    k = 2.0 * math.pi / wavelength
    period = 2.0 * math.pi / math.sqrt(G * k)
    linear = hull.AiryWaves([a], [wavelength], density=RHO)
    following = hull.AiryWaves([a], [wavelength], density=RHO, pressure="surface")
    assert linear.pressure == "linear" and following.pressure == "surface"
    amplitude = RHO * G * (4.0 / 3.0 * math.pi) * a * k
    for depth in (2.0, 4.0, 8.0):
        expected = amplitude * math.exp(-k * depth)
        f = _first_harmonic(solver, linear, [0.0, -depth, 0.0], period)
        assert abs(abs(f[0]) / expected - 1.0) < 0.03, (depth, abs(f[0]), expected)
        assert abs(abs(f[1]) / expected - 1.0) < 0.03, (depth, abs(f[1]), expected)
        # Kerner's surface-following pressure: the same horizontal force at every depth.
        g = _first_harmonic(solver, following, [0.0, -depth, 0.0], period)
        assert abs(abs(g[0]) / amplitude - 1.0) < 0.03


def test_box_froude_krylov_forces_match_capytaine() -> None:
    capytaine = pytest.importorskip("capytaine")
    length, beam, draft, a = 4.0, 2.0, 1.0, 0.01
    box = trimesh.creation.box(extents=(length, 2.0 * draft, beam)).subdivide_to_size(0.1)
    ours = hull.Solver(hull.Hull.from_trimesh(box))
    # capytaine: z up, the same box, its immersed half.
    mesh = capytaine.Mesh(vertices=np.asarray(box.vertices)[:, [0, 2, 1]] * [1.0, -1.0, 1.0], faces=np.asarray(box.faces))
    body = capytaine.FloatingBody(mesh=mesh, dofs=capytaine.rigid_body_dofs(rotation_center=(0, 0, 0))).immersed_part()
    for wavelength in (6.0, 12.0, 40.0):
        k = 2.0 * math.pi / wavelength
        omega = math.sqrt(G * k)
        water = hull.AiryWaves([a], [wavelength], density=RHO)
        f = _first_harmonic(ours, water, [0.0, 0.0, 0.0], 2.0 * math.pi / omega)
        problem = capytaine.DiffractionProblem(body=body, wave_direction=0.0, omega=omega, rho=RHO, g=G)
        fk = capytaine.bem.airy_waves.froude_krylov_force(problem)
        surge, heave = abs(fk["Surge"]) * a, abs(fk["Heave"]) * a
        assert abs(abs(f[0]) / surge - 1.0) < 0.02, (wavelength, abs(f[0]), surge)
        assert abs(abs(f[1]) / heave - 1.0) < 0.02, (wavelength, abs(f[1]), heave)


def test_finite_depth_sea_has_finite_depth_wavelengths() -> None:
    sea = hull.Sea.jonswap(1.0, 8.0, gamma=20.0, depth=5.0, seed=3, components=64)
    assert sea.depth == 5.0 and hull.Sea.jonswap(1.0, 8.0).depth is None
    k = sea.components[:, 1]
    omega_p = 2.0 * math.pi / 8.0
    expected = 2.0 * math.pi / brentq(lambda kk: G * kk * math.tanh(5.0 * kk) - omega_p**2, 1e-6, 10.0)
    assert abs(expected - 53.08) < 0.01
    assert abs(np.median(2.0 * math.pi / k) / expected - 1.0) < 0.05
    with pytest.raises(hull.WaterError, match="depth"):
        hull.Sea.jonswap(1.0, 8.0, depth=-1.0)
    with pytest.raises(hull.ArgumentError, match="linear"):
        hull.AiryWaves([0.1], [10.0], pressure="deep")


def test_a_moving_height_field_carries_a_boat_at_rest_and_refills_in_a_running_world() -> None:
    nx = nz = 41
    heights = np.zeros((nx, nz))
    still = hull.HeightField(heights, (-20.0, -20.0), 1.0)
    assert still.velocities is None
    current = np.zeros((nx, nz, 3))
    current[..., 0] = 1.0
    moving = hull.HeightField(heights, (-20.0, -20.0), 1.0, velocities=current)
    assert np.array_equal(moving.velocities, current)
    np.testing.assert_allclose(moving.velocity([3.0, -0.5, 2.0]), [1.0, 0.0, 0.0])
    world = hull.World(water=hull.HeightField(heights, (-20.0, -20.0), 1.0, velocities=np.zeros((nx, nz, 3))))
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 1.0)))
    body = world.add_body(box, mass=1000.0)
    world.run(2.0)
    assert abs(body.linear_velocity[0]) < 1e-6
    # The water starts to move: the drag carries the boat along +x.
    world.update_height_field(heights, velocities=current)
    world.run(3.0)
    assert body.linear_velocity[0] > 0.1
    assert world.water.velocities is not None
    # Move the window with the boat and refill it: the boat keeps floating on it.
    x = body.position[0]
    world.update_height_field(heights + 0.05, origin=(x - 20.0, -20.0))
    assert world.water.origin == (x - 20.0, -20.0)
    world.run(1.0)
    assert abs(body.position[1] - 0.05) < 0.2
    with pytest.raises(hull.ArgumentError, match="shape"):
        world.update_height_field(np.zeros((3, 3)))
    world.water = hull.FlatWater()
    with pytest.raises(hull.ArgumentError, match="not a HeightField"):
        world.update_height_field(heights)
    plain = hull.World(water=still)
    with pytest.raises(hull.ArgumentError, match="holds no velocities"):
        plain.update_height_field(heights, velocities=current)


def test_seas_on_the_step_grid_match_the_direct_sums() -> None:
    """The default ``sampling="grid"`` against ``"direct"``: every force on a heeled, moving
    Wigley hull in a JONSWAP sea within 1 %, in one call and in the batch."""
    boat = hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 40, 16)
    heel = math.radians(30.0)
    rotation = np.array([math.sin(heel / 2), 0.0, 0.0, math.cos(heel / 2)])
    position = np.array([1.0, 0.0, -2.0])
    params = hull.Params(damping=True)
    motion = dict(linear_velocity=[5.0, -0.5, 0.3], angular_velocity=[0.1, 0.2, 0.0], params=params)
    grid = hull.Sea.jonswap(2.0, 7.0, 3.3, spreading=8.0, components=32)
    direct = hull.Sea.jonswap(2.0, 7.0, 3.3, spreading=8.0, components=32, sampling="direct")
    assert (grid.sampling, direct.sampling) == ("grid", "direct")
    for t in (0.0, 2.5):
        g = hull.compute(boat, grid, position, rotation, time=t, **motion)
        d = hull.compute(boat, direct, position, rotation, time=t, **motion)
        assert np.linalg.norm(g.force - d.force) < 0.01 * np.linalg.norm(d.force)
        assert np.linalg.norm(g.torque - d.torque) < 0.01 * np.linalg.norm(d.torque)
    solver = hull.Solver(boat)
    positions, rotations = np.tile(position, (4, 1)), np.tile(rotation, (4, 1))
    fg, _ = solver.compute_batch(grid, positions, rotations, time=1.0, params=params)
    fd, _ = solver.compute_batch(direct, positions, rotations, time=1.0, params=params)
    assert np.all(np.linalg.norm(fg - fd, axis=1) < 0.01 * np.linalg.norm(fd, axis=1))
    airy = hull.AiryWaves([0.2, 0.1, 0.1], [6.0, 9.0, 14.0], sampling="direct")
    assert airy.sampling == "direct"
    with pytest.raises(hull.ArgumentError, match="sampling"):
        hull.AiryWaves([0.2], [6.0], sampling="fast")  # type: ignore[arg-type]
