"""The compiled core of hull (Rust: hull-core and hull-rapier). Import from ``hull``."""

import os
from typing import Any, Iterator, Literal, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "_rebuild_forces",
    "_rebuild_hull",
    "_rebuild_params",
    "_rebuild_water",
    "_rebuild_wrench",
    "FORCE_KINDS",
    "AiryWaves",
    "ArgumentError",
    "Batch",
    "BoatBatch",
    "Body",
    "FlatWater",
    "Forces",
    "GerstnerWaves",
    "HeightField",
    "Hull",
    "HullError",
    "HullWarning",
    "MeshError",
    "MeshFileNotFoundError",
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
    "natural_radiation",
]

_Array = npt.NDArray[np.float64]
_ArrayLike = Union[npt.ArrayLike, Sequence[float], Sequence[Sequence[float]]]

class HullError(Exception):
    """The root of every error hull raises."""

class MeshError(HullError):
    """An invalid hull mesh (the message names the triangle, vertex or edge)."""

class WaterError(HullError):
    """Invalid water parameters, or a query the water cannot answer."""

class ArgumentError(HullError):
    """An argument of the wrong shape, type or value (the message names it)."""

class StepError(HullError):
    """The solver refused a step (the message says why)."""

class RecordError(HullError):
    """A recording could not be written (the message says why)."""

class MeshFileNotFoundError(MeshError, FileNotFoundError):
    """``Hull.load`` on a path with no file: a ``MeshError`` (so a ``HullError``) and a ``FileNotFoundError``."""

class HullWarning(UserWarning):
    """A hull that is allowed but likely not what was meant: open, or taller than it is long (Z-up?)."""

_Up = Literal["y", "z", "Y", "Z"]

@final
class Hull:
    """A hull: ``(n, 3)`` vertices (m, body frame, Y up) and ``(m, 3)`` counter-clockwise triangles.

    Validated once: indices in range, finite coordinates, at least one triangle
    (``MeshError`` names the offender). float64 and float32 arrays are read in place. A mesh
    object in place of the arrays is an ``ArgumentError`` that points to
    :meth:`Hull.from_trimesh`.

    ``up``: the mesh's up axis. hull is Y-up; ``"z"`` turns a Z-up mesh (CAD and naval files:
    x forward, z up) by ``(x, y, z) -> (x, z, -y)``. Left out, the mesh is taken as Y-up and a
    hull taller than it is long warns (``HullWarning``); ``up="y"`` says it is meant.

    A closed mesh wound inside out is a ``MeshError`` (the water would push it down);
    ``fix_normals=True`` flips it (and, from trimesh, mends inconsistent winding with
    ``trimesh.repair.fix_normals``). An open mesh is kept, with a ``HullWarning``: game hulls
    are often open at the deck.
    """

    def __new__(
        cls, vertices: _ArrayLike, triangles: _ArrayLike, *, up: Optional[_Up] = None, fix_normals: bool = False
    ) -> "Hull": ...
    @staticmethod
    def wigley(length: float, beam: float, draft: float, freeboard: float, nx: int = 20, ny: int = 8) -> "Hull":
        """The Wigley hull (parabolic sections and waterlines), design waterline at y = 0."""
    @staticmethod
    def from_trimesh(mesh: Any, *, up: Optional[_Up] = None, fix_normals: bool = False) -> "Hull":
        """A hull from a ``trimesh.Trimesh`` (its ``vertices`` and ``faces``); ``up`` and ``fix_normals`` as for ``Hull``."""
    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"], *, up: Optional[_Up] = None, fix_normals: bool = False) -> "Hull":
        """A hull from an STL, OBJ, PLY or other mesh file, read with trimesh (``hull[mesh]``);
        ``MeshFileNotFoundError`` (a ``FileNotFoundError``) when there is no file."""
    @property
    def vertices(self) -> _Array:
        """Vertices, ``(n, 3)`` float64, m."""
    @property
    def triangles(self) -> npt.NDArray[np.int64]:
        """Triangles, ``(m, 3)`` int64."""
    @property
    def volume(self) -> float:
        """Enclosed volume (signed; positive for a closed outward hull), m^3."""
    @property
    def center_mass(self) -> _Array:
        """Centre of the enclosed volume, ``(3,)``, m (trimesh's ``center_mass``): the default centre of mass."""
    @property
    def centroid(self) -> _Array:
        """Area-weighted centroid of the surface, ``(3,)``, m (trimesh's ``centroid``), not of the volume."""
    @property
    def area(self) -> float:
        """Surface area, m^2."""
    @property
    def bounds(self) -> _Array:
        """Bounding box ``[min, max]``, ``(2, 3)``, m."""
    @property
    def is_closed(self) -> bool:
        """Every edge shared by exactly two triangles traversing it in opposite directions."""
    @property
    def is_outward(self) -> bool:
        """Closed and facing outward (positive volume)."""
    @property
    def degenerate_triangles(self) -> int:
        """Number of zero-area triangles (kept; they carry no pressure)."""
    def check(self) -> None:
        """Raises ``MeshError`` naming the first open or badly wound edge, or an inward hull."""
    def inertia(self, mass: float) -> _Array:
        """Inertia tensor about the centroid of the hull filled uniformly with ``mass`` kg, ``(3, 3)``."""

@final
class FlatWater:
    """Still water at ``level`` (m), of ``density`` (kg/m^3), with an optional uniform ``current`` (m/s),
    under ``gravity`` (m/s^2, which the analysis helpers weigh bodies with)."""

    def __new__(
        cls, level: float = 0.0, density: float = 1025.0, *, current: Optional[_ArrayLike] = None, gravity: float = 9.81
    ) -> "FlatWater": ...
    @property
    def level(self) -> float:
        """Height of the surface, m."""
    def height(self, x: _ArrayLike, z: _ArrayLike, t: float = 0.0) -> Any:
        """The surface elevation eta(x, z, t), m, vectorised over arrays."""
    def velocity(self, point: _ArrayLike, t: float = 0.0) -> _Array:
        """The water's velocity at a world point (current plus orbital), m/s."""
    @property
    def density(self) -> float:
        """Water density, kg/m^3."""
    @property
    def gravity(self) -> float:
        """Gravitational acceleration, m/s^2 (the analysis helpers weigh bodies with it)."""
    @property
    def current(self) -> _Array:
        """Uniform current, world frame, m/s."""

@final
class AiryWaves:
    """A sum of linear (Airy) waves: per component amplitude (m), wavelength (m), direction of travel
    (rad from +X towards +Z) and phase (rad); ``depth`` None for deep water. ``pressure="linear"``
    (the default) is linear theory's incident-wave pressure, decaying with depth; ``"surface"``
    is hydrostatic under the local surface at every depth."""

    def __new__(
        cls,
        amplitudes: _ArrayLike,
        wavelengths: _ArrayLike,
        directions: Optional[_ArrayLike] = None,
        phases: Optional[_ArrayLike] = None,
        *,
        depth: Optional[float] = None,
        mean_level: float = 0.0,
        density: float = 1025.0,
        current: Optional[_ArrayLike] = None,
        gravity: float = 9.81,
        pressure: Literal["linear", "surface"] = "linear",
        sampling: Literal["grid", "direct"] = "grid",
    ) -> "AiryWaves": ...
    def height(self, x: _ArrayLike, z: _ArrayLike, t: float = 0.0) -> Any:
        """The surface elevation eta(x, z, t), m, vectorised over arrays."""
    def velocity(self, point: _ArrayLike, t: float = 0.0) -> _Array:
        """The water's velocity at a world point (current plus orbital), m/s."""
    @property
    def density(self) -> float:
        """Water density, kg/m^3."""
    @property
    def gravity(self) -> float:
        """Gravitational acceleration, m/s^2 (the analysis helpers weigh bodies with it)."""
    @property
    def current(self) -> _Array:
        """Uniform current, world frame, m/s."""
    @property
    def pressure(self) -> str:
        """The pressure model: "linear" (linear theory's incident-wave pressure, decaying with depth)
        or "surface" (hydrostatic under the local surface, Kerner's)."""
    @property
    def sampling(self) -> str:
        """How the step evaluates the waves: "grid" (sampled once per step on a grid around the body,
        forces within 1 % of the direct sums; the default) or "direct" (every component at every vertex)."""

@final
class GerstnerWaves:
    """Trochoidal waves (deep water) with horizontal amplitude ``steepness`` times the vertical one."""

    def __new__(
        cls,
        amplitudes: _ArrayLike,
        wavelengths: _ArrayLike,
        directions: Optional[_ArrayLike] = None,
        phases: Optional[_ArrayLike] = None,
        *,
        steepness: float = 1.0,
        mean_level: float = 0.0,
        density: float = 1025.0,
        current: Optional[_ArrayLike] = None,
        gravity: float = 9.81,
        pressure: Literal["linear", "surface"] = "linear",
    ) -> "GerstnerWaves": ...
    def height(self, x: _ArrayLike, z: _ArrayLike, t: float = 0.0) -> Any:
        """The surface elevation eta(x, z, t), m, vectorised over arrays."""
    def velocity(self, point: _ArrayLike, t: float = 0.0) -> _Array:
        """The water's velocity at a world point (current plus orbital), m/s."""
    @property
    def density(self) -> float:
        """Water density, kg/m^3."""
    @property
    def gravity(self) -> float:
        """Gravitational acceleration, m/s^2 (the analysis helpers weigh bodies with it)."""
    @property
    def current(self) -> _Array:
        """Uniform current, world frame, m/s."""
    @property
    def pressure(self) -> str:
        """The pressure model: "linear" (linear theory's incident-wave pressure, decaying with depth)
        or "surface" (hydrostatic under the local surface, Kerner's)."""

@final
class Sea:
    """A sea state sampled from a spectrum into linear components, reproducibly from a seed."""

    @staticmethod
    def jonswap(
        hs: float,
        tp: float,
        gamma: float = 3.3,
        direction: float = 0.0,
        spreading: Optional[float] = None,
        components: int = 32,
        seed: int = 0,
        *,
        depth: Optional[float] = None,
        density: float = 1025.0,
        current: Optional[_ArrayLike] = None,
        gravity: float = 9.81,
        pressure: Literal["linear", "surface"] = "linear",
        sampling: Literal["grid", "direct"] = "grid",
    ) -> "Sea":
        """A JONSWAP sea: significant height ``hs`` (m), peak period ``tp`` (s), peak enhancement ``gamma``,
        mean ``direction`` of travel (rad from +X towards +Z), ``spreading`` (the cos-2s exponent, None for
        long-crested); ``depth`` (m, None: deep water) gives the dispersion omega^2 = g k tanh(k d)."""
    @staticmethod
    def pierson_moskowitz(
        hs: float,
        tp: float,
        direction: float = 0.0,
        spreading: Optional[float] = None,
        components: int = 32,
        seed: int = 0,
        *,
        depth: Optional[float] = None,
        density: float = 1025.0,
        current: Optional[_ArrayLike] = None,
        gravity: float = 9.81,
        pressure: Literal["linear", "surface"] = "linear",
        sampling: Literal["grid", "direct"] = "grid",
    ) -> "Sea":
        """A fully developed Pierson-Moskowitz sea."""
    @property
    def components(self) -> _Array:
        """``(n, 4)``: amplitude (m), wavenumber (rad/m), direction (rad), phase (rad)."""
    def height(self, x: _ArrayLike, z: _ArrayLike, t: float = 0.0) -> Any:
        """The surface elevation eta(x, z, t), m, vectorised over arrays."""
    def velocity(self, point: _ArrayLike, t: float = 0.0) -> _Array:
        """The water's velocity at a world point (current plus orbital), m/s."""
    @property
    def density(self) -> float:
        """Water density, kg/m^3."""
    @property
    def gravity(self) -> float:
        """Gravitational acceleration, m/s^2 (the analysis helpers weigh bodies with it)."""
    @property
    def current(self) -> _Array:
        """Uniform current, world frame, m/s."""
    @property
    def pressure(self) -> str:
        """The pressure model: "linear" (linear theory's incident-wave pressure, decaying with depth)
        or "surface" (hydrostatic under the local surface, Kerner's)."""
    @property
    def sampling(self) -> str:
        """How the step evaluates the waves: "grid" (sampled once per step on a grid around the body,
        forces within 1 % of the direct sums; the default) or "direct" (every component at every vertex)."""
    @property
    def depth(self) -> Optional[float]:
        """The water depth below the mean level, m (None: deep water)."""

@final
class HeightField:
    """A caller-filled grid: ``heights[i, j]`` at ``(x0 + i*spacing, z0 + j*spacing)``; outside it a
    query is an error (``edge="error"``) or takes the nearest edge height (``edge="clamp"``).
    ``velocities`` ``(nx, nz, 3)`` m/s moves the water under it (drag and slamming act relative to
    it; a point under water gets the velocity of the surface above it); None: still water.
    Its pressure is hydrostatic under the local surface (a grid knows no wave components)."""

    def __new__(
        cls,
        heights: _ArrayLike,
        origin: _ArrayLike,
        spacing: float,
        *,
        velocities: Optional[_ArrayLike] = None,
        edge: str = "error",
        density: float = 1025.0,
        current: Optional[_ArrayLike] = None,
    ) -> "HeightField": ...
    def height(self, x: _ArrayLike, z: _ArrayLike, t: float = 0.0) -> Any:
        """The surface elevation eta(x, z, t), m, vectorised over arrays."""
    def velocity(self, point: _ArrayLike, t: float = 0.0) -> _Array:
        """The water's velocity at a world point (the grid's plus the current), m/s."""
    @property
    def heights(self) -> _Array:
        """``(nx, nz)`` node heights, m."""
    @property
    def velocities(self) -> Optional[_Array]:
        """``(nx, nz, 3)`` node velocities, m/s, or None."""
    @property
    def origin(self) -> tuple[float, float]:
        """``(x0, z0)``, m."""
    @property
    def density(self) -> float:
        """Water density, kg/m^3."""
    @property
    def gravity(self) -> float:
        """Gravitational acceleration, m/s^2 (the analysis helpers weigh bodies with it)."""
    @property
    def current(self) -> _Array:
        """Uniform current, world frame, m/s."""

_Water = Union[FlatWater, AiryWaves, GerstnerWaves, Sea, HeightField]
_Term = Union[None, bool, dict[str, float]]

FORCE_KINDS: tuple[str, ...]
"""The kinds of force, in the order of ``Forces.breakdown``: ``"hydrostatic"`` and the
hydrodynamic terms ``Params`` takes."""

@final
class Params:
    """Which hydrodynamic forces act. One keyword per hydrodynamic kind of
    ``FORCE_KINDS`` (every kind but ``"hydrostatic"``), each taking None/False (off), True
    (the documented defaults) or a dict of coefficients by name. Not given: on with
    defaults, except damping (off). An unknown keyword or coefficient is an
    ``ArgumentError`` that lists the valid ones."""

    def __new__(
        cls,
        *,
        damping: _Term = ...,
        viscous: _Term = ...,
        pressure_drag: _Term = ...,
        suction: _Term = ...,
        slamming: _Term = ...,
        air: _Term = ...,
        radiation: _Term = ...,
    ) -> "Params": ...
    @staticmethod
    def hydrostatics_only() -> "Params":
        """Every hydrodynamic term off."""
    @property
    def enabled(self) -> list[str]:
        """The names of the terms that are on."""
    @property
    def coefficients(self) -> dict[str, dict[str, float]]:
        """The coefficients of each term that is on, by name."""

@final
class Wrench:
    """A force (N) and a torque about the centre of mass (N m), world frame."""

    @property
    def force(self) -> _Array: ...
    @property
    def torque(self) -> _Array: ...

@final
class Forces:
    """The result of one step. From ``compute``/``Solver.compute`` the submerged pieces are
    computed (again, on the same inputs, unless ``keep_pieces=True`` kept them) and turned to
    arrays when ``submerged_triangles``, ``submerged_depths``, ``waterline``,
    ``displaced_volume`` or ``center_of_buoyancy`` is first read: a loop reading the forces
    alone does not pay for them. They are this pose's whatever is computed after."""

    @property
    def force(self) -> _Array:
        """Total force, world frame, N, ``(3,)``."""
    @property
    def torque(self) -> _Array:
        """Total torque about the centre of mass, N m, ``(3,)``."""
    @property
    def breakdown(self) -> dict[str, Wrench]:
        """Per kind, keyed by the names of ``FORCE_KINDS``, in that order."""
    @property
    def wetted_area(self) -> float:
        """m^2."""
    @property
    def waterline_length(self) -> float:
        """Total length of the waterline curves, m."""
    @property
    def displaced_volume(self) -> float:
        """m^3 (flat water): from the pieces, or without them ``F_y / (rho g)`` of the
        hydrostatic force, the same sum."""
    @property
    def center_of_buoyancy(self) -> _Array:
        """World, m (flat water). Needs the pieces: ``StepError`` for a body that keeps
        none (``Body.keep_pieces``)."""
    @property
    def center_of_mass(self) -> _Array:
        """World, m."""
    @property
    def submerged_triangles(self) -> _Array:
        """``(k, 3, 3)``, world, m. ``StepError`` for a body that keeps no pieces."""
    @property
    def submerged_depths(self) -> _Array:
        """``(k, 3)`` corner depths, m. ``StepError`` for a body that keeps no pieces."""
    @property
    def waterline(self) -> _Array:
        """``(s, 2, 3)`` segments, world, m. ``StepError`` for a body that keeps no pieces."""
    def _waterplane_moments(self, x0: float, z0: float) -> tuple[float, float, float, float, float, float]:
        """The waterplane's ``(A, Sx, Sz, Ixx, Izz, Ixz)`` about ``(x0, z0)``, m^2 to m^4 (for the analysis)."""

@final
class Batch:
    """``Solver.compute_batch``'s result; unpacks as ``force, torque``."""

    @property
    def force(self) -> _Array:
        """Forces, world frame, N, ``(N, 3)``."""
    @property
    def torque(self) -> _Array:
        """Torques about the centre of mass, world frame, N m, ``(N, 3)``."""
    def __len__(self) -> int: ...
    def __getitem__(self, key: int, /) -> _Array: ...
    def __iter__(self) -> Iterator[_Array]: ...

@final
class Solver:
    """Preallocated buffers for repeated steps of one hull (and its slamming history)."""

    def __new__(cls, hull: Hull) -> "Solver": ...
    def compute(
        self,
        water: _Water,
        position: _ArrayLike,
        rotation: _ArrayLike,
        *,
        linear_velocity: Optional[_ArrayLike] = None,
        angular_velocity: Optional[_ArrayLike] = None,
        center_of_mass: Optional[_ArrayLike] = None,
        time: float = 0.0,
        params: Optional[Params] = None,
        dt: Optional[float] = None,
        mass: Optional[float] = None,
        keep_pieces: bool = False,
    ) -> Forces:
        """The forces at one pose (see ``compute``); slamming acts when ``dt`` is given. About a
        pose of ``compute_batch`` on one thread: the submerged pieces are computed again, on the
        same inputs, when first read; ``keep_pieces=True`` keeps them in the step instead (about
        1.3x the step), for a caller that reads them every time."""
    def compute_batch(
        self,
        water: _Water,
        positions: _ArrayLike,
        rotations: _ArrayLike,
        *,
        linear_velocities: Optional[_ArrayLike] = None,
        angular_velocities: Optional[_ArrayLike] = None,
        center_of_mass: Optional[_ArrayLike] = None,
        time: float = 0.0,
        params: Optional[Params] = None,
        threads: Optional[int] = None,
    ) -> "Batch":
        """Forces and torques ``(N, 3)`` at ``(N, 3)`` positions and ``(N, 4)`` or ``(N, 3, 3)`` rotations,
        spread over ``threads`` threads (default: every core), without the GIL; the same bits
        whatever the count."""
    @property
    def hull(self) -> Hull: ...
    def reset_history(self) -> None:
        """Forgets the slamming history."""

def natural_radiation(
    hull: Hull, mass: float, center_of_mass: _ArrayLike, inertia: _ArrayLike, water: _Water
) -> dict[str, Any]:
    """hull's boundary-element radiation coefficients (see ``hull.natural_radiation``)."""

def compute(
    hull: Hull,
    water: _Water,
    position: _ArrayLike,
    rotation: _ArrayLike,
    *,
    linear_velocity: Optional[_ArrayLike] = None,
    angular_velocity: Optional[_ArrayLike] = None,
    center_of_mass: Optional[_ArrayLike] = None,
    time: float = 0.0,
    params: Optional[Params] = None,
    keep_pieces: bool = False,
) -> Forces:
    """The forces on ``hull`` in ``water`` at one pose: ``position`` (m) and ``rotation`` (a
    scalar-last unit quaternion or a 3x3 matrix) map the body frame to the world;
    ``center_of_mass`` is in the body frame (default: the centre of its volume, ``hull.center_mass``). Runs on buffers
    the hull keeps between calls, so a call costs about what ``Solver.compute`` does;
    ``keep_pieces`` as there."""

@final
class Body:
    """A body of a ``World``. Setting ``position`` or ``rotation`` teleports it."""

    position: _Array
    rotation: _Array
    linear_velocity: _Array
    angular_velocity: _Array
    keep_pieces: bool
    """Whether the steps keep the submerged triangles and waterline (default ``True`` in
    Python); ``False`` gives the same forces, bit for bit, faster, without them."""
    @property
    def radiation(self) -> Optional[tuple[_Array, _Array]]:
        """``(added_mass, radiation_damping)``, each (6, 6), or None."""
    @property
    def radiation_error(self) -> Optional[str]:
        """Why the body got no radiation coefficients of hull's own, or None."""
    @property
    def mass(self) -> float: ...
    @property
    def forces(self) -> Forces:
        """The forces of the last step (water and propulsion)."""
    def add_thruster(self, position: _ArrayLike, direction: _ArrayLike, max_force: float) -> int:
        """An engine at ``position`` pushing along ``direction`` (body frame, non-zero) with up
        to ``max_force`` N (≥ 0), acting only under water; returns its index."""
    def set_throttle(self, index: int, throttle: float) -> None:
        """Throttle in ``[-1, 1]`` (full astern to full ahead); outside it is an ``ArgumentError``."""
    def add_rudder(self, position: _ArrayLike, area: float, *, aspect_ratio: float = 1.5, stall_angle: float = 0.35) -> int:
        """A rudder of ``area`` m^2 stalling beyond ``stall_angle`` (rad); returns its index."""
    def set_rudder_angle(self, index: int, angle: float) -> None:
        """Rudder angle, rad, about the body's +Y axis, within ±π/2 (``ArgumentError`` beyond:
        most often an angle in degrees)."""

@final
class RunResult:
    """The time series of ``World.run``."""

    @property
    def time(self) -> _Array: ...
    @property
    def position(self) -> _Array: ...
    @property
    def rotation(self) -> _Array: ...
    @property
    def linear_velocity(self) -> _Array: ...
    @property
    def angular_velocity(self) -> _Array: ...
    @property
    def force(self) -> _Array: ...
    @property
    def torque(self) -> _Array: ...

@final
class World:
    """A rapier3d world with water (hull-rapier): bodies float, collide and can be driven.

    rapier steps in f32: ``dt`` must be normal there (about 1.2e-38 to 3.4e38 s), and
    positions, velocities, gravity and the seabed within ±3.4e38; anything else is an
    ``ArgumentError`` naming the argument."""

    def __new__(
        cls,
        gravity: Optional[_ArrayLike] = None,
        dt: float = 1.0 / 60.0,
        water: Optional[_Water] = None,
        seabed: Optional[float] = None,
    ) -> "World": ...
    def add_body(
        self,
        hull: Hull,
        mass: float,
        *,
        center_of_mass: Optional[_ArrayLike] = None,
        inertia: Optional[_ArrayLike] = None,
        position: Optional[_ArrayLike] = None,
        rotation: Optional[_ArrayLike] = None,
        linear_damping: float = 0.0,
        angular_damping: float = 0.0,
        params: Optional[Params] = None,
        added_mass: Optional[_ArrayLike] = None,
        radiation_damping: Optional[_ArrayLike] = None,
        radiation: bool = True,
    ) -> Body:
        """Adds a dynamic body floating on ``hull``; ``added_mass`` and
        ``radiation_damping`` are its (6, 6) radiation coefficients (body frame, about the
        centre of mass); without them hull computes its own (``natural_radiation``), unless
        ``radiation`` is False."""
    def step(self, n: int = 1) -> None: ...
    def run(
        self,
        seconds: float,
        *,
        progress: bool = False,
        record: Optional[Union[str, "os.PathLike[str]"]] = None,
        record_every: int = 1,
        record_water: bool = True,
        compress: Union[bool, Literal["lz4", "zstd", "none"], None] = None,
        record_rates: Optional[dict[str, int]] = None,
        live: Union[bool, int, None] = None,
        realtime: Optional[bool] = None,
    ) -> RunResult:
        """Runs for ``seconds`` (> 0; ``step(n)`` for whole steps); returns every body's time
        series. ``progress=True``: tqdm's bar on a terminal (``hull[progress]``), else plain
        lines with the wall-time ETA. ``record``: an MCAP file for Foxglove, written every
        ``record_every``-th step (water patch unless ``record_water`` is false; chunks uncompressed,
        the cheapest to write, or ``compress=True``/``"lz4"`` for files 2.4× smaller, ``"zstd"``
        for the smallest), finished even when the run
        stops on an error;
        ``record_rates`` writes the heavy topics only every n-th recorded step (by default
        ``{"/hull/wetted": 6, "/water/surface": 6, "/hull/forces": 2}``; 1 for every step). ``live``: True
        (port 8765) or a port streams the same topics to the Foxglove app during the run (a
        world ``serve``d streams every run); ``realtime`` paces the run to the wall clock, on
        by default when live."""
    def serve(self, port: int = 8765, *, host: str = "127.0.0.1") -> str:
        """Serves the live view until ``stop_serving``: every run streams to the Foxglove app
        connected to the returned ``ws://host:port`` (also written to ``sys.stderr``); port 0
        picks a free one."""
    def stop_serving(self) -> None: ...
    @property
    def live_url(self) -> Optional[str]:
        """``ws://host:port`` of the live view ``serve`` started, or None."""
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def water(self) -> _Water:
        """The water; assign another to change it from the next step."""
    @water.setter
    def water(self, water: _Water) -> None: ...
    def update_height_field(
        self,
        heights: _ArrayLike,
        *,
        origin: Optional[_ArrayLike] = None,
        velocities: Optional[_ArrayLike] = None,
    ) -> None:
        """Refills (and moves, with ``origin``) the world's HeightField in place between steps."""
    @property
    def bodies(self) -> list[Body]: ...

@final
class BoatBatch:
    """``n`` independent boats of one design, each alone in a world of its own (its own water
    and clock, no collisions), stepped together in one call on a thread pool with the GIL
    released: the engine of ``hull.envs.BoatVectorEnv``. Each boat is built and stepped as
    ``World.add_body`` and ``World.step`` do, so it follows the same trajectory; the threads
    change no bit.

    The body arguments are ``World.add_body``'s. ``thrusters``: ``(position, direction,
    max_force)`` each (body frame, m; N); ``rudders``: ``(position, area)`` each (m, m²;
    aspect ratio 1.5, stall at 0.35 rad). ``gravity`` (m/s², along -Y; below 3.4e38, as f32
    holds it) and ``water`` (every boat's, until ``reset`` gives another) as for ``World``;
    ``threads`` defaults to the cores. Boats start at rest at the origin, upright."""

    def __new__(
        cls,
        hull: Hull,
        mass: float,
        n: int,
        *,
        dt: float = 1.0 / 60.0,
        water: Optional[_Water] = None,
        gravity: float = 9.81,
        center_of_mass: Optional[_ArrayLike] = None,
        inertia: Optional[_ArrayLike] = None,
        linear_damping: float = 0.0,
        angular_damping: float = 0.0,
        params: Optional[Params] = None,
        added_mass: Optional[_ArrayLike] = None,
        radiation_damping: Optional[_ArrayLike] = None,
        radiation: bool = True,
        thrusters: Optional[Sequence[tuple[_ArrayLike, _ArrayLike, float]]] = None,
        rudders: Optional[Sequence[tuple[_ArrayLike, float]]] = None,
        threads: Optional[int] = None,
    ) -> "BoatBatch": ...
    def reset(
        self,
        index: int,
        *,
        water: Optional[_Water] = None,
        position: Optional[_ArrayLike] = None,
        rotation: Optional[_ArrayLike] = None,
        linear_velocity: Optional[_ArrayLike] = None,
        angular_velocity: Optional[_ArrayLike] = None,
    ) -> None:
        """Boat ``index`` anew at ``position`` and ``rotation`` (with the velocities given, else at
        rest), in ``water`` (its own kept if None), its clock at 0 and no history."""
    def step(
        self,
        actions: _ArrayLike,
        steps: int = 1,
        *,
        out: Optional[_Array] = None,
        active: Optional[npt.NDArray[np.bool_]] = None,
    ) -> _Array:
        """Sets the controls from ``actions`` ``(n, controls)`` (a row per boat: throttles in
        [-1, 1], then rudder angles in rad within ±pi/2; out of range is an ``ArgumentError``
        naming the entry), takes ``steps`` steps of ``dt`` and returns ``state``. ``out``: a
        C-contiguous float64 ``(n, 13)`` array to write into; ``active``: a bool ``(n,)`` mask
        of the boats to step (the others keep their state and clock)."""
    def state(self, *, out: Optional[_Array] = None) -> _Array:
        """``(n, 13)``: position (m), rotation ``(x, y, z, w)``, linear velocity (m/s) and
        angular velocity (rad/s) of each boat, world frame."""
    @property
    def time(self) -> _Array:
        """Each boat's simulated time since its last reset, s, ``(n,)``."""
    def water(self, index: int) -> _Water: ...
    def radiation(self, index: int) -> Optional[tuple[_Array, _Array]]:
        """Boat ``index``'s ``(added_mass, damping)`` ``(6, 6)``, or None."""
    @property
    def controls(self) -> int:
        """Controls per boat: throttles, then rudder angles."""
    @property
    def dt(self) -> float: ...
    @property
    def threads(self) -> int: ...
    def __len__(self) -> int: ...

# What pickles rebuild objects with (``__reduce__``); not for calling.
def _rebuild_water(state: Any) -> Any: ...
def _rebuild_hull(vertices: Any, triangles: Any) -> Hull: ...
def _rebuild_params(terms: Any) -> Params: ...
def _rebuild_wrench(force: Any, torque: Any) -> Wrench: ...
def _rebuild_forces(state: Any) -> Forces: ...
