"""A small user script; `mypy --strict` must accept it against the stubs."""

from __future__ import annotations

import numpy as np

import hull


def main() -> float:
    box = hull.Hull([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], [[0, 2, 1], [0, 3, 2]])
    water = hull.Sea.jonswap(hs=2.0, tp=7.0, spreading=8.0, components=16, seed=1)
    forces: hull.Forces = hull.compute(box, water, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), time=1.0)
    solver = hull.Solver(box)
    f, t = solver.compute_batch(water, np.zeros((4, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (4, 1)))
    batch: hull.Batch = solver.compute_batch(water, np.zeros((2, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (2, 1)), threads=2)
    curve: hull.GZCurve = hull.gz_curve(box, 200.0, None, heel_deg=[0.0, 10.0])
    upright = hull.Hull(np.asarray(box.vertices), np.asarray(box.triangles), up="z", fix_normals=True)
    particulars: hull.Hydrostatics = hull.hydrostatics(upright, 0.3, center_of_gravity=(0.5, 0.4, -0.5))
    stiffness = particulars.stiffness
    heel = hull.equilibrium(upright, 200.0, heel_deg=5.0).heel_deg
    world = hull.World(water=hull.FlatWater(), seabed=-5.0)
    body = world.add_body(box, 300.0, position=(0.0, 0.5, 0.0))
    result: hull.RunResult = world.run(0.1)
    try:
        hull.Hull([[0.0, 0.0]], [[0, 1, 2]])
    except hull.HullError as e:
        print(e)
    extra = float(batch.force.sum()) + (float(stiffness[3, 3]) if stiffness is not None else 0.0) + heel
    return float(forces.force[1] + f.sum() + t.sum() + curve.gz.sum() + result.time[-1] + body.position[1]) + extra


if __name__ == "__main__":
    print(main())
