"""Every public function and method either works or raises ``hull.HullError``: hypothesis
feeds each array argument arbitrary shapes, dtypes (object, bool, int8, complex, ...),
memory layouts (Fortran-ordered, strided views) and values, and each scalar argument
arbitrary floats (NaN, infinities, huge and tiny) or integers (negative, beyond 64 bits).
No other exception type, no crash, and no NaN in a result that claims success."""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import hull

# A warning here (numpy casting complex to real, say) is a silent conversion: an error.
pytestmark = pytest.mark.filterwarnings("error")

DTYPES = [np.float64, np.float32, np.float16, np.int8, np.int64, np.uint32, np.bool_, np.complex64]


def _layouts(a: np.ndarray) -> st.SearchStrategy[Any]:
    options: list[Any] = [a, np.asfortranarray(a)]
    if a.ndim >= 1 and a.shape[-1] >= 2:
        options.append(a[..., ::2])
    if a.ndim >= 2:
        options.append(a.T)
    return st.sampled_from(options)


numeric_arrays = hnp.arrays(
    dtype=st.sampled_from(DTYPES),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=6),
).flatmap(_layouts)
object_arrays = hnp.arrays(
    dtype=object,
    shape=hnp.array_shapes(min_dims=1, max_dims=2, max_side=4),
    elements=st.one_of(st.floats(), st.none(), st.text(max_size=2), st.integers(-5, 5)),
)
floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, -1e300, 1e300, 5e-324]),
)
integers = st.one_of(st.integers(-(2**70), 2**70), st.sampled_from([0, 1, 2, -1, 2**31, 2**63, 2**64]))
arrays = st.one_of(
    numeric_arrays,
    object_arrays,
    st.lists(floats, max_size=5),
    st.lists(st.lists(floats, max_size=4), max_size=4),
    floats,
    st.none(),
    st.text(max_size=3),
)
KINDS: dict[str, st.SearchStrategy[Any]] = {"array": arrays, "float": floats, "int": integers}


def box() -> hull.Hull:
    return hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 1.0)))


def waves() -> hull.AiryWaves:
    return hull.AiryWaves([0.3], [12.0])


def boat_batch() -> hull.BoatBatch:
    thruster = ((-1.0, -0.2, 0.0), (1.0, 0.0, 0.0), 500.0)
    return hull.BoatBatch(box(), 900.0, 2, thrusters=[thruster], rudders=[((-1.0, -0.2, 0.0), 0.1)], radiation=False)


def world_body() -> tuple[hull.World, hull.Body]:
    world = hull.World(water=waves())
    return world, world.add_body(box(), 800.0)


# name -> (a callable taking the fuzzed arguments, their kinds)
CALLS: dict[str, tuple[Callable[..., Any], list[str]]] = {
    "Hull": (lambda v, t: hull.Hull(v, t), ["array", "array"]),
    "Hull.inertia": (lambda m: box().inertia(m), ["float"]),
    "FlatWater": (lambda level, density, current: hull.FlatWater(level, density, current=current), ["float", "float", "array"]),
    "AiryWaves": (lambda a, l, d, p: hull.AiryWaves(a, l, d, p), ["array"] * 4),
    "AiryWaves(depth, gravity)": (lambda depth, g, m: hull.AiryWaves([0.2], [9.0], depth=depth, gravity=g, mean_level=m), ["float"] * 3),
    "GerstnerWaves": (lambda a, l, s: hull.GerstnerWaves(a, l, steepness=s), ["array", "array", "float"]),
    "Sea.jonswap": (lambda hs, tp, g, d, s: hull.Sea.jonswap(hs, tp, g, d, s, 4), ["float"] * 5),
    "Sea.jonswap(components, seed)": (lambda n, seed: hull.Sea.jonswap(1.0, 6.0, components=n, seed=seed), ["int", "int"]),
    "Sea.pierson_moskowitz": (lambda hs, tp: hull.Sea.pierson_moskowitz(hs, tp, components=4), ["float", "float"]),
    "HeightField": (lambda h, o, s: hull.HeightField(h, o, s), ["array", "array", "float"]),
    "water.height": (lambda x, z, t: waves().height(x, z, t), ["array", "array", "float"]),
    "water.velocity": (lambda p, t: waves().velocity(p, t), ["array", "float"]),
    "HeightField.height": (lambda x, z: hull.HeightField(np.zeros((4, 4)), (0.0, 0.0), 1.0, edge="clamp").height(x, z), ["array", "array"]),
    "Params": (lambda c: hull.Params(viscous={"form_factor": c}, pressure_drag={"linear": c}), ["float"]),
    "compute": (lambda p, r, v, w, c, t: hull.compute(box(), waves(), p, r, linear_velocity=v, angular_velocity=w, center_of_mass=c, time=t), ["array"] * 5 + ["float"]),
    "Solver.compute": (lambda p, r, dt, m: hull.Solver(box()).compute(waves(), p, r, dt=dt, mass=m), ["array", "array", "float", "float"]),
    "Solver.compute_batch": (lambda p, r, v: hull.Solver(box()).compute_batch(waves(), p, r, linear_velocities=v), ["array"] * 3),
    "World": (lambda g, dt, seabed: hull.World(g, dt, None, seabed), ["array", "float", "float"]),
    "World.add_body": (lambda m, c, i, p, r: hull.World().add_body(box(), m, center_of_mass=c, inertia=i, position=p, rotation=r), ["float"] + ["array"] * 4),
    "World.step": (lambda n: hull.World().step(n if n < 100 else -n), ["int"]),
    "World.run": (lambda s: hull.World().run(s if not (0.5 < abs(s) < 1e12) else 1e300), ["float"]),
    "Body.position": (lambda p: setattr(world_body()[1], "position", p), ["array"]),
    "Body.rotation": (lambda r: setattr(world_body()[1], "rotation", r), ["array"]),
    "Body.linear_velocity": (lambda v: setattr(world_body()[1], "linear_velocity", v), ["array"]),
    "Body.add_thruster": (lambda p, d, f: world_body()[1].add_thruster(p, d, f), ["array", "array", "float"]),
    "Body.set_throttle": (lambda i, t: world_body()[1].set_throttle(i, t), ["int", "float"]),
    "Body.add_rudder": (lambda p, a, ar, s: world_body()[1].add_rudder(p, a, aspect_ratio=ar, stall_angle=s), ["array", "float", "float", "float"]),
    "Body.set_rudder_angle": (lambda i, a: world_body()[1].set_rudder_angle(i, a), ["int", "float"]),
    "BoatBatch": (lambda m, n, dt: hull.BoatBatch(box(), m, n if abs(n) > 8 else abs(n), dt=dt, radiation=False), ["float", "int", "float"]),
    "BoatBatch.step": (lambda a, s: boat_batch().step(a, s if s < 100 else -s), ["array", "int"]),
    "BoatBatch.reset": (
        lambda p, r, v, w: boat_batch().reset(0, position=p, rotation=r, linear_velocity=v, angular_velocity=w),
        ["array"] * 4,
    ),
    "equilibrium": (lambda m, c: hull.equilibrium(box(), m, c), ["float", "array"]),
    "hydrostatics": (lambda d: hull.hydrostatics(box(), d), ["float"]),
    "gz_curve": (lambda m, c, a, x: hull.gz_curve(box(), m, c, a, axis=x), ["float", "array", "array", "array"]),
    "equilibrium(heel, trim, tolerance, iterations)": (
        lambda h, t, tol, n: hull.equilibrium(box(), 900.0, None, heel_deg=h, trim_deg=t, tolerance=tol, max_iterations=n),
        ["float", "float", "float", "int"],
    ),
}


def _finite(value: Any) -> bool:
    if isinstance(value, (float, np.floating)):
        return bool(np.isfinite(value))
    if isinstance(value, np.ndarray) and value.dtype.kind == "f":
        return bool(np.all(np.isfinite(value)))
    if isinstance(value, tuple):
        return all(_finite(v) for v in value)
    if isinstance(value, hull.Forces):
        return _finite(value.force) and _finite(value.torque) and _finite(value.wetted_area)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return all(_finite(getattr(value, f.name)) for f in dataclasses.fields(value))
    return True


@pytest.mark.parametrize("name", sorted(CALLS))
def test_public_call_works_or_raises_a_hull_error(name: str) -> None:
    call, kinds = CALLS[name]

    @settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.tuples(*(KINDS[k] for k in kinds)))
    def run(args: tuple[Any, ...]) -> None:
        try:
            result = call(*args)
        except (hull.HullError, hull.HullWarning):
            # A typed error, or hull's own diagnostic (a start on its side can stay there).
            return
        assert _finite(result), f"{name}{args!r} returned non-finite {result!r}"

    run()
