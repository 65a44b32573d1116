"""The rapier-backed World: the seed paper's scene, teleporting, driving, time series."""

from __future__ import annotations

import io
import sys

import numpy as np
import pytest
import trimesh

import hull


def cube() -> hull.Hull:
    return hull.Hull.from_trimesh(trimesh.creation.box(extents=(1.0, 1.0, 1.0)))


def test_seed_scene() -> None:
    # Water at 0, seabed at -5, fresh water, rigid-body drag 0.5: the 800 kg cube floats
    # 0.8 m deep; the 1100 kg one sinks and rests on the seabed.
    world = hull.World(water=hull.FlatWater(0.0, density=1000.0), seabed=-5.0)
    params = hull.Params(damping={"linear": 800.0, "angular": 130.0}, viscous=False, pressure_drag=False, suction=False, slamming=False, air=False)
    floating = world.add_body(cube(), 800.0, position=(0.0, 0.5, 0.0), linear_damping=0.5, params=params)
    sinking = world.add_body(cube(), 1100.0, position=(3.0, 0.5, 0.0), linear_damping=0.5, params=params)
    result = world.run(40.0)
    draft = 0.5 - floating.position[1]
    assert draft == pytest.approx(0.8, abs=2e-3)
    assert sinking.position[1] - 0.5 == pytest.approx(-5.0, abs=0.02)
    assert result.position.shape == (round(40.0 / world.dt), 2, 3)
    assert result.time[-1] == pytest.approx(40.0, rel=1e-4)
    f = floating.forces
    assert f.breakdown["hydrostatic"].force[1] == pytest.approx(800.0 * 9.81, rel=1e-3)


def test_teleport_and_velocity_setters() -> None:
    world = hull.World()
    body = world.add_body(cube(), 500.0)
    body.position = (1.0, -2.0, 3.0)
    np.testing.assert_allclose(body.position, [1.0, -2.0, 3.0], atol=1e-6)
    body.linear_velocity = (0.0, 1.0, 0.0)
    np.testing.assert_allclose(body.linear_velocity, [0.0, 1.0, 0.0], atol=1e-6)
    body.rotation = np.eye(3)
    np.testing.assert_allclose(body.rotation, [0.0, 0.0, 0.0, 1.0], atol=1e-6)
    world.step(60)
    assert body.position[1] > -2.0, "a light body rises"
    assert body.mass == pytest.approx(500.0, rel=1e-6)


def test_a_body_without_pieces_floats_as_one_with_them() -> None:
    # Two cubes in two worlds, one with keep_pieces off: the pieces come from the same pass as
    # the forces, so the forces and the motion are the same bit for bit; the second has no
    # pieces, and asking for them says how to get them.
    params = hull.Params(damping={"linear": 800.0, "angular": 130.0})
    worlds = [hull.World(water=hull.FlatWater(0.0, density=1000.0)) for _ in range(2)]
    a, b = (w.add_body(cube(), 600.0, position=(0.0, 0.3, 0.0), params=params) for w in worlds)
    assert a.keep_pieces and b.keep_pieces
    b.keep_pieces = False
    assert not b.keep_pieces
    for w in worlds:
        w.step(1)
    fa, fb = a.forces, b.forces
    np.testing.assert_array_equal(fb.force, fa.force)
    np.testing.assert_array_equal(fb.torque, fa.torque)
    assert fb.wetted_area == fa.wetted_area and fb.waterline_length == fa.waterline_length
    assert fb.displaced_volume == pytest.approx(fa.displaced_volume, rel=1e-5)
    assert len(fa.submerged_triangles) > 0
    for name in ("submerged_triangles", "submerged_depths", "waterline", "center_of_buoyancy"):
        with pytest.raises(hull.StepError, match="keep_pieces"):
            getattr(fb, name)
    for w in worlds:
        w.run(40.0)
    # Settled: the same Archimedes draft, and the same bits all along.
    np.testing.assert_array_equal(b.position, a.position)
    np.testing.assert_array_equal(b.rotation, a.rotation)
    assert b.forces.breakdown["hydrostatic"].force[1] == pytest.approx(600.0 * 9.81, rel=2e-3)


def test_thrust_drives_a_barge() -> None:
    barge = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 0.8, 1.6)))
    world = hull.World()
    body = world.add_body(barge, 0.5 * 1025.0 * barge.volume)
    engine = body.add_thruster((-1.9, -0.3, 0.0), (1.0, 0.0, 0.0), 2000.0)
    body.set_throttle(engine, 1.0)
    result = world.run(20.0)
    speed = np.linalg.norm(result.linear_velocity[-1, 0])
    assert speed > 0.5
    assert result.position[-1, 0, 0] > 5.0


def test_bodies_added_with_one_hull_move_as_bodies_with_their_own() -> None:
    # World.add_body shares one f32 mesh among the bodies added with the same Hull: three
    # boats from one Hull and three from three Hull objects, dropped at different heights
    # and tilts, move the same, bit for bit.
    def fleet(hulls: list[hull.Hull]) -> np.ndarray:
        world = hull.World()
        bodies = [
            world.add_body(h, 300.0, position=(3.0 * k, 0.2 * k, 0.0), rotation=(np.sin(0.025 * k), 0.0, 0.0, np.cos(0.025 * k)))
            for k, h in enumerate(hulls)
        ]
        world.step(90)
        return np.array([np.concatenate([b.position, b.rotation]) for b in bodies])

    one = cube()
    shared, separate = fleet([one, one, one]), fleet([cube(), cube(), cube()])
    np.testing.assert_array_equal(shared, separate)
    # Afloat (300 kg in a 1 m³ cube of sea water: a 0.29 m draft), not falling.
    assert np.all(np.abs(shared[:, 1]) < 0.5)


class _Terminal(io.StringIO):
    """A stand-in for a terminal's standard error."""

    def isatty(self) -> bool:
        return True


def _short_run(progress: bool = True) -> hull.RunResult:
    world = hull.World()
    world.add_body(cube(), 500.0)
    return world.run(60 * world.dt, progress=progress)


def test_progress_to_a_file_writes_lines_without_redraws(monkeypatch: pytest.MonkeyPatch) -> None:
    out = io.StringIO()  # not a terminal
    monkeypatch.setattr(sys, "stderr", out)
    _short_run()
    text = out.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert 5 <= len(lines) <= 11 and lines[-1].startswith("World.run: 100%")
    assert all("ETA" in line and "elapsed" in line for line in lines)
    out.truncate(0)
    _short_run(progress=False)
    assert out.getvalue() == ""


def test_progress_on_a_terminal_uses_tqdm(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("tqdm")
    out = _Terminal()
    monkeypatch.setattr(sys, "stderr", out)
    _short_run()
    text = out.getvalue()
    assert "World.run" in text and "100%" in text and "60/60" in text and "step/s" in text


def test_progress_on_a_terminal_without_tqdm_draws_its_own_bar(monkeypatch: pytest.MonkeyPatch) -> None:
    out = _Terminal()
    monkeypatch.setattr(sys, "stderr", out)
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm fails
    _short_run()
    text = out.getvalue()
    assert text.count("\r") >= 50 and text.endswith("\n")
    assert "100%" in text and "ETA" in text and "step/s" not in text


def test_mass_reads_right_before_the_first_step() -> None:
    world = hull.World()
    body = world.add_body(cube(), 500.0, center_of_mass=(0.1, -0.1, 0.0))
    assert body.mass == pytest.approx(500.0, rel=1e-6)  # an f32 of 500


def test_params_none_switches_a_term_off() -> None:
    # `None` is off, as `False` is; a term not given keeps its default (on).
    for off in [None, False]:
        p = hull.Params(viscous=off)
        assert "viscous" not in p.enabled and "pressure_drag" in p.enabled
    assert "viscous" in hull.Params().enabled
    h = cube()
    water = hull.FlatWater()
    moving = dict(linear_velocity=(2.0, 0.0, 0.0))
    f = hull.compute(h, water, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), params=hull.Params(viscous=None), **moving)  # type: ignore[arg-type]
    assert np.all(f.breakdown["viscous"].force == 0.0)
    g = hull.compute(h, water, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), params=hull.Params(), **moving)  # type: ignore[arg-type]
    assert g.breakdown["viscous"].force[0] < 0.0
