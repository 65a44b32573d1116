"""Issue 18's Pythonic objects: a repr for every class, and pickles (for multiprocessing and
Ray) that rebuild the same object, bit for bit."""

from __future__ import annotations

import multiprocessing
import pickle

import numpy as np
import pytest
import trimesh

import hull


def _box() -> hull.Hull:
    return hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 3.0)))


WATERS = {
    "flat": lambda: hull.FlatWater(0.3, density=1000.0, current=(0.5, 0.0, -0.2), gravity=9.8),
    "airy": lambda: hull.AiryWaves([0.3, 0.1], [14.0, 6.0], [0.2, 1.0], [0.0, 1.0], depth=8.0, pressure="surface"),
    "gerstner": lambda: hull.GerstnerWaves([0.3, 0.1], [14.0, 6.0], steepness=0.6),
    "jonswap": lambda: hull.Sea.jonswap(1.5, 6.0, 2.0, direction=0.4, spreading=5.0, components=12, seed=2**40 + 7, depth=20.0),
    "pierson-moskowitz": lambda: hull.Sea.pierson_moskowitz(1.0, 5.0, components=8, sampling="direct"),
    "height field": lambda: hull.HeightField(
        np.random.default_rng(1).normal(0.0, 0.1, size=(12, 9)), (-6.0, -4.0), 1.0,
        velocities=np.random.default_rng(2).normal(0.0, 0.3, size=(12, 9, 3)), edge="clamp",
    ),
}


@pytest.mark.parametrize("name", list(WATERS))
def test_every_water_pickles_to_the_same_bits(name: str) -> None:
    water = WATERS[name]()
    again = pickle.loads(pickle.dumps(water))
    assert type(again) is type(water) and repr(again) == repr(water)
    h = _box()
    rng = np.random.default_rng(5)
    positions = rng.uniform(-0.5, 0.5, size=(20, 3))
    rotations = np.tile([0.0, 0.0, 0.0, 1.0], (20, 1))
    velocities = rng.uniform(-2.0, 2.0, size=(20, 3))
    a = hull.Solver(h).compute_batch(water, positions, rotations, linear_velocities=velocities, time=1.7)
    b = hull.Solver(h).compute_batch(again, positions, rotations, linear_velocities=velocities, time=1.7)
    np.testing.assert_array_equal(a.force, b.force)
    np.testing.assert_array_equal(a.torque, b.torque)
    x = np.linspace(-3.0, 3.0, 7)
    np.testing.assert_array_equal(water.height(x, x, 0.9), again.height(x, x, 0.9))


def test_hull_params_and_forces_pickle() -> None:
    h = _box()
    again = pickle.loads(pickle.dumps(h))
    np.testing.assert_array_equal(again.vertices, h.vertices)
    np.testing.assert_array_equal(again.triangles, h.triangles)
    assert again.volume == h.volume and again.is_outward
    params = hull.Params(damping={"linear": 800.0}, viscous=False, slamming={"max_acceleration": 40.0})
    assert pickle.loads(pickle.dumps(params)) == params
    assert params != hull.Params() and hull.Params() == hull.Params()
    water = hull.Sea.jonswap(1.0, 5.0, components=6, seed=3)
    f = hull.compute(h, water, (0.1, -0.2, 0.0), (0.1, 0.0, 0.0, np.sqrt(0.99)), linear_velocity=(1.0, 0.0, 0.0), params=params, time=2.0)
    g = pickle.loads(pickle.dumps(f))
    for name in ["force", "torque", "center_of_mass", "submerged_triangles", "submerged_depths", "waterline", "center_of_buoyancy"]:
        np.testing.assert_array_equal(getattr(g, name), getattr(f, name), err_msg=name)
    assert (g.wetted_area, g.waterline_length, g.displaced_volume) == (f.wetted_area, f.waterline_length, f.displaced_volume)
    assert g.breakdown.keys() == f.breakdown.keys()
    for k, w in f.breakdown.items():
        np.testing.assert_array_equal(g.breakdown[k].force, w.force)
        np.testing.assert_array_equal(g.breakdown[k].torque, w.torque)
    # A World body's forces without pieces pickle without them.
    world = hull.World()
    body = world.add_body(h, 900.0)
    body.keep_pieces = False
    world.step(2)
    bare = pickle.loads(pickle.dumps(body.forces))
    np.testing.assert_array_equal(bare.force, body.forces.force)
    with pytest.raises(hull.StepError, match="keep_pieces"):
        bare.submerged_triangles


def test_analysis_results_pickle() -> None:
    h = _box()
    mass = 0.4 * 1025.0 * h.volume
    for result in [hull.equilibrium(h, mass), hull.gz_curve(h, mass, None, [0.0, 20.0]), hull.hydrostatics(h, 0.4)]:
        again = pickle.loads(pickle.dumps(result))
        assert type(again) is type(result)
        for field in result.__dataclass_fields__:
            np.testing.assert_array_equal(getattr(again, field), getattr(result, field))


def _gz_in_another_process(args: tuple[hull.Hull, float]) -> list[float]:
    h, mass = args
    return [float(v) for v in hull.gz_curve(h, mass, None, [10.0, 30.0]).gz]


def test_a_hull_goes_to_another_process() -> None:
    h = _box()
    mass = 0.4 * 1025.0 * h.volume
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        (remote,) = pool.map(_gz_in_another_process, [(h, mass)])
    assert remote == [float(v) for v in hull.gz_curve(h, mass, None, [10.0, 30.0]).gz]


def test_every_class_has_a_python_repr() -> None:
    h = _box()
    world = hull.World(water=hull.FlatWater(0.0))
    body = world.add_body(h, 900.0)
    run = world.run(2 * world.dt)
    f = hull.compute(h, hull.FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    batch = hull.Solver(h).compute_batch(hull.FlatWater(), np.zeros((2, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (2, 1)))
    expected = [
        (h, r"^Hull\(8 vertices, 12 triangles, volume=6\.0 m³, closed=True\)$"),
        (hull.Solver(h), r"^Solver\(Hull\(8 vertices"),
        (hull.FlatWater(0.3, current=(1.0, 0.0, 0.0)), r"^FlatWater\(level=0\.3, current=\(1\.0, 0\.0, 0\.0\)\)$"),
        (WATERS["airy"](), r"^AiryWaves\(2 components, mean_level=0\.0, depth=8\.0, pressure='surface'\)$"),
        (WATERS["gerstner"](), r"^GerstnerWaves\(2 components, steepness=0\.6"),
        (WATERS["jonswap"](), r"^Sea\.jonswap\(hs=1\.5, tp=6\.0, gamma=2\.0, direction=0\.4, spreading=5\.0, components=12, seed=1099511627783, depth=20\.0\)$"),
        (WATERS["height field"](), r"^HeightField\(12 × 9 nodes, origin=\(-6\.0, -4\.0\), spacing=1\.0, velocities=yes, edge='clamp'\)$"),
        (hull.Params(viscous=False), r"^Params\(enabled=\['pressure_drag', "),
        (f, r"^Forces\(force=\["),
        (f.breakdown["hydrostatic"], r"^Wrench\(force=\["),
        (batch, r"^Batch\(2 poses: force, torque\)$"),
        (world, r"^World\(1 body, t=0\.0333\d* s, dt=0\.01666\d* s, water=FlatWater\(level=0\.0\)\)$"),
        (body, r"^Body\(0 of its World, mass=900\.0 kg, position=\["),
        (run, r"^RunResult\(2 steps of 1 bodies, t=0\.01666\d* to 0\.0333\d* s\)$"),
    ]
    for obj, pattern in expected:
        assert __import__("re").match(pattern, repr(obj)), f"{type(obj).__name__}: {obj!r}"
        assert "object at 0x" not in repr(obj)
