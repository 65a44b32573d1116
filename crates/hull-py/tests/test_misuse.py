"""Issue 18's misuse traps, one test each: Z-up meshes, scipy rotations, inside-out and open
meshes, missing files."""

from __future__ import annotations

import math
import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

import hull

RHO = 1025.0


def _z_up_boat() -> trimesh.Trimesh:
    """A 6 m × 1.2 m × 0.8 m box boat as a CAD file has it: x forward, y to port, z up."""
    return trimesh.creation.box(extents=(6.0, 1.2, 0.8))


def test_a_z_up_mesh_read_with_up_z_floats_upright() -> None:
    mesh = _z_up_boat()
    h = hull.Hull.from_trimesh(mesh, up="z")
    # Length along x, beam along z, height along y, as hull's own axes have them.
    np.testing.assert_allclose(h.bounds[1] - h.bounds[0], [6.0, 0.8, 1.2], atol=1e-12)
    mass = 0.4 * RHO * h.volume
    eq = hull.equilibrium(h, mass)
    assert eq.converged
    assert abs(eq.heel_deg) < 1e-6 and abs(eq.trim_deg) < 1e-6
    assert eq.draft == pytest.approx(0.4 * 0.8, rel=1e-9)
    gz = hull.gz_curve(h, mass, None, [0.0, 10.0])
    assert abs(gz.gz[0]) < 1e-9 and gz.gz[1] > 0.0
    # The same from the arrays and from a file, and the turn is proper (volume kept positive).
    arrays = hull.Hull(mesh.vertices, mesh.faces, up="z")
    np.testing.assert_array_equal(arrays.vertices, h.vertices)
    assert h.volume == pytest.approx(6.0 * 1.2 * 0.8, rel=1e-12) and h.is_outward


def test_a_z_up_mesh_read_as_y_up_lies_on_its_side_and_says_so() -> None:
    # Read as Y-up, the boat's 1.2 m beam is its height and its 0.8 m height its beam: tall
    # and narrow, it rolls onto its side (its true upright) from a start of 60 degrees.
    h = hull.Hull.from_trimesh(_z_up_boat())  # no up given: taken as Y-up
    with pytest.warns(hull.HullWarning, match='heel of 90.0 degrees.*up="z"'):
        eq = hull.equilibrium(h, 0.4 * RHO * h.volume, heel_deg=60.0)
    assert abs(abs(eq.heel_deg) - 90.0) < 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hull.equilibrium(hull.Hull.from_trimesh(_z_up_boat(), up="z"), 0.4 * RHO * h.volume, heel_deg=20.0)


def test_a_tall_hull_warns_unless_up_is_given(tmp_path: Path) -> None:
    spar = trimesh.creation.cylinder(radius=0.5, height=6.0)  # along z: Z-up, taller than wide
    spar.apply_transform(trimesh.transformations.rotation_matrix(-math.pi / 2, [1.0, 0.0, 0.0]))  # now along y
    with pytest.warns(hull.HullWarning, match=r'taller \(6\.000 m in y\).*up="z"'):
        hull.Hull.from_trimesh(spar)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hull.Hull.from_trimesh(spar, up="y")  # said so: no warning
        hull.Hull.from_trimesh(_z_up_boat(), up="z")
    path = tmp_path / "spar.stl"
    spar.export(path)
    with pytest.warns(hull.HullWarning, match="taller"):
        hull.Hull.load(path)


@pytest.mark.parametrize("up", ["x", "up", ""])
def test_a_bad_up_axis_is_named(up: str) -> None:
    with pytest.raises(hull.ArgumentError, match=r'up: expected "y".*or "z"'):
        hull.Hull.from_trimesh(_z_up_boat(), up=up)  # type: ignore[arg-type]


def test_scipy_rotations_are_accepted_wherever_a_rotation_is() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 3.0)))
    water = hull.FlatWater()
    r = Rotation.from_euler("xyz", [0.3, -0.2, 0.5])
    position = (0.1, -0.2, 0.3)
    want = hull.compute(h, water, position, r.as_quat())
    got = hull.compute(h, water, position, r)
    np.testing.assert_allclose(got.force, want.force, rtol=1e-12)
    np.testing.assert_allclose(got.torque, want.torque, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(hull.Solver(h).compute(water, position, r).force, want.force, rtol=1e-12)
    many = Rotation.from_euler("xyz", np.random.default_rng(3).uniform(-1, 1, size=(5, 3)))
    positions = np.zeros((5, 3))
    batch = hull.Solver(h).compute_batch(water, positions, many)
    by_quaternion = hull.Solver(h).compute_batch(water, positions, many.as_quat())
    np.testing.assert_allclose(batch.force, by_quaternion.force, rtol=1e-12, atol=1e-9)
    world = hull.World()
    body = world.add_body(h, 1000.0, rotation=r)
    np.testing.assert_allclose(np.abs(np.dot(body.rotation, r.as_quat())), 1.0, atol=1e-6)
    body.rotation = Rotation.identity()
    np.testing.assert_allclose(body.rotation, [0.0, 0.0, 0.0, 1.0], atol=1e-7)
    with pytest.raises(hull.ArgumentError, match=r"one rotation, got a scipy Rotation of 5"):
        hull.compute(h, water, position, many)


def test_a_quaternion_that_is_not_unit_names_the_order() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box())
    with pytest.raises(hull.ArgumentError, match=r"\(x, y, z, w\), scalar last"):
        hull.compute(h, hull.FlatWater(), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 1.0))


def test_an_inside_out_hull_is_refused_and_fix_normals_flips_it(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(2.0, 1.0, 3.0))
    inverted = box.copy()
    inverted.invert()
    with pytest.raises(hull.MeshError, match="inside out.*fix_normals=True"):
        hull.Hull(inverted.vertices, inverted.faces)
    with pytest.raises(hull.MeshError, match="inside out"):
        hull.Hull.from_trimesh(inverted)
    fixed = hull.Hull(inverted.vertices, inverted.faces, fix_normals=True)
    assert fixed.is_outward and fixed.volume == pytest.approx(6.0, rel=1e-12)
    right = hull.Hull.from_trimesh(box)
    f, g = (hull.compute(x, hull.FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)) for x in (fixed, right))
    np.testing.assert_allclose(f.force, g.force, rtol=1e-12)
    assert f.force[1] > 0.0  # up: it floats
    path = tmp_path / "inverted.stl"
    inverted.export(path)
    assert hull.Hull.load(path, fix_normals=True).is_outward
    # A mesh with one triangle wound the wrong way: trimesh mends it.
    faces = box.faces.copy()
    faces[0] = faces[0][::-1]
    with pytest.warns(hull.HullWarning, match="not consistently wound.*fix_normals=True"):
        hull.Hull(box.vertices, faces)
    mended = hull.Hull.from_trimesh(trimesh.Trimesh(box.vertices, faces, process=False), fix_normals=True)
    assert mended.is_closed and mended.is_outward


def test_an_open_hull_is_kept_and_warns_once() -> None:
    box = trimesh.creation.box(extents=(2.0, 1.0, 3.0))
    top = box.faces[np.argmax(box.triangles_center[:, 1] > 0.49)]  # one deck triangle
    open_faces = np.array([f for f in box.faces if not np.array_equal(f, top)])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        h = hull.Hull(box.vertices, open_faces)
        hull.compute(h, hull.FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    messages = [str(w.message) for w in caught if issubclass(w.category, hull.HullWarning)]
    assert len(messages) == 1, messages  # once, at construction
    assert "open" in messages[0] and "edge" in messages[0]
    assert not h.is_closed
    with pytest.raises(hull.MeshError, match="not closed"):
        h.check()


def test_a_missing_file_is_a_file_not_found_hull_error(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere" / "boat.stl"
    with pytest.raises(FileNotFoundError) as e:
        hull.Hull.load(missing)
    assert isinstance(e.value, hull.HullError) and isinstance(e.value, hull.MeshError)
    assert isinstance(e.value, hull.MeshFileNotFoundError)
    assert e.value.filename == str(missing) and e.value.errno == 2
    assert "no such file" in str(e.value) and str(missing) in str(e.value)
    with pytest.raises(hull.ArgumentError, match="path"):
        hull.Hull.load(3)  # type: ignore[arg-type]
    # Picklable as errors go through multiprocessing.
    again = pickle.loads(pickle.dumps(e.value))
    assert type(again) is type(e.value)
