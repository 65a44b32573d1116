"""Boat-control environments for reinforcement learning (gymnasium 1.x).

``BoatEnv`` is one boat with a thruster and a rudder in a seeded sea, steering through
waypoints; ``BoatVectorEnv`` steps ``num_envs`` of them in one Rust call (``hull.BoatBatch``),
on a thread pool with the GIL released. Both run the same code on the same numbers, so the
same seeds give the same trajectories, bit for bit, one env at a time or many at once.

Needs the ``envs`` extra (``pip install "hull[envs]"``: gymnasium; matplotlib for
``render_mode="rgb_array"``).

The task. Each episode draws, from the env's seed:

- a sea: flat with probability ``BoatConfig.flat_fraction``, else a JONSWAP sea of significant
  height uniform in ``BoatConfig.hs`` (m), peak period uniform in ``BoatConfig.tp`` (s) and a
  uniform direction (a new random phase seed each episode);
- a start at rest at the origin, upright at its equilibrium draft, with a uniform heading;
- ``BoatConfig.waypoints`` waypoints: the first ``waypoint_distance`` (m, uniform range) away
  in a uniform direction, each next one as far again from the last, turned by at most
  ``max_turn`` (rad) from the previous leg.

A waypoint is reached within ``waypoint_radius`` m. The reward per step is the metres of
progress towards the current waypoint (its distance before minus after), plus
``reach_bonus`` for each waypoint reached, minus ``capsize_penalty`` on a capsize. The
episode terminates when the last waypoint is reached or the boat capsizes (its deck tilted
more than ``capsize_angle`` rad from upright), and is truncated after ``max_episode_steps``.

Observations (float32, 14), body axes x forward, y up, z starboard:

====  ==========================================================================
0-2   position x, z (m, world) and heave y (m, the centre of mass)
3-5   roll (starboard down > 0), pitch (bow up > 0), heading (rad about +Y,
      0 along +X, counter-clockwise seen from above)
6-8   velocity in body axes: surge, heave, sway (m/s)
9-11  angular velocity in body axes: roll rate, yaw rate, pitch rate (rad/s)
12    bearing of the current waypoint relative to the heading (rad, in (-pi, pi];
      > 0: turn to port, that is a positive yaw rate)
13    distance to the current waypoint (m)
====  ==========================================================================

Actions (float32, 2): throttle in [-1, 1] (full astern to full ahead) and rudder angle in
rad within ``max_rudder_angle``; actions outside the box are clipped to it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, replace
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import BoatBatch, FlatWater, Hull, Sea, _multiply, _quaternion, equilibrium

try:
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - exercised only without the extra
    from . import MissingExtraError

    raise MissingExtraError('hull.envs needs gymnasium: pip install "hull[envs]"') from e

__all__ = ["ENV_ID", "BoatConfig", "BoatEnv", "BoatVectorEnv", "HeadingSpeedPID", "default_hull"]

OBSERVATION_SIZE = 14


def default_hull() -> Hull:
    """The envs' default hull: a Wigley hull 5 m long, 1.4 m wide, 0.4 m draft and 0.5 m
    freeboard, of 998 triangles."""
    return Hull.wigley(5.0, 1.4, 0.4, 0.5, nx=20, ny=8)


@dataclass(frozen=True)
class BoatConfig:
    """The boat, its seas and its task. Every field has a sensible default: a 5 m launch
    (1.27 t) with a 0.6 kN thruster (about 3 m/s) and a 0.25 m² rudder (a turning circle
    of about 14 m radius), 10 Hz control over a physics step of 1/30 s, flat to moderate
    seas, three waypoints 30-50 m apart in 90 s.

    Pickles (with its hull), so that it can be sent to other processes (Ray actors).
    """

    #: The hull (body frame, x forward, y up, z starboard); None: :func:`default_hull`.
    hull: Optional[Hull] = None
    #: kg; None: the hull's displacement at its design waterline (y = 0).
    mass: Optional[float] = None
    #: Body frame, m.
    center_of_mass: tuple[float, float, float] = (0.0, -0.12, 0.0)
    #: Thruster position (body frame, m), pushing along +x.
    thruster_position: tuple[float, float, float] = (-2.3, -0.25, 0.0)
    #: Thrust at full throttle, N.
    max_thrust: float = 600.0
    #: Rudder position (body frame, m) and area (m²).
    rudder_position: tuple[float, float, float] = (-2.55, -0.2, 0.0)
    rudder_area: float = 0.25
    #: The rudder's range, rad (within pi/2).
    max_rudder_angle: float = 0.6
    #: Physics step, s, and physics steps per action (control period dt * frame_skip).
    dt: float = 1.0 / 30.0
    frame_skip: int = 3
    max_episode_steps: int = 900
    #: Chance of flat water per episode; else a JONSWAP sea drawn from these ranges.
    flat_fraction: float = 0.25
    hs: tuple[float, float] = (0.25, 1.0)
    tp: tuple[float, float] = (3.0, 6.0)
    #: Components of each sea (fewer: cheaper steps, a coarser spectrum).
    sea_components: int = 16
    waypoints: int = 3
    waypoint_distance: tuple[float, float] = (30.0, 50.0)
    max_turn: float = math.pi / 2
    waypoint_radius: float = 5.0
    reach_bonus: float = 10.0
    capsize_angle: float = 1.0
    capsize_penalty: float = 50.0
    #: Added mass and wave damping from hull's own boundary-element solve (once per hull
    #: and loading in a process, a second or two for the default hull).
    radiation: bool = True

    def __post_init__(self) -> None:
        def check(ok: bool, message: str) -> None:
            if not ok:
                raise ValueError(f"BoatConfig.{message}")

        check(self.dt > 0 and math.isfinite(self.dt), f"dt: expected a positive time step, got {self.dt}")
        check(self.frame_skip >= 1, f"frame_skip: expected at least 1 physics step per action, got {self.frame_skip}")
        check(self.max_episode_steps >= 1, f"max_episode_steps: expected at least 1, got {self.max_episode_steps}")
        check(0 < self.max_rudder_angle <= math.pi / 2, f"max_rudder_angle: expected (0, pi/2] rad, got {self.max_rudder_angle}")
        check(self.max_thrust >= 0, f"max_thrust: expected N >= 0, got {self.max_thrust}")
        check(0.0 <= self.flat_fraction <= 1.0, f"flat_fraction: expected a probability, got {self.flat_fraction}")
        check(0.0 < self.hs[0] <= self.hs[1], f"hs: expected 0 < low <= high (m), got {self.hs}")
        check(0.0 < self.tp[0] <= self.tp[1], f"tp: expected 0 < low <= high (s), got {self.tp}")
        check(self.sea_components >= 1, f"sea_components: expected at least 1, got {self.sea_components}")
        check(self.waypoints >= 1, f"waypoints: expected at least 1, got {self.waypoints}")
        d = self.waypoint_distance
        check(0.0 < d[0] <= d[1], f"waypoint_distance: expected 0 < low <= high (m), got {d}")
        check(self.waypoint_radius > 0, f"waypoint_radius: expected a positive radius (m), got {self.waypoint_radius}")
        check(0 < self.capsize_angle < math.pi, f"capsize_angle: expected (0, pi) rad, got {self.capsize_angle}")

    @property
    def control_period(self) -> float:
        """Simulated seconds per env step, ``dt * frame_skip``."""
        return self.dt * self.frame_skip


@dataclass
class _Design:
    """What a config builds once: the hull, its mass and its resting pose."""

    hull: Hull
    mass: float
    position: npt.NDArray[np.float64]
    rotation: npt.NDArray[np.float64]


def _design(config: BoatConfig) -> _Design:
    boat = config.hull if config.hull is not None else default_hull()
    mass = config.mass
    if mass is None:
        from . import compute

        mass = compute(boat, FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)).force[1] / 9.81
    eq = equilibrium(boat, mass=mass, center_of_mass=config.center_of_mass)
    return _Design(boat, float(mass), np.asarray(eq.position, float), np.asarray(eq.rotation, float))


def _wrap(angle: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Angles into (-pi, pi]."""
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)


class _Task:
    """The task for ``n`` boats at once, on numpy arrays: what BoatEnv (n = 1) and
    BoatVectorEnv share, so that both give the same bits."""

    def __init__(self, config: BoatConfig, n: int, threads: Optional[int], keep_track: bool) -> None:
        self.config = config
        self.keep_track = keep_track
        self.design = _design(config)
        self.n = n
        self.batch = BoatBatch(
            self.design.hull,
            self.design.mass,
            n,
            dt=config.dt,
            center_of_mass=config.center_of_mass,
            radiation=config.radiation,
            thrusters=[(config.thruster_position, (1.0, 0.0, 0.0), config.max_thrust)],
            rudders=[(config.rudder_position, config.rudder_area)],
            threads=threads,
        )
        k = config.waypoints
        self.waypoints = np.zeros((n, k, 2))
        self.target = np.zeros(n, dtype=np.int64)
        self.distance = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)
        self.state = np.zeros((n, 13))
        self.track: list[list[tuple[float, float]]] = [[] for _ in range(n)]
        self.hs = np.zeros(n)
        self.low = np.array([-1.0, -config.max_rudder_angle], dtype=np.float32)
        self.high = np.array([1.0, config.max_rudder_angle], dtype=np.float32)

    def reset(self, i: int, rng: np.random.Generator) -> None:
        """Draws boat ``i``'s episode from ``rng`` and puts it at its start."""
        c = self.config
        if rng.random() < c.flat_fraction:
            water: Any = FlatWater()
            self.hs[i] = 0.0
        else:
            hs = rng.uniform(*c.hs)
            water = Sea.jonswap(
                hs,
                rng.uniform(*c.tp),
                direction=rng.uniform(-math.pi, math.pi),
                components=c.sea_components,
                seed=int(rng.integers(2**31)),
            )
            self.hs[i] = hs
        heading = rng.uniform(-math.pi, math.pi)
        leg = rng.uniform(-math.pi, math.pi)
        at = np.zeros(2)
        for k in range(c.waypoints):
            if k:
                leg += rng.uniform(-c.max_turn, c.max_turn)
            # (x, z) of a point at `leg` rad about +Y from +X: z = -sin.
            at = at + rng.uniform(*c.waypoint_distance) * np.array([math.cos(leg), -math.sin(leg)])
            self.waypoints[i, k] = at
        rotation = _multiply(_quaternion(np.array([0.0, 1.0, 0.0]), heading), self.design.rotation)
        self.batch.reset(i, water=water, position=self.design.position, rotation=rotation)
        self.target[i] = 0
        self.steps[i] = 0
        # The other rows are already the boats' states: the last step wrote them.
        self.batch.state(out=self.state)
        self.distance[i] = float(np.hypot(*(self.waypoints[i, 0] - self.state[i, [0, 2]])))
        self.track[i] = [(float(self.state[i, 0]), float(self.state[i, 2]))]

    def step(
        self, actions: npt.NDArray[Any], active: Optional[npt.NDArray[np.bool_]] = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
        """Steps the boats in ``active`` (default: all), the others stay as they are; returns
        rewards, terminations and truncations (zeros and False for the others)."""
        c = self.config
        on = np.ones(self.n, dtype=bool) if active is None else active
        a = np.clip(np.asarray(actions, dtype=np.float32).reshape(self.n, 2), self.low, self.high)
        self.batch.step(a, c.frame_skip, out=self.state, active=on)
        self.steps += on
        for i in np.flatnonzero(on) if self.keep_track else ():
            self.track[i].append((float(self.state[i, 0]), float(self.state[i, 2])))
        rows = np.arange(self.n)
        xz = self.state[:, [0, 2]]
        target = np.minimum(self.target, c.waypoints - 1)
        # Progress, and the waypoint reached this step (one at most in a step's metres).
        d = np.hypot(*(self.waypoints[rows, target] - xz).T)
        reached = on & (d <= c.waypoint_radius)
        reward = np.where(on, self.distance - d, 0.0) + np.where(reached, c.reach_bonus, 0.0)
        self.target = np.where(reached, self.target + 1, self.target)
        nxt = np.minimum(self.target, c.waypoints - 1)
        self.distance = np.where(reached, np.hypot(*(self.waypoints[rows, nxt] - xz).T), np.where(on, d, self.distance))
        capsized = on & (_tilt(self.state[:, 3:7]) > c.capsize_angle)
        reward -= np.where(capsized, c.capsize_penalty, 0.0)
        terminated = (on & (self.target >= c.waypoints)) | capsized
        truncated = on & ~terminated & (self.steps >= c.max_episode_steps)
        return reward, terminated, truncated

    def observe(self) -> npt.NDArray[np.float32]:
        """The observations of every boat, ``(n, 14)``."""
        s = self.state
        q = s[:, 3:7]
        forward, up, starboard = _axes(q)
        obs = np.empty((self.n, OBSERVATION_SIZE))
        obs[:, 0] = s[:, 0]
        obs[:, 1] = s[:, 2]
        obs[:, 2] = s[:, 1]
        obs[:, 3] = np.arctan2(-starboard[:, 1], up[:, 1])
        obs[:, 4] = np.arcsin(np.clip(forward[:, 1], -1.0, 1.0))
        heading = np.arctan2(-forward[:, 2], forward[:, 0])
        obs[:, 5] = heading
        for j, axis in enumerate((forward, up, starboard)):
            obs[:, 6 + j] = np.einsum("ij,ij->i", s[:, 7:10], axis)
            obs[:, 9 + j] = np.einsum("ij,ij->i", s[:, 10:13], axis)
        rows = np.arange(self.n)
        target = self.waypoints[rows, np.minimum(self.target, self.config.waypoints - 1)]
        delta = target - s[:, [0, 2]]
        obs[:, 12] = _wrap(np.arctan2(-delta[:, 1], delta[:, 0]) - heading)
        obs[:, 13] = np.hypot(delta[:, 0], delta[:, 1])
        return obs.astype(np.float32)

    def info(self, i: int) -> dict[str, Any]:
        return {
            "waypoint": int(self.target[i]),
            "time": float(self.steps[i] * self.config.control_period),
            "hs": float(self.hs[i]),
        }

    def render(self, i: int) -> npt.NDArray[np.uint8]:
        """A top view of boat ``i``: its outline, track and waypoints, as an RGB array."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(4.8, 4.8), dpi=100)
        canvas = FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        track = np.array(self.track[i])
        # Plotted as (x, -z): counter-clockwise seen from above, so a heading of +pi/2 points up.
        ax.plot(track[:, 0], -track[:, 1], color="0.5", lw=1)
        w = self.waypoints[i]
        ax.scatter(w[:, 0], -w[:, 1], c=["tab:green" if k < self.target[i] else "tab:red" for k in range(len(w))], zorder=3)
        for k, (x, z) in enumerate(w):
            ax.add_patch(_circle(x, -z, self.config.waypoint_radius))
        outline = _outline(self.design.hull)
        q = self.state[i, 3:7]
        forward, _, starboard = _axes(q[None, :])
        pts = self.state[i, [0, 2]] + outline[:, :1] * forward[0, [0, 2]] + outline[:, 1:] * starboard[0, [0, 2]]
        ax.fill(pts[:, 0], -pts[:, 1], color="tab:blue")
        everything = np.vstack([track, w, pts])
        lo, hi = everything.min(axis=0) - 6.0, everything.max(axis=0) + 6.0
        half = max(hi - lo) / 2
        mid = (lo + hi) / 2
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(-mid[1] - half, -mid[1] + half)
        ax.set_aspect("equal")
        ax.set_title(f"t = {self.steps[i] * self.config.control_period:.1f} s, Hs = {self.hs[i]:.2f} m", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("-z (m)")
        canvas.draw()  # type: ignore[no-untyped-call]
        frame: npt.NDArray[np.uint8] = np.asarray(canvas.buffer_rgba())[:, :, :3].copy()  # type: ignore[no-untyped-call]
        return frame


def _circle(x: float, y: float, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((x, y), r, fill=False, color="0.6", ls="--")


def _outline(boat: Hull) -> npt.NDArray[np.float64]:
    """The hull's plan outline (x, z), body frame: the extremes of z per x station."""
    v = np.asarray(boat.vertices)
    xs = np.unique(np.round(v[:, 0], 6))
    top = [v[np.isclose(v[:, 0], x), 2].max() for x in xs]
    bottom = [v[np.isclose(v[:, 0], x), 2].min() for x in xs]
    return np.array(list(zip(xs, top)) + list(zip(xs[::-1], bottom[::-1])))


def _axes(q: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The body's x (forward), y (up) and z (starboard) axes in the world, ``(n, 3)`` each,
    from ``(n, 4)`` quaternions ``(x, y, z, w)``."""
    x, y, z, w = q.T
    forward = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=1)
    up = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], axis=1)
    starboard = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
    return forward, up, starboard


def _tilt(q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The angle between the body's up axis and the world's, rad."""
    x, _, z, _ = q.T
    tilt: npt.NDArray[np.float64] = np.arccos(np.clip(1 - 2 * (x * x + z * z), -1.0, 1.0))
    return tilt


def _spaces(config: BoatConfig) -> tuple[spaces.Box, spaces.Box]:
    observation = spaces.Box(-np.inf, np.inf, shape=(OBSERVATION_SIZE,), dtype=np.float32)
    action = spaces.Box(
        np.array([-1.0, -config.max_rudder_angle], dtype=np.float32),
        np.array([1.0, config.max_rudder_angle], dtype=np.float32),
        dtype=np.float32,
    )
    return observation, action


class BoatEnv(gym.Env[npt.NDArray[np.float32], npt.NDArray[np.float32]]):
    """One boat steering through waypoints in a seeded sea (see the module's docstring for the
    task, the observations and the actions). ``config`` sets the boat and the task;
    ``render_mode="rgb_array"`` renders a top view (matplotlib).

    Pickles as its config and render mode: the copy is a new env, to be reset."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, config: Optional[BoatConfig] = None, render_mode: Optional[str] = None) -> None:
        self.config = config if config is not None else BoatConfig()
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.metadata = {**BoatEnv.metadata, "render_fps": round(1.0 / self.config.control_period)}
        self.observation_space, self.action_space = _spaces(self.config)  # type: ignore[assignment]
        self._task = _Task(self.config, 1, threads=1, keep_track=render_mode is not None)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        super().reset(seed=seed)
        self._task.reset(0, self.np_random)
        return self._task.observe()[0], self._task.info(0)

    def step(
        self, action: npt.NDArray[np.float32]
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        reward, terminated, truncated = self._task.step(np.asarray(action)[None, :])
        return self._task.observe()[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), self._task.info(0)

    def render(self) -> Optional[npt.NDArray[np.uint8]]:
        if self.render_mode != "rgb_array":
            return None
        return self._task.render(0)

    def __reduce__(self) -> tuple[Any, ...]:
        return (BoatEnv, (self.config, self.render_mode))


class BoatVectorEnv(VectorEnv[npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[Any]]):
    """``num_envs`` independent ``BoatEnv``s, stepped in one Rust call on ``threads`` threads
    (default: every core) with the GIL released. Autoreset is gymnasium's next-step mode: the
    step after an episode ends resets that env (its action is ignored) and returns its first
    observation with reward 0. ``reset(seed=s)`` seeds env ``i`` with ``s + i``, as
    ``gymnasium.vector.SyncVectorEnv`` does, so env ``i`` follows ``BoatEnv`` reset with
    ``s + i``, bit for bit. The info dict holds ``waypoint``, ``time`` and ``hs`` arrays.

    Observations are ``(num_envs, 14)`` float32, actions ``(num_envs, 2)``. Pickles as its
    arguments: the copy is a new env, to be reset."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        config: Optional[BoatConfig] = None,
        *,
        threads: Optional[int] = None,
        render_mode: Optional[str] = None,
    ) -> None:
        if int(num_envs) < 1:
            raise ValueError(f"num_envs: expected at least 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self.config = config if config is not None else BoatConfig()
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._threads = threads
        self.single_observation_space, self.single_action_space = _spaces(self.config)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._task = _Task(self.config, self.num_envs, threads=threads, keep_track=render_mode is not None)
        self._rngs = [np.random.default_rng() for _ in range(self.num_envs)]
        self._autoreset = np.zeros(self.num_envs, dtype=bool)

    def reset(
        self, *, seed: Union[int, Sequence[Optional[int]], None] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        if seed is None:
            seeds: list[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: expected {self.num_envs} seeds, got {len(seeds)}")
        from gymnasium.utils import seeding

        for i, s in enumerate(seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
            self._task.reset(i, self._rngs[i])
        self._autoreset[:] = False
        return self._task.observe(), self._infos()

    def step(
        self, actions: npt.NDArray[Any]
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_], dict[str, Any]]:
        # Next-step autoreset: the envs that ended last step start again instead of stepping.
        ended = self._autoreset
        for i in np.flatnonzero(ended):
            self._task.reset(int(i), self._rngs[i])
        reward, terminated, truncated = self._task.step(actions, ~ended)
        self._autoreset = terminated | truncated
        return self._task.observe(), reward, terminated, truncated, self._infos()

    def _infos(self) -> dict[str, Any]:
        t = self._task
        return {
            "waypoint": t.target.copy(),
            "time": t.steps * self.config.control_period,
            "hs": t.hs.copy(),
        }

    def render(self) -> Optional[tuple[npt.NDArray[np.uint8], ...]]:
        if self.render_mode != "rgb_array":
            return None
        return tuple(self._task.render(i) for i in range(self.num_envs))

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild_vector_env, (self.num_envs, self.config, self._threads, self.render_mode))


def _rebuild_vector_env(num_envs: int, config: BoatConfig, threads: Optional[int], render_mode: Optional[str]) -> BoatVectorEnv:
    return BoatVectorEnv(num_envs, config, threads=threads, render_mode=render_mode)


class HeadingSpeedPID:
    """A baseline controller: a PID on the heading error towards the waypoint (rudder) and a
    PI on the surge speed (throttle), with anti-windup. Works on one observation ``(14,)`` or a batch ``(n, 14)``; ``reset`` clears the
    integrators (of every env, or of those in ``mask``).

    ``control_period`` (s) is the env's ``config.control_period``."""

    def __init__(
        self,
        control_period: float,
        *,
        max_rudder_angle: float = 0.6,
        speed: float = 3.0,
        kp: float = 2.0,
        ki: float = 0.05,
        kd: float = 1.0,
        speed_kp: float = 0.8,
        speed_ki: float = 0.2,
    ) -> None:
        self.dt = control_period
        self.max_rudder_angle = max_rudder_angle
        self.speed = speed
        self.kp, self.ki, self.kd = kp, ki, kd
        self.speed_kp, self.speed_ki = speed_kp, speed_ki
        self._heading_i: npt.NDArray[np.float64] = np.zeros(0)
        self._speed_i: npt.NDArray[np.float64] = np.zeros(0)

    def reset(self, mask: Optional[npt.NDArray[np.bool_]] = None) -> None:
        if mask is None:
            self._heading_i = np.zeros(0)
            self._speed_i = np.zeros(0)
        elif self._heading_i.size:
            self._heading_i[mask] = 0.0
            self._speed_i[mask] = 0.0

    def __call__(self, obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        o = np.atleast_2d(np.asarray(obs, dtype=np.float64))
        n = o.shape[0]
        if self._heading_i.shape != (n,):
            self._heading_i = np.zeros(n)
            self._speed_i = np.zeros(n)
        bearing, yaw_rate, surge = o[:, 12], o[:, 10], o[:, 6]
        # The heading error is the bearing, its rate minus the yaw rate; a positive rudder
        # angle turns the boat to starboard (a negative yaw rate), hence the signs.
        self._heading_i = np.clip(self._heading_i + bearing * self.dt, -2.0, 2.0)
        rudder = -(self.kp * bearing + self.ki * self._heading_i - self.kd * yaw_rate)
        error = self.speed - surge
        self._speed_i = np.clip(self._speed_i + error * self.dt, -3.0, 3.0)
        throttle = self.speed_kp * error + self.speed_ki * self._speed_i
        action = np.stack(
            [np.clip(throttle, -1.0, 1.0), np.clip(rudder, -self.max_rudder_angle, self.max_rudder_angle)], axis=1
        ).astype(np.float32)
        return action[0] if np.ndim(obs) == 1 else action


#: ``gymnasium.make("hull/Boat-v0", config=...)`` and ``gymnasium.make_vec("hull/Boat-v0",
#: num_envs, vectorization_mode="vector_entry_point")`` once ``hull.envs`` is imported.
ENV_ID = "hull/Boat-v0"
if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="hull.envs:BoatEnv", vector_entry_point="hull.envs:BoatVectorEnv")
