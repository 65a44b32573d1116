"""Equilibrium, hydrostatic particulars and GZ curves against naval-architecture formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

import hull

RHO = 1025.0


@pytest.mark.parametrize("s", [0.1, 0.3, 0.5, 0.8])
def test_box_equilibrium_is_archimedes(s: float) -> None:
    # A flat 4 x 1 x 3 barge (stable face-up at any density): draft = s * height.
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 3.0)))
    mass = s * RHO * h.volume
    eq = hull.equilibrium(h, mass, None)
    assert eq.draft == pytest.approx(s * 1.0, rel=1e-9)
    assert abs(eq.heel_deg) < 1e-6 and abs(eq.trim_deg) < 1e-6
    assert np.max(np.abs(eq.force)) < 1e-6 * mass * 9.81


def test_sphere_equilibrium_displaces_its_mass() -> None:
    mesh = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    h = hull.Hull.from_trimesh(mesh)
    mass = 0.3 * RHO * h.volume
    eq = hull.equilibrium(h, mass, None)
    f = hull.compute(h, hull.FlatWater(), eq.position, eq.rotation)
    assert f.displaced_volume == pytest.approx(mass / RHO, rel=1e-9)
    # Against the analytic cap volume of the true sphere, to the faceting of the mesh.
    d = eq.draft
    cap = math.pi * d * d * (3 * 1.0 - d) / 3
    assert cap == pytest.approx(mass / RHO, rel=5e-3)


def test_box_barge_hydrostatics() -> None:
    length, beam, depth = 6.0, 2.0, 1.0
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(length, depth, beam)))
    for d in [0.2, 0.5, 0.8]:
        hs = hull.hydrostatics(h, d)
        assert hs.displaced_volume == pytest.approx(length * beam * d, rel=1e-12)
        assert hs.kb == pytest.approx(d / 2, rel=1e-12)
        assert hs.waterplane_area == pytest.approx(length * beam, rel=1e-12)
        np.testing.assert_allclose(hs.waterplane_centroid, [0.0, 0.0], atol=1e-12)
        assert hs.bm_transverse == pytest.approx(beam**2 / (12 * d), rel=1e-12)
        assert hs.bm_longitudinal == pytest.approx(length**2 / (12 * d), rel=1e-12)


def test_box_barge_gz_matches_the_wall_sided_formula() -> None:
    # GZ = sin(phi) (GM + BM tan^2(phi) / 2) until the deck edge immerses or the bilge emerges:
    # here tan(phi) < min(d, H - d) / (B/2) = 0.4, phi < 21.8 degrees.
    length, beam, depth, d = 6.0, 2.0, 1.0, 0.4
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(length, depth, beam)))
    mass = RHO * length * beam * d
    kg = 0.45  # centre of mass above the keel
    com = np.array([0.0, -0.5 + kg, 0.0])
    kb, bm = d / 2, beam**2 / (12 * d)
    gm = kb + bm - kg
    angles = np.array([0.0, 2.0, 5.0, 10.0, 15.0, 20.0])
    curve = hull.gz_curve(h, mass, com, angles)
    phi = np.radians(angles)
    expected = np.sin(phi) * (gm + 0.5 * bm * np.tan(phi) ** 2)
    np.testing.assert_allclose(curve.gz, expected, rtol=1e-6, atol=1e-9)
    # Beyond the bilge emergence the formula no longer holds, and a deep heel is still computed.
    far = hull.gz_curve(h, mass, com, [45.0, 90.0])
    assert np.all(np.isfinite(far.gz))


def test_unstable_cube_has_negative_gm() -> None:
    # A cube of half the water's density: GM = s a/2 + a/(12 s) - a/2 < 0, face-up unstable.
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(1.0, 1.0, 1.0)))
    curve = hull.gz_curve(h, 0.5 * RHO, None, [2.0])
    assert curve.gz[0] < 0.0


def test_analysis_weighs_with_the_waters_gravity() -> None:
    # The draft and the righting lever do not depend on g (buoyancy and weight both scale
    # with it), but only if the helpers weigh the body with the water's own g.
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 2.0)))
    mass = 1000.0 * 4.0 * 2.0 * 0.3
    for g in (9.81, 3.71, 24.8):
        water = hull.FlatWater(0.0, density=1000.0, gravity=g)
        assert water.gravity == g
        eq = hull.equilibrium(box, mass, (0.0, -0.1, 0.0), water)
        assert eq.draft == pytest.approx(0.3, rel=1e-6), g
        curve = hull.gz_curve(box, mass, (0.0, -0.1, 0.0), [0.0, 20.0], water=water)
        reference = hull.gz_curve(box, mass, (0.0, -0.1, 0.0), [0.0, 20.0], water=hull.FlatWater(0.0, density=1000.0))
        np.testing.assert_allclose(curve.gz, reference.gz, rtol=1e-6, atol=1e-9)
    with pytest.raises(hull.WaterError, match="gravity"):
        hull.FlatWater(0.0, gravity=0.0)


class _CountingSolver:
    """hull.Solver, counting the poses computed through it."""

    poses = 0

    def __init__(self, h: hull.Hull) -> None:
        self._solver = hull._hull.Solver(h)

    def compute(self, *args: object, **kwargs: object) -> hull.Forces:
        _CountingSolver.poses += 1
        return self._solver.compute(*args, **kwargs)  # type: ignore[arg-type]


@pytest.fixture
def counting(monkeypatch: pytest.MonkeyPatch) -> type[_CountingSolver]:
    monkeypatch.setattr(hull, "Solver", _CountingSolver)
    _CountingSolver.poses = 0
    return _CountingSolver


def _wigley() -> hull.Hull:
    return hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 60, 26)


EQUILIBRIA = {
    "barge": (lambda: hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 3.0))), 0.3, None, 0.0, 0.0),
    "barge heeled and trimmed, off centre": (
        lambda: hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 3.0))), 0.5, (0.3, -0.2, 0.2), 20.0, 5.0,
    ),
    "wigley from 30 degrees": (_wigley, 0.5, (0.0, -0.1, 0.0), 30.0, 0.0),
    "sphere, off-centre mass": (lambda: hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=4)), 0.3, (0.2, 0.0, 0.1), 0.0, 0.0),
}


@pytest.mark.parametrize("case", list(EQUILIBRIA))
def test_equilibrium_costs_at_most_fifty_poses(case: str, counting: type[_CountingSolver]) -> None:
    make, fraction, com, heel, trim = EQUILIBRIA[case]
    h = make()
    mass = fraction * RHO * h.volume
    eq = hull.equilibrium(h, mass, com, heel_deg=heel, trim_deg=trim)
    assert eq.converged
    assert counting.poses == eq.poses
    assert eq.poses <= 50, f"{case}: {eq.poses} poses"
    weight = mass * 9.81
    size = float(np.linalg.norm(h.bounds[1] - h.bounds[0]))
    assert np.max(np.abs(eq.force)) < 1e-9 * weight
    assert np.max(np.abs(eq.torque[[0, 2]])) < 1e-9 * weight * size
    # At rest the hull displaces its mass, to the solver's own volume.
    f = hull.compute(h, hull.FlatWater(), eq.position, eq.rotation, center_of_mass=com)
    assert f.displaced_volume == pytest.approx(mass / RHO, rel=1e-9)


def test_equilibrium_says_when_it_did_not_converge() -> None:
    h = _wigley()
    mass = 0.5 * RHO * h.volume
    eq = hull.equilibrium(h, mass, (0.0, -0.1, 0.0), heel_deg=30.0, max_iterations=1)
    assert not eq.converged
    assert abs(eq.heel_deg) > 1.0  # one damped step from 30 degrees is not yet upright
    assert hull.equilibrium(h, mass, (0.0, -0.1, 0.0), heel_deg=30.0).converged


def _bisected_gz(h: hull.Hull, mass: float, com: np.ndarray, angle: float) -> float:
    """GZ by 100 bisection steps on the height: an oracle for the Newton solve."""
    q = np.array([math.sin(math.radians(angle) / 2), 0.0, 0.0, math.cos(math.radians(angle) / 2)])
    u, w = q[:3], q[3]
    g = com + 2.0 * np.cross(u, np.cross(u, com) + w * com)
    weight = mass * 9.81
    lo, hi = -20.0, 20.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        f = hull.compute(h, hull.FlatWater(), np.array([0.0, mid, 0.0]) - g, q, center_of_mass=com)
        lo, hi = (mid, hi) if f.force[1] > weight else (lo, mid)
    f = hull.compute(h, hull.FlatWater(), np.array([0.0, 0.5 * (lo + hi), 0.0]) - g, q, center_of_mass=com)
    return -float(f.torque[0]) / weight


def test_gz_curve_costs_at_most_twenty_poses_per_angle(counting: type[_CountingSolver]) -> None:
    h = _wigley()
    mass, com = 0.5 * RHO * h.volume, np.array([0.0, 0.0, 0.0])
    angles = np.arange(0.0, 91.0, 5.0)
    curve = hull.gz_curve(h, mass, com, angles)
    assert counting.poses <= 20 * len(angles), f"{counting.poses / len(angles):.1f} poses per angle"
    for k in (1, 7, 18):
        assert curve.gz[k] == pytest.approx(_bisected_gz(h, mass, com, angles[k]), abs=1e-9)


def test_the_waterplane_stiffness_is_the_derivative_of_the_forces() -> None:
    # hull._stiffness against central differences of the solver, heeled and trimmed with the
    # centre of mass off the centre line: the analytic Jacobian the solves rely on.
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 3.0)))
    com = np.array([0.3, -0.2, 0.2])
    water = hull.FlatWater()
    x = np.array([0.05, math.radians(12.0), math.radians(-7.0)])

    def wrench(x: np.ndarray) -> tuple[np.ndarray, hull.Forces]:
        f = hull.compute(h, water, *hull._pose(x[0], x[1], x[2], com), center_of_mass=com)
        return np.array([f.force[1], f.torque[0], f.torque[2]]), f

    _, f = wrench(x)
    analytic = hull._stiffness(f, x[0], x[1], RHO * 9.81)
    numeric = np.empty((3, 3))
    for k, step in enumerate([1e-6, 1e-6, 1e-6]):
        dx = np.zeros(3)
        dx[k] = step
        numeric[:, k] = (wrench(x + dx)[0] - wrench(x - dx)[0]) / (2 * step)
    np.testing.assert_allclose(analytic, numeric, rtol=1e-5, atol=1e-5 * np.max(np.abs(numeric)))


def _capytaine_stiffness(h: hull.Hull, draft: float, cog: np.ndarray, rho: float) -> np.ndarray:
    """capytaine's rigid-body hydrostatic stiffness of `h` upright at `draft`, rotations about
    the centre of gravity `cog` (body frame), mass the displaced mass."""
    import capytaine as cpt

    keel = float(h.bounds[0][1])
    shift = np.array([0.0, -draft - keel, 0.0])  # body frame to a world with the surface at 0
    to_c = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    mesh = cpt.Mesh(vertices=(h.vertices + shift) @ to_c.T, faces=h.triangles)
    g_c = to_c @ (cog + shift)
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=g_c), center_of_mass=g_c).immersed_part()
    return np.asarray(body.compute_hydrostatic_stiffness(rho=rho, g=9.81).values)


def _fine_box(levels: int = 5) -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=(4.0, 1.0, 2.0))
    for _ in range(levels):
        box = box.subdivide()
    return box


def test_hydrostatic_stiffness_and_gm_agree_with_capytaine() -> None:
    # A Wigley hull and a box barge with its centre of gravity off every axis (every coupling
    # nonzero), both finely panelled: capytaine's waterplane integrals are one-point
    # quadratures on the panels.
    cases = [
        (hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 120, 30), 0.5, np.array([0.0, -0.1, 0.0])),
        (hull.Hull.from_trimesh(_fine_box()), 0.4, np.array([0.3, 0.05, -0.2])),
    ]
    for h, draft, cog in cases:
        hs = hull.hydrostatics(h, draft, center_of_gravity=cog)
        assert hs.stiffness is not None and hs.stiffness.shape == (6, 6)
        reference = _capytaine_stiffness(h, draft, cog, RHO)
        scale = np.abs(reference).max()
        np.testing.assert_allclose(hs.stiffness, reference, rtol=2e-3, atol=2e-4 * scale)
        # GM from the particulars: KB + BM - KG, and the roll stiffness over rho g V for a
        # waterplane symmetric about the centre of gravity's z.
        kg = cog[1] - h.bounds[0][1]
        assert hs.gm_transverse == pytest.approx(hs.kb + hs.bm_transverse - kg, rel=1e-12)
        assert hs.gm_longitudinal == pytest.approx(hs.kb + hs.bm_longitudinal - kg, rel=1e-12)
    # capytaine converges to ours as its panels shrink: the gap falls as h^2 (its one-point
    # quadrature), while ours, exact on any panelling, stays put.
    cog = np.array([0.3, 0.05, -0.2])
    gaps = []
    for levels in [3, 4, 5]:
        h = hull.Hull.from_trimesh(_fine_box(levels))
        k = hull.hydrostatics(h, 0.4, center_of_gravity=cog).stiffness
        reference = _capytaine_stiffness(h, 0.4, cog, RHO)
        gaps.append(float(np.abs(k - reference).max() / np.abs(reference).max()))
    assert gaps[0] > 3.0 * gaps[1] > 9.0 * gaps[2], gaps
    # Box barge, analytic: K33 = rho g L B, K44 = rho g V GM_t with GM_t = d/2 + B^2/(12 d) - KG.
    L, B, d, kg = 4.0, 2.0, 0.4, 0.55
    barge = hull.Hull.from_trimesh(trimesh.creation.box(extents=(L, 1.0, B)))
    hs = hull.hydrostatics(barge, d, center_of_gravity=(0.0, kg - 0.5, 0.0))
    gm = d / 2 + B * B / (12 * d) - kg
    assert hs.gm_transverse == pytest.approx(gm, rel=1e-12)
    assert hs.stiffness[2, 2] == pytest.approx(RHO * 9.81 * L * B, rel=1e-12)
    assert hs.stiffness[3, 3] == pytest.approx(RHO * 9.81 * L * B * d * gm, rel=1e-12)
    assert hs.stiffness[4, 4] == pytest.approx(RHO * 9.81 * L * B * d * (d / 2 + L * L / (12 * d) - kg), rel=1e-12)


def test_hydrostatics_is_vectorised_over_drafts() -> None:
    barge = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 2.0)))
    drafts = np.array([0.2, 0.4, 0.7])
    table = hull.hydrostatics(barge, drafts, center_of_gravity=(0.0, 0.0, 0.0))
    assert np.shape(table.displaced_volume) == (3,) and table.center_of_buoyancy.shape == (3, 3)
    assert table.stiffness is not None and table.stiffness.shape == (3, 6, 6)
    for i, d in enumerate(drafts):
        one = hull.hydrostatics(barge, float(d), center_of_gravity=(0.0, 0.0, 0.0))
        for field in one.__dataclass_fields__:
            np.testing.assert_array_equal(np.asarray(getattr(table, field))[i], getattr(one, field), err_msg=field)
    np.testing.assert_allclose(table.displaced_volume, 4.0 * 2.0 * drafts, rtol=1e-12)
    assert hull.hydrostatics(barge, 0.4).stiffness is None and hull.hydrostatics(barge, 0.4).gm_transverse is None
    with pytest.raises(hull.ArgumentError, match="draft"):
        hull.hydrostatics(barge, np.zeros((2, 2)) + 0.3)
    with pytest.raises(hull.ArgumentError, match="draft"):
        hull.hydrostatics(barge, [0.3, -0.1])


def test_equilibrium_says_whether_it_is_stable() -> None:
    # A wide barge floats stably upright; a tall, narrow box (1.2 m high, 0.8 m wide, 40 %
    # of the water's density) has an unstable upright equilibrium, which a start of 20
    # degrees finds, and a stable one on its side, which a start of 60 degrees finds.
    wide = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 3.0)))
    assert hull.equilibrium(wide, 0.3 * RHO * wide.volume).stable is True
    tall = hull.Hull.from_trimesh(trimesh.creation.box(extents=(6.0, 1.2, 0.8)), up="y")
    mass = 0.4 * RHO * tall.volume
    upright = hull.equilibrium(tall, mass, heel_deg=20.0)
    assert upright.converged and abs(upright.heel_deg) < 1e-6 and upright.stable is False
    with pytest.warns(hull.HullWarning):
        side = hull.equilibrium(tall, mass, heel_deg=60.0)
    assert abs(abs(side.heel_deg) - 90.0) < 1e-6 and side.stable is True
    # GM of the upright box, from the particulars: negative, as the answer says.
    hs = hull.hydrostatics(tall, 0.4 * 1.2, center_of_gravity=tall.center_mass)
    assert hs.gm_transverse is not None and hs.gm_transverse < 0.0
    assert hull.equilibrium(tall, mass, heel_deg=20.0, max_iterations=1).stable in (None, False)
