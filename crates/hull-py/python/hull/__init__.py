"""hull: boats on water.

Buoyancy, hydrodynamic forces and rigid-body simulation of floating bodies with
triangle-mesh hulls, after Kerner's "Water interaction model for boats in video games".
Conventions: SI units, Y up (gravity along -Y), the water surface is ``y = eta(x, z, t)``,
hull triangles counter-clockwise seen from outside, rotations as scalar-last quaternions
``(x, y, z, w)`` (as ``scipy.spatial.transform.Rotation.as_quat()``) or 3x3 matrices.
Python computes in float64.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._hull import natural_radiation as _natural_radiation
from ._hull import (
    FORCE_KINDS,
    AiryWaves,
    ArgumentError,
    Batch,
    BoatBatch,
    Body,
    FlatWater,
    Forces,
    GerstnerWaves,
    HeightField,
    Hull,
    HullError,
    HullWarning,
    MeshError,
    MeshFileNotFoundError,
    Params,
    RecordError,
    RunResult,
    Sea,
    Solver,
    StepError,
    WaterError,
    World,
    Wrench,
    compute,
)

__all__ = [
    "RadiationCoefficients",
    "natural_radiation",
    "radiation_from_capytaine",
    "FORCE_KINDS",
    "AiryWaves",
    "ArgumentError",
    "Batch",
    "BoatBatch",
    "Body",
    "Equilibrium",
    "FlatWater",
    "Forces",
    "GZCurve",
    "GerstnerWaves",
    "HeightField",
    "Hull",
    "HullError",
    "HullWarning",
    "Hydrostatics",
    "MeshError",
    "MeshFileNotFoundError",
    "MissingExtraError",
    "Params",
    "RecordError",
    "RunResult",
    "Sea",
    "Solver",
    "StepError",
    "WaterError",
    "World",
    "Wrench",
    "compute",
    "equilibrium",
    "gz_curve",
    "hydrostatics",
    "plot_gz",
    "plot_time_series",
]

__version__ = "0.1.0"

Water = Union[FlatWater, AiryWaves, GerstnerWaves, Sea, HeightField]
Vec3 = Union[Sequence[float], npt.NDArray[np.floating[Any]]]

_HYDROSTATICS = Params.hydrostatics_only()


class MissingExtraError(ImportError):
    """An optional dependency of the call is not installed; the message gives the ``pip``
    line of the extra that brings it (``plot``: matplotlib)."""


def _quaternion(axis: npt.NDArray[np.float64], angle: float) -> npt.NDArray[np.float64]:
    half = 0.5 * angle
    return np.array([*(axis * math.sin(half)), math.cos(half)])


def _multiply(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def _matrix(q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The rotation matrix of the unit quaternion `q` `(x, y, z, w)`."""
    x, y, z, w = (float(c) for c in q)
    return np.array(
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ]
    )


def _rotate(q: npt.NDArray[np.float64], v: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """`v` (a vector or rows of them) turned by the unit quaternion `q` `(x, y, z, w)`."""
    # A matrix product: numpy's cross products cost more than a pose's step here.
    return np.asarray(np.asarray(v, dtype=np.float64) @ _matrix(q).T, dtype=np.float64)


def _reals(value: Any, name: str, what: str = "real numbers") -> npt.NDArray[np.float64]:
    """A float64 array (same shape) from real (float or integer) input. Complex, boolean,
    object or string input is an error rather than a silent cast."""
    try:
        raw = value if isinstance(value, np.ndarray) else np.asarray(value)
    except (TypeError, ValueError) as e:
        raise ArgumentError(f"{name}: expected {what} ({e})") from None
    if raw.dtype.kind not in "fiu":
        raise ArgumentError(f"{name}: expected {what}, got dtype {raw.dtype}")
    return np.asarray(raw, dtype=np.float64)


def _vector(value: Any, name: str) -> npt.NDArray[np.float64]:
    v = _reals(value, name, "3 real numbers")
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ArgumentError(f"{name}: expected 3 finite numbers, got shape {v.shape}")
    return v


def _weight(mass: float, gravity: float) -> float:
    """``m g`` (N), refused when it is not a normal float64 (the solvers divide by it)."""
    weight = mass * gravity
    if not (math.isfinite(weight) and weight >= 1e-200):
        raise ArgumentError(f"mass: {mass} kg is outside what the equilibrium solvers handle (1e-200 N to float64's maximum)")
    return weight


def _afloat(hull: Hull, mass: float, water: Water) -> tuple[float, float]:
    """``(m g, ρ g)`` for the solvers, refused when the hull fully submerged cannot carry the
    mass."""
    weight, rho_g = _weight(mass, water.gravity), water.density * water.gravity
    if rho_g * hull.volume < weight:
        raise ArgumentError(f"mass: {mass} kg sinks this hull (fully submerged it displaces less)")
    return weight, rho_g


def _positive(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name}: expected a number, got {type(value).__name__}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ArgumentError(f"{name}: expected a positive finite number, got {x}")
    return x


def _finite(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentError(f"{name}: expected a number, got {type(value).__name__}") from None
    if not math.isfinite(x):
        raise ArgumentError(f"{name}: expected a finite number, got {x}")
    return x


def _count(value: Any, name: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= int(value) <= high:
        raise ArgumentError(f"{name}: expected an integer in [{low}, {high}], got {value!r}")
    return int(value)


def _check_hull(hull: Any) -> Hull:
    if not isinstance(hull, Hull):
        raise ArgumentError(f"hull: expected hull.Hull, got {type(hull).__name__}")
    return hull


@dataclass(frozen=True)
class Equilibrium:
    """A floating pose at rest (see :func:`equilibrium`)."""

    draft: float
    """Depth of the hull's lowest point below the water, m."""
    heel_deg: float
    """Rotation about the body x axis, degrees."""
    trim_deg: float
    """Rotation about the body z axis, degrees."""
    position: npt.NDArray[np.float64]
    """Body origin, world, m."""
    rotation: npt.NDArray[np.float64]
    """Scalar-last unit quaternion ``(x, y, z, w)``."""
    force: npt.NDArray[np.float64]
    """Residual force (water plus weight), N."""
    torque: npt.NDArray[np.float64]
    """Residual torque about the centre of mass, N m."""
    converged: bool = True
    """Whether the residuals fell under ``tolerance`` within ``max_iterations``; when not,
    the pose is the best found, and ``force`` and ``torque`` say how far it is from rest."""
    poses: int = 0
    """How many poses the solver computed to find it."""
    stable: Optional[bool] = None
    """Whether small changes of height, heel and trim are pushed back: the hydrostatic
    stiffness of (height, heel, trim) at the pose is positive definite. The solver finds the
    equilibrium nearest its start, which may be an unstable one (a tall, narrow box upright).
    ``None`` when not converged."""


def _pose(
    y: float, heel: float, trim: float, com: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    # The heel about x, then the trim about z, in floats (numpy on four numbers costs more
    # than the arithmetic): q = (sin a, 0, 0, cos a) (0, 0, sin b, cos b).
    sa, ca, sb, cb = math.sin(0.5 * heel), math.cos(0.5 * heel), math.sin(0.5 * trim), math.cos(0.5 * trim)
    x, yq, z, w = sa * cb, -sa * sb, ca * sb, ca * cb
    q = np.array([x, yq, z, w])
    a, b, c = (float(e) for e in com)
    tx, ty, tz = yq * c - z * b + w * a, z * a - x * c + w * b, x * b - yq * a + w * c
    turned = (a + 2.0 * (yq * tz - z * ty), b + 2.0 * (z * tx - x * tz), c + 2.0 * (x * ty - yq * tx))
    position = np.array([-turned[0], y - turned[1], -turned[2]])
    return position, q


@dataclass(frozen=True)
class _Waterplane:
    """The waterplane of a pose from its waterline segments (world, m), horizontal
    coordinates relative to a point ``(x0, z0)``: area ``a``, first moments ``sx = ∫x dA``,
    ``sz = ∫z dA``, second moments ``ixx = ∫x² dA``, ``izz = ∫z² dA``, ``ixz = ∫xz dA``."""

    a: float
    sx: float
    sz: float
    ixx: float
    izz: float
    ixz: float


def _waterplane(forces: Forces, x0: float, z0: float) -> _Waterplane:
    # Green's theorem over the closed waterline (in Rust: a few numpy calls on a few hundred
    # segments cost more than the pose).
    return _Waterplane(*forces._waterplane_moments(x0, z0))


def _inverse(m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The inverse of a 3 × 3 matrix by its cofactors (a tenth of ``np.linalg.inv``'s call),
    the pseudo-inverse when it is singular or nearly."""
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    cofactors = [
        e * i - f * h, c * h - b * i, b * f - c * e,
        f * g - d * i, a * i - c * g, c * d - a * f,
        d * h - e * g, b * g - a * h, a * e - b * d,
    ]  # fmt: skip
    det = a * cofactors[0] + b * cofactors[3] + c * cofactors[6]
    scale = max(abs(v) for v in (a, b, c, d, e, f, g, h, i))
    if not math.isfinite(det) or abs(det) <= 1e-12 * scale**3:
        return np.asarray(np.linalg.pinv(m))
    return np.asarray(np.array(cofactors).reshape(3, 3) / det, dtype=np.float64)


def _positive_definite(m: npt.NDArray[np.float64]) -> bool:
    """Whether the symmetric 3 x 3 ``m`` is positive definite: Sylvester's leading minors (a
    tenth of an eigenvalue call)."""
    (a, b, c), (_, e, f), (_, _, i) = m.tolist()
    return a > 0.0 and a * e - b * b > 0.0 and a * (e * i - f * f) - b * (b * i - f * c) + c * (b * f - e * c) > 0.0


def _volume_moment(forces: Forces, y: float) -> float:
    """``M_y = V (B_y − y)``, the submerged volume's vertical moment about the centre of mass at
    height ``y``, m⁴ (it reads every submerged piece: the costliest part of the stiffness)."""
    return forces.displaced_volume * (float(forces.center_of_buoyancy[1]) - y)


def _stiffness(forces: Forces, y: float, heel: float, rho_g: float, my: Optional[float] = None) -> npt.NDArray[np.float64]:
    """The hydrostatic stiffness of a pose of :func:`_pose` (centre of mass at ``(0, y, 0)``):
    the derivatives of the vertical force and of the torques about x and z (about the centre
    of mass) with respect to ``(y, heel, trim)``, exact in still water.

    A heave ``δh`` and small rotations ``α`` (about world x) and ``γ`` (about world z) through
    the centre of mass lift a waterplane point by ``δh + γ x − α z``; the displaced volume
    changes by minus its integral over the waterplane, and its first moment about the centre
    of mass by that layer's moment plus the rigid rotation of the submerged volume's moment
    ``M = V (B − G)``. With ``τ = ρ g (−M_z, 0, M_x)``::

        ∂F_y/∂(h, α, γ) = ρ g (−A, S_z, −S_x)
        ∂τ_x/∂(h, α, γ) = ρ g (S_z, −(M_y + I_zz), I_xz)
        ∂τ_z/∂(h, α, γ) = ρ g (−S_x, I_xz, −(M_y + I_xx))

    (upright and symmetric, ``∂τ_x/∂α = −ρ g V GM``). The heel turns about world x; the trim,
    after the heel, about ``(0, −sin φ, cos φ)``, whose vertical part, a yaw ``β``, turns the
    torque with the body: ``∂τ/∂β = ŷ × τ = (τ_z, 0, −τ_x)``. ``my`` is ``M_y`` if known
    (:func:`_volume_moment`).
    """
    w = _waterplane(forces, 0.0, 0.0)
    # The torques' rows by (heave, α, γ), before the trim's turn and yaw.
    if w.a <= 0.0:
        my = 0.0
    elif my is None:
        my = _volume_moment(forces, y)
    by_rotation = np.array(
        [
            [-w.a, w.sz, -w.sx],
            [w.sz, -(my + w.izz), w.ixz],
            [-w.sx, w.ixz, -(my + w.ixx)],
        ]
    )
    jacobian = rho_g * by_rotation @ np.diag([1.0, 1.0, math.cos(heel)])
    tau_x, tau_z = float(forces.torque[0]), float(forces.torque[2])
    jacobian[1:, 2] += -math.sin(heel) * np.array([tau_z, -tau_x])
    return jacobian


class _Poses:
    """A solver that counts the poses it computes."""

    def __init__(self, hull: Hull, water: Water, com: npt.NDArray[np.float64]) -> None:
        self.solver, self.water, self.com, self.count = Solver(hull), water, com, 0

    def at(self, position: npt.NDArray[np.float64], q: npt.NDArray[np.float64]) -> Forces:
        self.count += 1
        # Kept by the step: nearly every pose's waterline and buoyancy are read (the stiffness).
        return self.solver.compute(self.water, position, q, center_of_mass=self.com, params=_HYDROSTATICS, keep_pieces=True)


def _float_height(
    lift: Callable[[float], Forces], weight: float, rho_g: float, start: float, reach: float, tolerance: float
) -> tuple[float, Forces]:
    """The height ``y`` where ``lift(y)`` carries ``weight``: Newton's method on the vertical
    force with the waterplane's ``∂F/∂y = −ρ g A``, kept inside a bracket that it widens by
    ``reach`` steps from ``start`` until the force changes sign, bisecting where Newton would
    leave it. Stops at ``|F − W| ≤ tolerance W``."""
    lo, hi = -math.inf, math.inf  # lift above the weight at lo, below it at hi
    y = start
    for _ in range(200):
        f = lift(y)
        excess = f.force[1] - weight
        if abs(excess) <= tolerance * weight:
            return y, f
        if excess > 0.0:
            lo = y
        else:
            hi = y
        area = _waterplane(f, 0.0, 0.0).a
        newton = y + excess / (rho_g * area) if area > 0.0 else math.nan
        if math.isfinite(lo) and math.isfinite(hi):
            if hi - lo <= 1e-15 * (1.0 + abs(y)):
                return y, f
            candidate = newton if lo < newton < hi else 0.5 * (lo + hi)
        elif math.isfinite(newton) and abs(newton - y) <= reach:
            candidate = newton
        else:
            # Out of the water or under it, or a step too long: walk towards the sign change.
            candidate = y + reach if excess > 0.0 else y - reach
        y = candidate
    return y, f


def equilibrium(
    hull: Hull,
    mass: float,
    center_of_mass: Optional[Vec3] = None,
    water: Optional[Water] = None,
    *,
    heel_deg: float = 0.0,
    trim_deg: float = 0.0,
    tolerance: float = 1e-10,
    max_iterations: int = 60,
) -> Equilibrium:
    """The floating pose at rest of ``hull`` with ``mass`` (kg) at ``center_of_mass`` (body frame;
    default the centre of its volume, ``hull.center_mass``), starting from ``heel_deg`` and ``trim_deg`` (degrees).

    The centre of mass is kept above the world origin; the height, heel (about body x) and trim
    (about body z) are solved by Newton's method on the vertical force and the two torques,
    with the hydrostatic stiffness from the waterplane as the Jacobian (exact in still water;
    in waves an approximation that the damped steps make do with), after the same method on
    the height alone. Two to ten poses on the tests' hulls, heeled starts included. It finds the
    equilibrium nearest the start, which need not be stable (a cube of half the water's
    density has an unstable face-up equilibrium). Raises :class:`ArgumentError` when the hull
    cannot carry the mass; when the residuals do not fall under ``tolerance`` (relative to the
    weight and the weight times the hull's size) within ``max_iterations``, returns the best
    pose with ``converged=False``.
    """
    hull = _check_hull(hull)
    mass = _positive(mass, "mass")
    heel, trim = _finite(heel_deg, "heel_deg"), _finite(trim_deg, "trim_deg")
    for label, angle in (("heel_deg", heel), ("trim_deg", trim)):
        # Past a turn an angle names no other start, and far past it (1e16 degrees) it names
        # none at all: sin and cos of it are rounding noise.
        if abs(angle) > 360.0:
            raise ArgumentError(f"equilibrium: {label} is the starting angle, within ±360 degrees, got {angle}")
    tolerance = _positive(tolerance, "tolerance")
    max_iterations = _count(max_iterations, "max_iterations", 1, 10_000)
    com = hull.center_mass if center_of_mass is None else _vector(center_of_mass, "center_of_mass")
    water = FlatWater() if water is None else water
    weight, rho_g = _afloat(hull, mass, water)
    poses = _Poses(hull, water, com)
    size = float(np.linalg.norm(hull.bounds[1] - hull.bounds[0]))
    scale = np.array([weight, weight * size, weight * size])

    def scaled(f: Forces) -> npt.NDArray[np.float64]:
        return np.array([f.force[1] - weight, f.torque[0], f.torque[2]]) / scale

    def residual(x: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.float64], Forces]:
        f = poses.at(*_pose(x[0], x[1], x[2], com))
        return scaled(f), f

    x = np.array([0.0, math.radians(heel), math.radians(trim)])
    # The height first, at the starting heel and trim, to a loose tolerance.
    x[0], f = _float_height(lambda y: poses.at(*_pose(y, x[1], x[2], com)), weight, rho_g, 0.0, 0.25 * size, 3e-2)
    r = scaled(f)
    converged = False

    def size_of(d: npt.NDArray[np.float64]) -> float:
        # A change of pose: the height in hull sizes, the angles in radians.
        return float(max(abs(d[0]) / size, abs(d[1]), abs(d[2])))

    moment: Optional[tuple[npt.NDArray[np.float64], float]] = None
    stiffness: Optional[npt.NDArray[np.float64]] = None
    for _ in range(max_iterations):
        if np.max(np.abs(r)) < tolerance:
            converged = True
            break
        # M_y, which reads every piece, changes with the pose slowly: within 1 % of the size
        # and 0.01 rad of where it was read, the Jacobian keeps it (the last, short steps).
        if moment is None or size_of(x - moment[0]) >= 1e-2:
            moment = (x.copy(), _volume_moment(f, x[0]))
        stiffness = _stiffness(f, x[0], x[1], rho_g, moment[1])
        jacobian = stiffness / scale[:, None]

        inverse = _inverse(jacobian)

        def newton(residual: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
            return np.asarray(inverse @ -residual)

        delta = newton(r)
        # A trust region: at most a quarter of the size in height and half a radian in each
        # angle per iteration (a nearly neutral Jacobian, as a sphere's, asks for turns of
        # whole revolutions).
        reach = max(abs(delta[0]) / (0.25 * size), abs(delta[1]) / 0.5, abs(delta[2]) / 0.5)
        if reach > 1.0:
            delta = delta / reach
        # Damped step, judged by Deuflhard's natural monotonicity test: the trial's Newton
        # correction under the same Jacobian must be shorter than this step's. (The residual's
        # own size mixes a force and torques: a step from a heel of 30° that leaves a small
        # excess of buoyancy looks worse by it than the heeled start, and was cut to a quarter
        # every time.)
        step = 1.0
        while True:
            trial_r, trial_f = residual(x + step * delta)
            better = np.max(np.abs(trial_r)) < np.max(np.abs(r))
            if better or size_of(newton(trial_r)) < size_of(step * delta) or step <= 1e-4:
                break
            step *= 0.5
        if not better and size_of(newton(trial_r)) >= size_of(step * delta):
            break  # no step helps: the best pose found
        x, r, f = x + step * delta, trial_r, trial_f
    else:
        converged = bool(np.max(np.abs(r)) < tolerance)
    stable = None
    if converged:
        # The last iteration's stiffness, a short step away (none if the height solve alone
        # converged): the answer costs no pose.
        if stiffness is None:
            stiffness = _stiffness(f, x[0], x[1], rho_g)
        stable = _positive_definite(-0.5 * (stiffness + stiffness.T))
    position, q = _pose(x[0], x[1], x[2], com)
    extent = hull.bounds[1] - hull.bounds[0]
    for name, angle, (a, b) in [("heel", x[1], (1, 2)), ("trim", x[2], (0, 1))]:
        # On its side: what a Z-up mesh read as Y-up does (its deck faced sideways). Not for
        # a body as tall as it is wide across that turn (a sphere rests on its side as well).
        turned = abs(abs(math.remainder(math.degrees(angle), 180.0)) - 90.0) < 10.0
        if turned and abs(extent[a] - extent[b]) > 0.05 * max(extent[a], extent[b]):
            warnings.warn(
                f"equilibrium: the hull floats with a {name} of {math.degrees(angle):.1f} degrees, on its side; hull is "
                "Y-up, and a Z-up mesh (CAD and naval files) read as Y-up lies like this: build it with up=\"z\" "
                "(Hull, Hull.load, Hull.from_trimesh)",
                HullWarning,
                stacklevel=2,
            )
    return Equilibrium(
        draft=_lowest_point_depth(hull, position, q, water),
        heel_deg=math.degrees(x[1]),
        trim_deg=math.degrees(x[2]),
        position=position,
        rotation=q,
        force=f.force - np.array([0.0, weight, 0.0]),
        torque=f.torque,
        converged=converged,
        poses=poses.count,
        stable=stable,
    )



_CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
# hull's axes (x, y up, z) in capytaine's (x, y, z up): x_c = x, y_c = -z, z_c = y. Rotations
# (pseudo-vectors) map the same way under this proper rotation.
_TO_CAPYTAINE = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class RadiationCoefficients:
    """Added mass and radiation damping from capytaine (see :func:`radiation_from_capytaine`)."""

    added_mass: npt.NDArray[np.float64]
    """(6, 6), body frame about the centre of mass, rows and columns ``x, y, z, rx, ry, rz``."""
    damping: npt.NDArray[np.float64]
    """(6, 6), the same frame."""
    frequencies: dict[str, float]
    """The frequency (rad/s) each column was evaluated at, by degree of freedom
    (``"x"``, ``"y"``, ... ``"rz"``): the natural frequency where there is a restoring
    stiffness, else zero (surge, sway and yaw: slow motions, no wave damping)."""
    periods: dict[str, float]
    """The natural periods, s, of the degrees of freedom with a restoring stiffness, from
    ``2 pi sqrt((M + A(w)) / C)`` solved for ``w``, each alone."""
    damping_ratios: dict[str, float]
    """``B / (2 sqrt(C (M + A)))`` at those periods; the logarithmic decrement is about
    ``2 pi`` times it."""


def natural_radiation(
    hull: Hull,
    mass: float,
    center_of_mass: Optional[Vec3] = None,
    inertia: Optional[npt.ArrayLike] = None,
    water: Optional[FlatWater] = None,
) -> RadiationCoefficients:
    """hull's own added mass and radiation damping of ``hull`` floating upright at rest with
    ``mass`` (kg) at ``center_of_mass`` (body frame; default ``hull.center_mass``) and ``inertia``
    (3 x 3 about the centre of mass, body frame; default the uniformly filled hull's) in deep
    still ``water``: a boundary-element solution of linear potential flow in Rust (the
    deep-water free-surface Green function), each column at the natural frequency of its
    degree of freedom (zero for surge, sway and yaw), as ``World.add_body`` computes by
    default. :func:`radiation_from_capytaine` is the independent check."""
    hull, mass, com, inertia_b, water = _radiation_inputs(hull, mass, center_of_mass, inertia, water)
    r = _natural_radiation(hull, mass, com, inertia_b, water)
    names = ("x", "y", "z", "rx", "ry", "rz")
    restoring = ("y", "rx", "rz")
    return RadiationCoefficients(
        added_mass=r["added_mass"],
        damping=r["damping"],
        frequencies={n: float(w) for n, w in zip(names, r["frequencies"])},
        periods={n: float(t) for n, t in zip(restoring, r["periods"])},
        damping_ratios={n: float(z) for n, z in zip(restoring, r["damping_ratios"])},
    )


def _radiation_inputs(
    hull: Any, mass: Any, center_of_mass: Optional[Vec3], inertia: Optional[npt.ArrayLike], water: Optional[FlatWater]
) -> tuple[Hull, float, npt.NDArray[np.float64], npt.NDArray[np.float64], FlatWater]:
    """The radiation helpers' arguments checked, with their defaults."""
    hull = _check_hull(hull)
    mass = _positive(mass, "mass")
    com = hull.center_mass if center_of_mass is None else _vector(center_of_mass, "center_of_mass")
    water = FlatWater() if water is None else water
    if not isinstance(water, FlatWater):
        raise ArgumentError("water: radiation coefficients are for still water; give a hull.FlatWater")
    return hull, mass, com, _inertia_about(hull, mass, com, inertia), water


def _inertia_about(hull: Hull, mass: float, com: npt.NDArray[np.float64], inertia: Optional[npt.ArrayLike]) -> npt.NDArray[np.float64]:
    """``inertia`` as a (3, 3) array, or the uniformly filled hull's about ``com``."""
    if inertia is not None:
        i = np.asarray(inertia, dtype=np.float64)
        if i.shape != (3, 3):
            raise ArgumentError(f"inertia: expected shape (3, 3), got {i.shape}")
        return i
    d = com - hull.center_mass
    return np.asarray(hull.inertia(mass), dtype=np.float64) + mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))


def _nearest_semidefinite(m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The symmetric positive semi-definite matrix nearest ``m`` (Frobenius): its symmetric
    part with negative eigenvalues set to zero. Columns taken at different frequencies can
    miss definiteness by a little (a hemisphere's surge and pitch about a point below its
    centre are one motion, their 2 x 2 block singular at any one frequency)."""
    values, vectors = np.linalg.eigh(0.5 * (m + m.T))
    return (vectors * np.clip(values, 0.0, None)) @ vectors.T


def radiation_from_capytaine(
    hull: Hull,
    mass: float,
    center_of_mass: Optional[Vec3] = None,
    inertia: Optional[npt.ArrayLike] = None,
    water: Optional[FlatWater] = None,
) -> RadiationCoefficients:
    """The added mass and radiation damping of ``hull`` floating upright at rest with ``mass``
    (kg) at ``center_of_mass`` (body frame; default ``hull.center_mass``) and ``inertia`` (3 x 3 about
    the centre of mass, body frame; default the uniformly filled hull's), in deep ``water``,
    from capytaine's boundary-element solution of linear potential flow (``pip install
    capytaine``). For ``World.add_body(..., added_mass=r.added_mass,
    radiation_damping=r.damping)``.

    The coefficients depend on the frequency; each column is taken at the natural frequency of
    its degree of freedom (found by fixed-point iteration on ``w = sqrt(C / (M + A(w)))``),
    and the columns of surge, sway and yaw, which have no stiffness, at zero frequency (the
    rigid-lid added mass of manoeuvring theory, and no damping). The matrices are made
    symmetric positive semi-definite (the nearest such matrix). Runs a BEM solve per
    frequency: seconds to minutes, once per hull and loading, not per step.
    """
    try:
        import capytaine as cpt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("radiation_from_capytaine needs capytaine: pip install capytaine") from e
    hull, mass, com, inertia_b, water = _radiation_inputs(hull, mass, center_of_mass, inertia, water)
    rest = equilibrium(hull, mass, com, water)
    if abs(rest.heel_deg) > 5.0 or abs(rest.trim_deg) > 5.0:
        raise ArgumentError(
            f"hull: it floats at {rest.heel_deg:.1f} deg of heel and {rest.trim_deg:.1f} deg of trim; "
            "the coefficients are for a body at rest near upright (move the centre of mass over the centre of buoyancy)"
        )
    # The hull at rest (its small heel and trim included): world = R body + position, the
    # water surface at y = level.
    turn_rest = np.array([_rotate(rest.rotation, e) for e in np.eye(3)]).T
    level = np.array([0.0, water.level, 0.0])
    points = hull.vertices @ turn_rest.T + rest.position - level
    cog = turn_rest @ com + rest.position - level
    mesh = cpt.Mesh(vertices=points @ _TO_CAPYTAINE.T, faces=hull.triangles)
    cog_c = _TO_CAPYTAINE @ cog
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog_c), center_of_mass=cog_c)
    body = body.immersed_part()
    rho, g = water.density, water.gravity
    # Body axes -> capytaine's world axes, for both translations and rotations.
    turn = np.kron(np.eye(2), _TO_CAPYTAINE @ turn_rest)
    generalised = np.zeros((6, 6))
    generalised[:3, :3] = mass * np.eye(3)
    generalised[3:, 3:] = inertia_b
    m_c = turn @ generalised @ turn.T
    stiffness = np.asarray(body.compute_hydrostatic_stiffness(rho=rho, g=g).values)
    solver = cpt.BEMSolver()

    def solve(omega: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=omega, rho=rho, g=g) for d in _CAPYTAINE_DOFS]
        results = solver.solve_all(problems, progress_bar=False)
        a = np.array([[r.added_mass[i] for r in results] for i in _CAPYTAINE_DOFS])
        b = np.array([[r.radiation_damping[i] for r in results] for i in _CAPYTAINE_DOFS])
        return a, b

    a_inf, _ = solve(np.inf)

    def natural(j: int) -> tuple[float, npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        omega = math.sqrt(stiffness[j, j] / (m_c[j, j] + a_inf[j, j]))
        for _ in range(30):
            a, b = solve(omega)
            new = math.sqrt(stiffness[j, j] / (m_c[j, j] + a[j, j]))
            if abs(new - omega) <= 1e-5 * omega:
                omega = new
                break
            omega = new
        a, b = solve(omega)
        return omega, a, b

    added_c, damping_c = np.zeros((6, 6)), np.zeros((6, 6))
    frequencies_c: dict[int, float] = {}
    periods: dict[str, float] = {}
    ratios: dict[str, float] = {}
    names = {0: "x", 1: "z", 2: "y", 3: "rx", 4: "rz", 5: "ry"}  # capytaine dof -> hull's axis
    restoring = [j for j in (2, 3, 4) if stiffness[j, j] > 1e-9 * np.abs(stiffness).max()]
    for j in restoring:
        omega, a, b = natural(j)
        frequencies_c[j] = omega
        added_c[:, j], damping_c[:, j] = a[:, j], b[:, j]
        periods[names[j]] = 2.0 * math.pi / omega
        ratios[names[j]] = b[j, j] / (2.0 * math.sqrt(stiffness[j, j] * (m_c[j, j] + a[j, j])))
    # Surge, sway and yaw have no stiffness: their motion is slow (drift, turning), where
    # radiation damps nothing and the inertia is the rigid-lid added mass A(0).
    # Their rows and columns of B are zero: damping coupling a slow motion to an oscillating
    # one acts at the oscillation's frequency only.
    a, _ = solve(0.0)
    for j in (0, 1, 5):
        frequencies_c[j] = 0.0
        added_c[:, j] = a[:, j]
        damping_c[:, j] = 0.0
        damping_c[j, :] = 0.0
    added = turn.T @ _nearest_semidefinite(added_c) @ turn
    damping = turn.T @ _nearest_semidefinite(damping_c) @ turn
    return RadiationCoefficients(
        added_mass=added,
        damping=damping,
        frequencies={names[j]: w for j, w in sorted(frequencies_c.items())},
        periods=periods,
        damping_ratios=ratios,
    )


def _lowest_point_depth(hull: Hull, position: npt.NDArray[np.float64], q: npt.NDArray[np.float64], water: Water) -> float:
    vertices = np.asarray(hull.vertices, dtype=np.float64)
    if isinstance(water, FlatWater):
        # The heights alone: one row of the rotation.
        return float(water.level - position[1] - np.min(vertices @ _matrix(q)[1]))
    world = _rotate(q, vertices) + position
    eta = np.asarray(water.height(world[:, 0], world[:, 2]))
    return float(np.max(eta - world[:, 1]))


@dataclass(frozen=True)
class GZCurve:
    """A righting-lever curve (see :func:`gz_curve`)."""

    heel_deg: npt.NDArray[np.float64]
    """Heel angles, degrees."""
    gz: npt.NDArray[np.float64]
    """Righting lever at each angle, m (positive rights the hull)."""

    def plot(self, ax: Any = None) -> Any:
        """Plots the curve with matplotlib (``hull[plot]``); returns the axes."""
        return plot_gz(self, ax=ax)


def gz_curve(
    hull: Hull,
    mass: float,
    center_of_mass: Optional[Vec3],
    heel_deg: Union[Sequence[float], npt.NDArray[np.floating[Any]]],
    *,
    axis: Vec3 = (1.0, 0.0, 0.0),
    water: Optional[Water] = None,
) -> GZCurve:
    """The righting lever GZ (m, positive = righting) at each heel angle, at constant
    displacement: the standard stability curve.

    For each angle the hull is heeled about ``axis`` (body frame; x forward as in naval
    architecture) and sunk until its buoyancy carries ``mass``; GZ is the righting moment about
    that axis over the weight. The trim is held (not solved), which is exact for hulls symmetric
    fore and aft and a close approximation for most others at moderate heel.
    """
    hull = _check_hull(hull)
    mass = _positive(mass, "mass")
    com = hull.center_mass if center_of_mass is None else _vector(center_of_mass, "center_of_mass")
    a = _vector(axis, "axis")
    # Scaled by its largest component first: the norm of a finite axis then neither
    # overflows (1e154 squared) nor underflows.
    largest = float(np.max(np.abs(a)))
    if largest == 0.0:
        raise ArgumentError("axis: expected a non-zero vector")
    a = a / largest
    a = a / float(np.linalg.norm(a))
    angles = _reals(heel_deg, "heel_deg").reshape(-1)
    if not np.all(np.isfinite(angles)):
        raise ArgumentError("heel_deg: NaN or infinite angle")
    water = FlatWater() if water is None else water
    weight, rho_g = _afloat(hull, mass, water)
    poses = _Poses(hull, water, com)
    size = float(np.linalg.norm(hull.bounds[1] - hull.bounds[0]))
    gz = np.empty_like(angles)
    y = 0.0  # each angle starts from the last one's height
    for i, angle in enumerate(angles):
        q = _quaternion(a, math.radians(angle))
        g_offset = _rotate(q, com)
        y, f = _float_height(lambda h: poses.at(np.array([0.0, h, 0.0]) - g_offset, q), weight, rho_g, y, 0.25 * size, 1e-12)
        gz[i] = -float(np.dot(f.torque, a)) / weight
    return GZCurve(heel_deg=angles, gz=gz)


_Floats = Union[float, npt.NDArray[np.float64]]


@dataclass(frozen=True)
class Hydrostatics:
    """Upright hydrostatic particulars (see :func:`hydrostatics`): floats at one draft, or
    arrays with a leading axis of drafts when ``draft`` is an array."""

    draft: _Floats
    """Depth of the lowest point below the water, m."""
    displaced_volume: _Floats
    """m^3."""
    center_of_buoyancy: npt.NDArray[np.float64]
    """Body frame, m, ``(3,)`` (or ``(n, 3)``)."""
    kb: _Floats
    """Height of the centre of buoyancy above the lowest point (keel), m."""
    waterplane_area: _Floats
    """m^2."""
    waterplane_centroid: npt.NDArray[np.float64]
    """(x, z) of the waterplane's centroid, body frame, m, ``(2,)`` (or ``(n, 2)``)."""
    bm_transverse: _Floats
    """Transverse metacentric radius I_x / V about the waterplane centroid (heel about x), m."""
    bm_longitudinal: _Floats
    """Longitudinal metacentric radius I_z / V (trim about z), m."""
    gm_transverse: Optional[_Floats] = None
    """Transverse metacentric height ``KB + BM - KG``, m, given ``center_of_gravity``."""
    gm_longitudinal: Optional[_Floats] = None
    """Longitudinal metacentric height, m, given ``center_of_gravity``."""
    stiffness: Optional[npt.NDArray[np.float64]] = None
    """The 6 x 6 hydrostatic stiffness (N/m, N, N m/rad), given ``center_of_gravity``, in
    capytaine's convention: its axes (x forward, y = -z of hull's, z = hull's y, up), degrees of
    freedom surge, sway, heave, roll, pitch, yaw, rotations about the centre of gravity (as
    ``FloatingBody.compute_hydrostatic_stiffness`` with ``rotation_center`` at the centre of
    mass), ``(6, 6)`` (or ``(n, 6, 6)``)."""


def _particulars(
    hull: Hull, draft: float, water: FlatWater, gravity_center: Optional[npt.NDArray[np.float64]]
) -> dict[str, Any]:
    keel = float(hull.bounds[0][1])
    position = np.array([0.0, water.level - draft - keel, 0.0])
    f = compute(hull, water, position, (0.0, 0.0, 0.0, 1.0), params=_HYDROSTATICS, keep_pieces=True)
    # Moments about the body's origin, then about the waterplane's centroid.
    w = _Waterplane(*f._waterplane_moments(0.0, 0.0))
    if w.a == 0.0:
        raise ArgumentError(f"draft: the hull does not cut the water at a draft of {draft} m")
    cx, cz = w.sx / w.a, w.sz / w.a
    ixx = w.izz - w.a * cz * cz  # heel about x: the second moment in z
    izz = w.ixx - w.a * cx * cx
    volume = f.displaced_volume
    b = f.center_of_buoyancy - position
    out: dict[str, Any] = dict(
        draft=draft,
        displaced_volume=volume,
        center_of_buoyancy=b,
        kb=float(b[1] - keel),
        waterplane_area=w.a,
        waterplane_centroid=np.array([cx, cz]),
        bm_transverse=ixx / volume,
        bm_longitudinal=izz / volume,
    )
    if gravity_center is not None:
        gx, gy, gz = (float(c) for c in gravity_center)
        out["gm_transverse"] = float(b[1] - gy) + ixx / volume
        out["gm_longitudinal"] = float(b[1] - gy) + izz / volume
        # The waterplane about the centre of gravity (hull's axes), then capytaine's entries.
        g = _Waterplane(*f._waterplane_moments(gx, gz))
        rho_g = water.density * water.gravity
        bg = b - np.array([gx, gy, gz])
        k = np.zeros((6, 6))
        k[2, 2] = g.a
        k[2, 3] = k[3, 2] = -g.sz  # ∫ y_c dA, y_c = -z
        k[2, 4] = k[4, 2] = -g.sx
        k[3, 3] = g.izz + volume * bg[1]
        k[3, 4] = k[4, 3] = g.ixz  # -∫ x_c y_c dA
        k[3, 5] = -volume * bg[0]
        k[4, 4] = g.ixx + volume * bg[1]
        k[4, 5] = volume * bg[2]  # -V (y_B - y_G) in capytaine's axes
        out["stiffness"] = rho_g * k
    return out


def hydrostatics(
    hull: Hull,
    draft: Union[float, Sequence[float], npt.NDArray[np.floating[Any]]],
    water: Optional[FlatWater] = None,
    *,
    center_of_gravity: Optional[Vec3] = None,
) -> Hydrostatics:
    """Displaced volume, centre of buoyancy, waterplane area and centroid and the metacentric
    radii of ``hull`` floating upright with its lowest point ``draft`` metres below flat water;
    with ``center_of_gravity`` (body frame, m) the metacentric heights and the 6 x 6
    hydrostatic stiffness too (see :class:`Hydrostatics`). ``draft`` may be an array: every
    field then has a leading axis of drafts.

    The waterplane comes from the waterline loops (Green's theorem for its area, centroid and
    second moments), which the cutting closes exactly on a closed hull.
    """
    hull = _check_hull(hull)
    water = FlatWater() if water is None else water
    if not isinstance(water, FlatWater):
        raise ArgumentError("water: hydrostatic particulars are defined in flat water")
    drafts = _reals(draft, "draft")
    if drafts.ndim > 1 or drafts.size == 0:
        raise ArgumentError(f"draft: expected a draft or a 1-D array of them, got shape {drafts.shape}")
    g = None if center_of_gravity is None else _vector(center_of_gravity, "center_of_gravity")
    rows = [_particulars(hull, _positive(d, "draft"), water, g) for d in drafts.reshape(-1)]
    if drafts.ndim == 0:
        return Hydrostatics(**rows[0])
    return Hydrostatics(**{k: np.array([r[k] for r in rows]) for k in rows[0]})


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingExtraError(
            'plotting needs matplotlib: pip install "./crates/hull-py[plot]" (or pip install matplotlib)',
            name="matplotlib",
        ) from None
    return plt


def plot_gz(curve: GZCurve, ax: Any = None) -> Any:
    """Plots a GZ curve (matplotlib); returns the axes."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    ax.plot(curve.heel_deg, curve.gz, marker="o")
    ax.axhline(0.0, color="grey", linewidth=0.8)
    ax.set_xlabel("heel (deg)")
    ax.set_ylabel("GZ (m)")
    ax.set_title("Righting lever")
    return ax


def plot_time_series(result: RunResult, body: int = 0, ax: Any = None) -> Any:
    """Plots one body's height and speed over a run (matplotlib); returns the axes."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    t = result.time
    ax.plot(t, result.position[:, body, 1], label="height (m)")
    ax.plot(t, np.linalg.norm(result.linear_velocity[:, body, :], axis=1), label="speed (m/s)")
    ax.set_xlabel("time (s)")
    ax.legend()
    return ax
