"""Issue 18's fast defaults, held to their promises (their speed is measured in
``bench/bench_python.py``, never asserted here): results read lazily are those of their own
pose however many steps came after; ``hull.compute`` on reused buffers equals a new solver's;
``compute_batch`` gives the same bits on any number of threads, reports the lowest failing
pose, and lets other Python threads run while it computes."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
import trimesh

import hull
from conftest import random_quaternion


def _poses(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    positions = rng.uniform(-0.4, 0.4, size=(n, 3))
    rotations = np.array([random_quaternion(rng) for _ in range(n)])
    velocities = rng.uniform(-2.0, 2.0, size=(n, 3))
    return positions, rotations, velocities


def _pieces(f: hull.Forces) -> tuple[np.ndarray, ...]:
    return (f.submerged_triangles, f.submerged_depths, f.waterline, np.array([f.displaced_volume]), f.center_of_buoyancy)


def test_results_keep_their_own_pieces_after_later_steps(rng: np.random.Generator) -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=3, radius=1.0))
    sea = hull.Sea.jonswap(1.0, 5.0, components=8, seed=2)
    positions, rotations, _ = _poses(rng, 9)
    solver = hull.Solver(h)
    # More results alive at once than the hull keeps spare storage for, read out of order.
    held = [solver.compute(sea, p, q, time=1.0) for p, q in zip(positions, rotations)]
    for i in [4, 0, 8, 2, 7, 1, 3, 6, 5]:
        fresh = hull.Solver(h).compute(sea, positions[i], rotations[i], time=1.0)
        for a, b in zip(_pieces(held[i]), _pieces(fresh)):
            np.testing.assert_array_equal(a, b)
        assert held[i].submerged_triangles.shape[0] > 0
    # Read twice: the same arrays' values, not a second, different reading.
    np.testing.assert_array_equal(held[3].submerged_triangles, held[3].submerged_triangles)
    # Results dropped give their storage back; later results are still right.
    del held
    f = solver.compute(sea, positions[0], rotations[0], time=1.0)
    g = hull.compute(h, sea, positions[0], rotations[0], time=1.0)
    for a, b in zip(_pieces(f), _pieces(g)):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("water_name", ["sea", "height field", "flat"])
def test_deferred_pieces_are_the_kept_pieces(water_name: str, rng: np.random.Generator) -> None:
    # By default a result computes its pieces again when first read, on its own inputs: the
    # same bits as the pieces kept by the step, whatever the solver did in between, with
    # every force on (the deferred step runs hydrostatics alone).
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=3, radius=1.0))
    water = {
        "sea": hull.Sea.jonswap(1.0, 5.0, components=8, seed=2),
        "height field": hull.HeightField(rng.normal(0.0, 0.1, size=(30, 30)), (-7.5, -7.5), 0.5, velocities=rng.normal(0.0, 0.5, size=(30, 30, 3))),
        "flat": hull.FlatWater(0.1),
    }[water_name]
    positions, rotations, velocities = _poses(rng, 4)
    solver = hull.Solver(h)
    params = hull.Params(damping=True)
    deferred = [
        solver.compute(water, p, q, linear_velocity=v, time=1.3, params=params, dt=0.02)
        for p, q, v in zip(positions, rotations, velocities)
    ]
    solver.reset_history()
    kept = [
        solver.compute(water, p, q, linear_velocity=v, time=1.3, params=params, dt=0.02, keep_pieces=True)
        for p, q, v in zip(positions, rotations, velocities)
    ]
    for a, b in zip(deferred, kept):
        np.testing.assert_array_equal(a.force, b.force)
        for x, y in zip(_pieces(a), _pieces(b)):
            np.testing.assert_array_equal(x, y)
        assert a.waterline.shape[0] > 0
    free = hull.compute(h, water, positions[0], rotations[0], time=1.3)
    for x, y in zip(_pieces(free), _pieces(hull.compute(h, water, positions[0], rotations[0], time=1.3, keep_pieces=True))):
        np.testing.assert_array_equal(x, y)


def test_compute_on_reused_buffers_equals_a_new_solver(rng: np.random.Generator) -> None:
    h = hull.Hull.wigley(8.0, 1.0, 0.5, 0.4, 30, 10)
    sea = hull.Sea.jonswap(0.8, 4.0, components=6, seed=5)
    positions, rotations, velocities = _poses(rng, 6)
    for p, q, v in zip(positions, rotations, velocities):
        a = hull.compute(h, sea, p, q, linear_velocity=v, time=0.5)
        b = hull.Solver(h).compute(sea, p, q, linear_velocity=v, time=0.5)
        np.testing.assert_array_equal(a.force, b.force)
        np.testing.assert_array_equal(a.torque, b.torque)
        np.testing.assert_array_equal(a.waterline, b.waterline)


def test_a_solver_with_slamming_history_does_not_leak_it_into_another() -> None:
    # A solver's buffers go back to the hull's spares when it is dropped: the next solver
    # must start without the slamming history of the first.
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=3, radius=1.0))
    water, q, v = hull.FlatWater(), (0.0, 0.0, 0.0, 1.0), (0.0, -4.0, 0.0)
    first = hull.Solver(h)
    for k in range(2):
        leaked = first.compute(water, (0.0, 0.9 - 0.2 * k, 0.0), q, linear_velocity=v, dt=0.05)
    assert leaked.breakdown["slamming"].force[1] > 0.0  # a history that would show
    del first
    for solver in [hull.Solver(h), hull.Solver(h)]:
        clean = solver.compute(water, (0.0, 0.5, 0.0), q, linear_velocity=v, dt=0.05)
        # The first step of a history only records.
        assert clean.breakdown["slamming"].force[1] == 0.0


def test_batch_gives_the_same_bits_on_any_number_of_threads(rng: np.random.Generator) -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=4, radius=1.0))
    sea = hull.Sea.jonswap(1.2, 5.0, components=10, seed=7)
    positions, rotations, velocities = _poses(rng, 240)
    solver = hull.Solver(h)
    one = solver.compute_batch(sea, positions, rotations, linear_velocities=velocities, time=3.0, threads=1)
    for threads in [None, 2, 3, 7, 1000]:
        many = solver.compute_batch(sea, positions, rotations, linear_velocities=velocities, time=3.0, threads=threads)
        np.testing.assert_array_equal(many.force, one.force)
        np.testing.assert_array_equal(many.torque, one.torque)
    # And the same bits as one pose at a time.
    for i in [0, 119, 239]:
        f = solver.compute(sea, positions[i], rotations[i], linear_velocity=velocities[i], time=3.0)
        np.testing.assert_array_equal(one.force[i], f.force)
        np.testing.assert_array_equal(one.torque[i], f.torque)


def test_batch_is_a_named_pair() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 3.0)))
    positions = np.array([[0.0, 0.0, 0.0], [0.0, -0.2, 0.0], [0.0, 0.2, 0.0]])
    batch = hull.Solver(h).compute_batch(hull.FlatWater(), positions, np.tile([0.0, 0.0, 0.0, 1.0], (3, 1)))
    assert isinstance(batch, hull.Batch)
    force, torque = batch
    np.testing.assert_array_equal(force, batch.force)
    np.testing.assert_array_equal(torque, batch.torque)
    np.testing.assert_array_equal(batch[0], batch.force)
    np.testing.assert_array_equal(batch[-1], batch.torque)
    assert len(batch) == 2 and batch.force.shape == (3, 3)
    assert force[1, 1] > force[0, 1] > force[2, 1] > 0.0
    with pytest.raises(IndexError):
        batch[2]
    assert repr(batch) == "Batch(3 poses: force, torque)"


@pytest.mark.parametrize("threads", [0, -2, True, 1.5, "2"])
def test_bad_thread_counts_are_named(threads: object) -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.box(extents=(1.0, 1.0, 1.0)))
    with pytest.raises(hull.ArgumentError, match="threads"):
        hull.Solver(h).compute_batch(hull.FlatWater(), np.zeros((2, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (2, 1)), threads=threads)  # type: ignore[arg-type]


def test_batch_reports_the_lowest_failing_pose_on_any_number_of_threads() -> None:
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=4, radius=1.0))
    positions = np.zeros((300, 3))
    rotations = np.tile([0.0, 0.0, 0.0, 1.0], (300, 1))
    velocities = np.zeros((300, 3))
    velocities[[260, 170]] = [1e300, 0.0, 0.0]  # overflows the drag: a step error
    for threads in [1, 2, 4]:
        with pytest.raises(hull.StepError, match=r"^pose 170: "):
            hull.Solver(h).compute_batch(hull.FlatWater(), positions, rotations, linear_velocities=velocities, threads=threads)


def test_batch_lets_other_python_threads_run() -> None:
    # While a long batch runs on one thread, a pure-Python loop on another keeps counting: it
    # could not if the batch held the GIL.
    h = hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=5, radius=1.0))
    n = 400
    positions = np.zeros((n, 3))
    rotations = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    solver = hull.Solver(h)
    inside = threading.Event()
    done = threading.Event()

    def batch() -> None:
        inside.set()
        solver.compute_batch(hull.FlatWater(), positions, rotations, threads=1)
        done.set()

    worker = threading.Thread(target=batch)
    worker.start()
    inside.wait()
    counted, start = 0, time.perf_counter()
    while not done.is_set():
        counted += 1
    elapsed = time.perf_counter() - start
    worker.join()
    # With the GIL held the loop would run only until the worker entered the batch (one
    # switch interval, 5 ms) out of the batch's tenths of a second.
    assert elapsed > 0.05, f"the batch took {elapsed:.3f} s: too short to tell"
    calibrate, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < 0.02:
        calibrate += 1
    rate = calibrate / (time.perf_counter() - t0)
    assert counted > 0.2 * rate * elapsed, f"{counted} counts in {elapsed:.3f} s against {rate:.0f}/s alone"
