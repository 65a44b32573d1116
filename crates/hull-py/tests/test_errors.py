"""Every wrong input raises the documented exception (a hull.HullError) with a message that
names the problem; hypothesis fuzzes the constructors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import hull

TRI = [[0, 1, 2]]
VERTS = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]


@pytest.mark.parametrize(
    "vertices, triangles, error, message",
    [
        ([[0.0, 0.0], [1.0, 0.0]], TRI, hull.ArgumentError, "vertices: expected shape (n, 3), got (2, 2)"),
        (VERTS, [[0, 1]], hull.ArgumentError, "triangles: expected shape (m, 3), got (1, 2)"),
        (VERTS, [[0.0, 1.0, 2.0]], hull.ArgumentError, "triangles: expected an integer array, got dtype float64"),
        (VERTS, [[0, 1, 7]], hull.MeshError, "triangle 0, corner 2: vertex index 7 is out of range"),
        (VERTS, [[0, 1, -1]], hull.ArgumentError, "triangles: triangle 0, corner 2: index -1"),
        ([[0.0, np.nan, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], TRI, hull.ArgumentError, "vertices: value 1"),
        (np.zeros((0, 3)), np.zeros((0, 3), dtype=int), hull.MeshError, "empty"),
        ([[True, False, True]] * 3, TRI, hull.ArgumentError, "vertices: expected a float array, got dtype bool"),
        ("not an array", TRI, hull.ArgumentError, "vertices"),
    ],
)
def test_hull_errors(vertices: object, triangles: object, error: type, message: str) -> None:
    with pytest.raises(error) as e:
        hull.Hull(vertices, triangles)  # type: ignore[arg-type]
    assert message in str(e.value)
    assert isinstance(e.value, hull.HullError)


def test_check_names_the_open_edge() -> None:
    with pytest.warns(hull.HullWarning, match="open"):
        h = hull.Hull(VERTS, TRI)
    assert not h.is_closed
    with pytest.raises(hull.MeshError, match="not closed: edge"):
        h.check()


def test_pose_and_water_errors(box_hull: hull.Hull) -> None:
    water = hull.FlatWater()
    with pytest.raises(hull.ArgumentError, match="position: expected shape \\(3,\\)"):
        hull.compute(box_hull, water, (0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    with pytest.raises(hull.ArgumentError, match="unit quaternion"):
        hull.compute(box_hull, water, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 2.0))
    with pytest.raises(hull.ArgumentError, match="rotation matrix"):
        hull.compute(box_hull, water, (0.0, 0.0, 0.0), np.eye(3) * 2.0)
    with pytest.raises(hull.ArgumentError, match="position: value 1"):
        hull.compute(box_hull, water, (0.0, np.nan, 0.0), (0.0, 0.0, 0.0, 1.0))
    with pytest.raises(hull.ArgumentError, match="water: expected"):
        hull.compute(box_hull, "sea", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # type: ignore[arg-type]
    with pytest.raises(hull.WaterError, match="density"):
        hull.FlatWater(0.0, density=-1.0)
    with pytest.raises(hull.WaterError, match="wavelength"):
        hull.AiryWaves([0.5], [0.0])
    with pytest.raises(hull.WaterError, match="steepness"):
        hull.GerstnerWaves([2.0], [10.0], steepness=1.0)
    with pytest.raises(hull.WaterError, match="hs"):
        hull.Sea.jonswap(-1.0, 8.0)
    with pytest.raises(hull.ArgumentError, match="heights: expected shape"):
        hull.HeightField(np.zeros(5), (0.0, 0.0), 1.0)
    grid = hull.HeightField(np.zeros((3, 3)), (0.0, 0.0), 1.0)
    with pytest.raises(hull.WaterError, match="outside the height-field grid"):
        hull.compute(box_hull, grid, (10.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    with pytest.raises(hull.ArgumentError, match="unknown coefficient"):
        hull.Params(viscous={"nonsense": 1.0})
    with pytest.raises(hull.StepError, match="invalid hydrodynamic parameter"):
        hull.Params(pressure_drag={"linear": -5.0})
    with pytest.raises(hull.ArgumentError, match="mass"):
        hull.World().add_body(box_hull, -3.0)
    with pytest.raises(hull.ArgumentError, match="gravity"):
        hull.World(gravity=(1.0, 0.0, 0.0))
    with pytest.raises(hull.ArgumentError, match="sinks"):
        hull.equilibrium(box_hull, 1e9, None)


def test_batch_shape_errors(box_hull: hull.Hull) -> None:
    solver = hull.Solver(box_hull)
    with pytest.raises(hull.ArgumentError, match="rotations: expected shape \\(2, 4\\) or \\(2, 3, 3\\)"):
        solver.compute_batch(hull.FlatWater(), np.zeros((2, 3)), np.zeros((3, 4)))


@settings(max_examples=300, deadline=None)
@given(
    vertices=st.one_of(
        hnp.arrays(
            dtype=st.sampled_from([np.float64, np.float32, np.int8, np.int64, np.bool_, np.complex64]),
            shape=hnp.array_shapes(min_dims=0, max_dims=3, max_side=5),
            elements=None,
        ),
        st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4), max_size=5),
        st.none(),
        st.text(max_size=3),
    ),
    triangles=st.one_of(
        hnp.arrays(
            dtype=st.sampled_from([np.int64, np.int32, np.uint32, np.float64, np.bool_]),
            shape=hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
            elements=None,
        ),
        st.lists(st.lists(st.integers(min_value=-3, max_value=2**33), max_size=4), max_size=4),
    ),
)
def test_hull_constructor_fuzz(vertices: object, triangles: object) -> None:
    try:
        h = hull.Hull(vertices, triangles)  # type: ignore[arg-type]
    except hull.HullError:
        return
    assert np.all(np.isfinite(h.vertices))
    f = hull.compute(h, hull.FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    assert np.all(np.isfinite(f.force)) and np.all(np.isfinite(f.torque))


@settings(max_examples=200, deadline=None)
@given(
    amplitude=st.floats(allow_nan=True, allow_infinity=True),
    wavelength=st.floats(allow_nan=True, allow_infinity=True),
    level=st.floats(allow_nan=True, allow_infinity=True),
    density=st.floats(allow_nan=True, allow_infinity=True),
    steepness=st.floats(allow_nan=True, allow_infinity=True),
)
def test_water_constructor_fuzz(amplitude: float, wavelength: float, level: float, density: float, steepness: float) -> None:
    for make in (
        lambda: hull.FlatWater(level, density),
        lambda: hull.AiryWaves([amplitude], [wavelength], density=density),
        lambda: hull.GerstnerWaves([amplitude], [wavelength], steepness=steepness),
        lambda: hull.Sea.jonswap(amplitude, wavelength, density=density),
        lambda: hull.HeightField(np.full((3, 3), level), (0.0, 0.0), wavelength),
    ):
        try:
            water = make()
            h = water.height(0.1, 0.1)
        except hull.HullError:
            continue
        assert np.isfinite(h)



# Issue 18's misuse traps: each error names the argument and the fix.


def test_a_mesh_object_in_place_of_the_arrays_points_to_from_trimesh() -> None:
    import trimesh

    with pytest.raises(hull.ArgumentError, match=r"Hull\.from_trimesh"):
        hull.Hull(trimesh.creation.box())  # type: ignore[call-arg]
    with pytest.raises(hull.ArgumentError, match="vertices .* and triangles"):
        hull.Hull(np.zeros((3, 3)))  # type: ignore[call-arg]


def test_swapped_hull_and_water_are_named(box_hull: hull.Hull) -> None:
    with pytest.raises(hull.ArgumentError, match="swapped"):
        hull.compute(hull.FlatWater(), box_hull, (0, 0, 0), (0, 0, 0, 1))  # type: ignore[arg-type]
    with pytest.raises(hull.ArgumentError, match="hull: expected hull.Hull, got str"):
        hull.compute("boat", hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1))  # type: ignore[arg-type]


def test_a_time_that_is_not_a_number_is_named(box_hull: hull.Hull) -> None:
    solver = hull.Solver(box_hull)
    for call in (
        lambda: hull.compute(box_hull, hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1), time="3"),  # type: ignore[arg-type]
        lambda: solver.compute(hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1), time="3"),  # type: ignore[arg-type]
        lambda: solver.compute_batch(hull.FlatWater(), np.zeros((2, 3)), np.tile([0, 0, 0, 1.0], (2, 1)), time="3"),  # type: ignore[arg-type]
    ):
        with pytest.raises(hull.ArgumentError, match="time: expected a real number of seconds, got str '3'"):
            call()
    with pytest.raises(hull.ArgumentError, match="time: expected a finite number"):
        solver.compute(hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1), time=float("nan"))
    # numpy scalars and ints are times.
    f = solver.compute(hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1), time=np.float32(2.0))
    assert np.all(np.isfinite(f.force))
    solver.compute(hull.FlatWater(), (0, 0, 0), (0, 0, 0, 1), time=3)


def test_a_run_of_no_time_is_refused(box_hull: hull.Hull) -> None:
    world = hull.World()
    world.add_body(box_hull, 500.0)
    for seconds in (0.0, -1.0):
        with pytest.raises(hull.ArgumentError, match="run: seconds must be positive"):
            world.run(seconds)


def test_plotting_without_matplotlib_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    # A None entry makes `import matplotlib.pyplot` raise ImportError.
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    curve = hull.GZCurve(heel_deg=np.array([0.0, 10.0]), gz=np.array([0.0, 0.1]))
    with pytest.raises(hull.MissingExtraError, match=r'pip install "\./crates/hull-py\[plot\]"') as caught:
        curve.plot()
    assert isinstance(caught.value, ImportError) and caught.value.name == "matplotlib"


def test_controls_out_of_range_are_errors_not_clamps(box_hull: hull.Hull) -> None:
    world = hull.World()
    body = world.add_body(box_hull, 500.0)
    with pytest.raises(hull.ArgumentError, match="direction: expected a non-zero vector"):
        body.add_thruster((0, 0, 0), (0, 0, 0), 1000.0)
    with pytest.raises(hull.ArgumentError, match="max_force"):
        body.add_thruster((0, 0, 0), (1, 0, 0), -5.0)
    k = body.add_thruster((0, 0, 0), (1, 0, 0), 1000.0)
    for throttle in (1.0001, -1.5, 2.0):
        with pytest.raises(hull.ArgumentError, match="throttle: expected -1"):
            body.set_throttle(k, throttle)
    body.set_throttle(k, -1.0)
    body.set_throttle(k, 1.0)
    r = body.add_rudder((-0.9, -0.3, 0.0), 0.1)
    with pytest.raises(hull.ArgumentError, match="radians .*degrees"):
        body.set_rudder_angle(r, 30.0)
    body.set_rudder_angle(r, math.radians(30.0))
    body.set_rudder_angle(r, -math.pi / 2)


def test_an_equilibrium_start_past_a_turn_is_named() -> None:
    barge = hull.Hull.from_trimesh(trimesh.creation.box(extents=(6.0, 1.0, 2.0)))
    for key in ("heel_deg", "trim_deg"):
        with pytest.raises(hull.ArgumentError, match=f"{key} is the starting angle, within ±360 degrees"):
            hull.equilibrium(barge, 3000.0, **{key: 1.2e16})
    assert hull.equilibrium(barge, 3000.0, heel_deg=360.0).converged
