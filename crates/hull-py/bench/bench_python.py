"""Python call overhead and throughput of hull, against trimesh for the same hull and pose.

    python crates/hull-py/bench/bench_python.py

Prints µs per call and ns per triangle: `hull.compute` on a 12-triangle cube and a
~20k-triangle sphere, `Solver.compute` (buffers kept), `Solver.compute_batch` over 10 000
poses, and trimesh's plane slice + cap + mass properties for the same hull and pose; issue
17's sea in the batch; and the analysis on the Wigley hull (equilibrium, a GZ curve), with
how many poses each computed and its time in batched hydrostatic poses.
"""

from __future__ import annotations

import time

import numpy as np
import trimesh

import hull


def per_call(fn, repeat: int) -> float:
    fn()
    start = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - start) / repeat


def main() -> None:
    water = hull.FlatWater()
    q = np.array([0.2, 0.1, 0.05, 1.0])
    q /= np.linalg.norm(q)
    position = np.array([0.0, 0.1, 0.0])
    hs = hull.Params.hydrostatics_only()
    rows = []
    for name, mesh in [("cube", trimesh.creation.box(extents=(1, 1, 1))), ("sphere", trimesh.creation.icosphere(subdivisions=5))]:
        h = hull.Hull.from_trimesh(mesh)
        n = len(mesh.faces)
        solver = hull.Solver(h)
        t_compute = per_call(lambda: hull.compute(h, water, position, q, params=hs), 2000 if n < 100 else 50)
        t_solver = per_call(lambda: solver.compute(water, position, q, params=hs), 2000 if n < 100 else 50)
        rows.append((f"hull.compute, {name}", n, t_compute))
        rows.append((f"Solver.compute, {name}", n, t_solver))
        transform = trimesh.transformations.quaternion_matrix([q[3], q[0], q[1], q[2]])
        transform[:3, 3] = position
        posed = mesh.copy()
        posed.apply_transform(transform)

        def trimesh_buoyancy() -> float:
            below = posed.slice_plane([0.0, 0.0, 0.0], [0.0, -1.0, 0.0], cap=True)
            return float(below.volume) + float(below.center_mass[0])

        rows.append((f"trimesh slice + cap + mass, {name}", n, per_call(trimesh_buoyancy, 200 if n < 100 else 5)))
        if name == "sphere":
            poses = 10_000
            rng = np.random.default_rng(1)
            positions = rng.uniform(-0.3, 0.3, size=(poses, 3))
            quats = rng.normal(size=(poses, 4))
            quats /= np.linalg.norm(quats, axis=1, keepdims=True)
            t_batch = per_call(lambda: solver.compute_batch(water, positions, quats, params=hs, threads=1), 1)
            rows.append((f"Solver.compute_batch, {name}, per pose", n, t_batch / poses))
    rows.extend(single_poses())
    rows.extend(sea_batch())
    rows.extend(analysis())
    print(f"{'call':<45} {'triangles':>9} {'µs per call':>12} {'ns per triangle':>16}")
    for label, n, t in rows:
        print(f"{label:<45} {n:>9} {t * 1e6:>12.2f} {t * 1e9 / n:>16.2f}")


def single_poses() -> list[tuple[str, int, float]]:
    """Issue 18's single-pose target: `Solver.compute` and `hull.compute` against a pose of
    `compute_batch` on one thread (at most 1.5×), on the Wigley hull heeled 10° at the same
    pose, hydrostatics only; reading the pieces afterwards; and the batch on every core."""
    h = hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 60, 26)
    n = len(h.triangles)
    water, hs = hull.FlatWater(), hull.Params.hydrostatics_only()
    heel = np.radians(10.0)
    position, q = np.array([0.0, -0.1, 0.0]), np.array([np.sin(heel / 2), 0.0, 0.0, np.cos(heel / 2)])
    poses = 400
    positions, quats = np.tile(position, (poses, 1)), np.tile(q, (poses, 1))
    solver = hull.Solver(h)

    def best(fn, repeat: int) -> float:
        return min(per_call(fn, repeat) for _ in range(5))

    batched = best(lambda: solver.compute_batch(water, positions, quats, params=hs, threads=1), 1) / poses
    single = best(lambda: solver.compute(water, position, q, params=hs), 200)
    free = best(lambda: hull.compute(h, water, position, q, params=hs), 200)
    read = best(lambda: solver.compute(water, position, q, params=hs).submerged_triangles, 50)
    buoyancy = best(lambda: solver.compute(water, position, q, params=hs).center_of_buoyancy, 50)
    cores = best(lambda: solver.compute_batch(water, positions, quats, params=hs), 1) / poses
    return [
        ("compute_batch, Wigley 10°, one thread, per pose", n, batched),
        (f"Solver.compute, Wigley 10°: {single / batched:.2f}x batched", n, single),
        (f"hull.compute, Wigley 10°: {free / batched:.2f}x batched", n, free),
        (f"Solver.compute + submerged_triangles: {read / batched:.1f}x", n, read),
        (f"Solver.compute + center_of_buoyancy: {buoyancy / batched:.1f}x", n, buoyancy),
        (f"compute_batch, every core, per pose: {batched / cores:.2f}x faster", n, cores),
    ]


def sea_batch() -> list[tuple[str, int, float]]:
    """Issue 17's workload in the Python batch: the 9 478-triangle Wigley hull heeled 30°,
    every force on, moving, in flat water and in the 32-component JONSWAP sea (Hs 2 m, Tp 7 s,
    spreading 8) with linear pressure: the waves sampled on the step's grid by default, and
    summed at every vertex (``sampling="direct"``)."""
    h = hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 60, 26)
    n = len(h.triangles)
    solver = hull.Solver(h)
    poses = 200
    rng = np.random.default_rng(2)
    positions = np.column_stack([1.0 + rng.uniform(-0.5, 0.5, poses), rng.uniform(-0.05, 0.05, poses), np.full(poses, -2.0)])
    heel = np.radians(30.0) + rng.uniform(-0.05, 0.05, poses)
    quats = np.column_stack([np.sin(heel / 2), np.zeros(poses), np.zeros(poses), np.cos(heel / 2)])
    velocities = np.tile([5.0, -0.5, 0.3], (poses, 1))
    spins = np.tile([0.1, 0.2, 0.0], (poses, 1))
    every = hull.Params(damping=True)
    rows = []
    for label, water in [
        ("flat", hull.FlatWater()),
        ("JONSWAP 32", hull.Sea.jonswap(2.0, 7.0, 3.3, spreading=8.0, components=32)),
        ("JONSWAP 32, surface pressure", hull.Sea.jonswap(2.0, 7.0, 3.3, spreading=8.0, components=32, pressure="surface")),
        ("JONSWAP 32, summed at every vertex", hull.Sea.jonswap(2.0, 7.0, 3.3, spreading=8.0, components=32, sampling="direct")),
    ]:
        def batch() -> object:
            return solver.compute_batch(
                water, positions, quats, linear_velocities=velocities, angular_velocities=spins, time=3.0, params=every, threads=1
            )

        rows.append((f"compute_batch, Wigley, every force, {label}", n, min(per_call(batch, 1) for _ in range(3)) / poses))
    return rows


def analysis() -> list[tuple[str, int, float]]:
    """Issue 18's analysis targets on the 9 478-triangle Wigley hull: `equilibrium` from
    upright and from 30° of heel (at most 50 poses), and a 19-angle GZ curve, 0–90° (at
    most 20 poses per angle); each also as a multiple of one batched hydrostatic pose."""
    h = hull.Hull.wigley(10.0, 1.2, 0.6, 0.6, 60, 26)
    n = len(h.triangles)
    mass, com = 0.5 * 1025.0 * h.volume, (0.0, -0.1, 0.0)
    solver, hs = hull.Solver(h), hull.Params.hydrostatics_only()
    poses = 200
    positions = np.tile([0.0, -0.1, 0.0], (poses, 1))
    quats = np.tile([0.0, 0.0, 0.0, 1.0], (poses, 1))
    batched = min(per_call(lambda: solver.compute_batch(hull.FlatWater(), positions, quats, params=hs, threads=1), 1) for _ in range(3)) / poses
    rows = [("compute_batch, Wigley, hydrostatics, per pose", n, batched)]
    for label, heel in [("upright", 0.0), ("from 30°", 30.0)]:
        eq = hull.equilibrium(h, mass, com, heel_deg=heel)
        t = min(per_call(lambda: hull.equilibrium(h, mass, com, heel_deg=heel), 3) for _ in range(3))
        rows.append((f"equilibrium, Wigley, {label}: {eq.poses} poses, {t / batched:.0f} batched", n, t))
    angles = np.arange(0.0, 91.0, 5.0)
    t = min(per_call(lambda: hull.gz_curve(h, mass, com, angles), 1) for _ in range(3))
    rows.append((f"gz_curve, Wigley, 19 angles: {t / batched / 19:.1f} batched per angle", n, t))
    return rows


if __name__ == "__main__":
    main()
