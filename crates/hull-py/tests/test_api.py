"""The Python API's promises: batch equals loop, matrices equal quaternions, float32 accepted,
inputs not mutated, breakdown sums to the total, vectorised water queries."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import hull
from conftest import random_quaternion, rotation_matrix


def test_batch_equals_loop_and_matrices_equal_quaternions(rng: np.random.Generator) -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=2, radius=1.0))
    sea = hull.Sea.jonswap(1.5, 6.0, spreading=5.0, components=12, seed=3)
    n = 50
    positions = rng.uniform(-2, 2, size=(n, 3))
    quats = np.array([random_quaternion(rng) for _ in range(n)])
    velocities = rng.uniform(-3, 3, size=(n, 3))
    solver = hull.Solver(h)
    force, torque = solver.compute_batch(sea, positions, quats, linear_velocities=velocities, time=2.0)
    matrices = np.array([rotation_matrix(q) for q in quats])
    force_m, torque_m = solver.compute_batch(sea, positions, matrices, linear_velocities=velocities, time=2.0)
    for i in range(n):
        f = solver.compute(sea, positions[i], quats[i], linear_velocity=velocities[i], time=2.0)
        np.testing.assert_allclose(force[i], f.force, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(torque[i], f.torque, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(force_m, force, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(torque_m, torque, rtol=1e-9, atol=1e-6)


def test_float32_and_lists_are_accepted_and_inputs_not_mutated() -> None:
    mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    v64 = np.array(mesh.vertices, dtype=np.float64)
    v32 = v64.astype(np.float32)
    t = np.array(mesh.faces, dtype=np.int32)
    before = (v64.copy(), v32.copy(), t.copy())
    a = hull.Hull(v64, t)
    b = hull.Hull(v32, t)
    c = hull.Hull(v64.tolist(), t.tolist())
    assert a.volume == b.volume == c.volume == pytest.approx(1.0)
    position = np.array([0.0, 0.1, 0.0])
    hull.compute(a, hull.FlatWater(), position, np.array([0.0, 0.0, 0.0, 1.0]))
    np.testing.assert_array_equal(v64, before[0])
    np.testing.assert_array_equal(v32, before[1])
    np.testing.assert_array_equal(t, before[2])
    np.testing.assert_array_equal(position, [0.0, 0.1, 0.0])


def test_breakdown_sums_to_the_total_and_arrays_have_their_shapes() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(3.0, 1.0, 1.0)))
    f = hull.compute(h, hull.FlatWater(current=(0.5, 0.0, 0.0)), (0, -0.2, 0), (0, 0, 0, 1), linear_velocity=(3.0, -0.5, 0.2), angular_velocity=(0.1, 0.2, 0.0))
    total = sum(w.force for w in f.breakdown.values())
    np.testing.assert_allclose(total, f.force, rtol=1e-12, atol=1e-9)
    assert set(f.breakdown) == {"hydrostatic", "damping", "viscous", "pressure_drag", "suction", "slamming", "air", "radiation"}
    assert f.submerged_triangles.shape[1:] == (3, 3)
    assert f.submerged_depths.shape == f.submerged_triangles.shape[:2]
    assert f.waterline.shape[1:] == (2, 3)
    assert np.all(f.submerged_depths >= 0.0)
    assert f.waterline_length == pytest.approx(8.0, rel=1e-12)


def test_water_heights_are_vectorised() -> None:
    sea = hull.Sea.pierson_moskowitz(2.0, 8.0, components=16)
    x = np.linspace(0, 50, 11)
    z = np.zeros((11,))
    heights = sea.height(x, z, t=1.0)
    assert heights.shape == (11,)
    assert sea.height(x.reshape(11, 1), z.reshape(11, 1)).shape == (11, 1)
    assert isinstance(sea.height(1.0, 2.0), float)
    assert sea.height(x, 0.0).shape == (11,)
    for i in range(11):
        assert heights[i] == pytest.approx(sea.height(float(x[i]), 0.0, 1.0))
    grid = hull.HeightField(np.arange(12.0).reshape(3, 4), (0.0, 0.0), 2.0)
    assert grid.height(2.0, 4.0) == pytest.approx(6.0)  # node (1, 2): 1 * 4 + 2
    assert hull.FlatWater(1.5).height(np.zeros((2, 2)), np.zeros((2, 2))).tolist() == [[1.5, 1.5], [1.5, 1.5]]


def test_hull_properties() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 4.0)))
    assert h.volume == pytest.approx(8.0)
    assert h.area == pytest.approx(2 * (2 + 8 + 4))
    np.testing.assert_allclose(h.bounds, [[-1, -0.5, -2], [1, 0.5, 2]])
    np.testing.assert_allclose(h.centroid, [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(h.center_mass, [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(np.diag(h.inertia(12.0)), [12 * (1 + 16) / 12, 12 * (4 + 16) / 12, 12 * (4 + 1) / 12])
    assert h.is_closed and h.is_outward
    h.check()


def test_center_mass_and_centroid_mean_what_trimesh_means() -> None:
    # A cone: its volume's centre (a quarter up) and its surface's area-weighted centroid
    # differ, and each matches trimesh's property of the same name.
    mesh = trimesh.creation.cone(radius=1.0, height=2.0, sections=64)
    h = hull.Hull.from_trimesh(mesh, up="z")
    to_y_up = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    np.testing.assert_allclose(h.center_mass, to_y_up @ mesh.center_mass, atol=1e-12)
    np.testing.assert_allclose(h.centroid, to_y_up @ mesh.centroid, atol=1e-12)
    assert abs(h.center_mass[1] - h.centroid[1]) > 0.03


def test_load_reads_a_mesh_file(tmp_path: object) -> None:
    import pathlib

    path = pathlib.Path(str(tmp_path)) / "box.stl"
    trimesh.creation.box(extents=(1.0, 2.0, 3.0)).export(path)
    h = hull.Hull.load(str(path))
    assert h.volume == pytest.approx(6.0, rel=1e-6)
    with pytest.raises(hull.MeshError):
        hull.Hull.load(str(pathlib.Path(str(tmp_path)) / "missing.stl"))


def test_every_force_kind_reaches_python() -> None:
    # One list of kinds (hull-core's ForceKind): the breakdown, Params' keywords (at run time
    # and in the stubs) and `enabled` follow it, so a kind added there cannot go missing here.
    import pathlib

    kinds = hull.FORCE_KINDS
    assert kinds[0] == "hydrostatic" and len(set(kinds)) == len(kinds)
    terms = kinds[1:]
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 1.0)))
    f = hull.compute(box, hull.FlatWater(0.0), (0.0, 0.1, 0.0), (0.0, 0.0, 0.0, 1.0), linear_velocity=(1.0, 0.0, 0.0))
    assert tuple(f.breakdown) == kinds
    every = hull.Params(**{t: True for t in terms})
    assert every.enabled == list(terms)
    assert set(every.coefficients) == set(terms)
    assert hull.Params(**{t: False for t in terms}).enabled == []
    with pytest.raises(hull.ArgumentError, match="expected one of"):
        hull.Params(buoyancy=True)
    # The stubs name every term as a keyword of Params, and nothing else.
    stub = pathlib.Path(hull.__file__).with_name("_hull.pyi").read_text()
    block = stub[stub.index("class Params:") :]
    block = block[: block.index(") -> \"Params\": ...")]
    keywords = [line.split(":")[0].strip() for line in block.splitlines() if line.strip().endswith("= ...,")]
    assert keywords == list(terms), keywords


def test_params_coefficients_by_name() -> None:
    p = hull.Params(viscous={"form_factor": 0.2}, damping={"linear": 50.0})
    assert p.coefficients["viscous"]["form_factor"] == 0.2
    assert p.coefficients["damping"]["linear"] == 50.0
    assert p.coefficients["damping"]["angular"] == 0.0
    assert "suction" in p.enabled
    with pytest.raises(hull.ArgumentError, match="kinematic_viscosity"):
        hull.Params(viscous={"viscosity": 1e-6})
