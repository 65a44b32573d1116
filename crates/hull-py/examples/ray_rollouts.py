"""hull's boat envs on Ray: rollouts from vector envs in Ray actors, and a sweep of hull designs.

    pip install "hull[ray]"
    python crates/hull-py/examples/ray_rollouts.py                      # a local Ray on this machine
    python crates/hull-py/examples/ray_rollouts.py --address auto       # the cluster this node belongs to
    python crates/hull-py/examples/ray_rollouts.py --address ray://head:10001   # a remote cluster (Ray Client)

Each actor holds a ``BoatVectorEnv`` (one Rust call steps all its boats) and is seeded on its
own: actor ``k`` resets with ``seed + k * envs_per_actor``, so its env ``i`` runs the episodes
of ``BoatEnv`` seeded ``seed + k * envs_per_actor + i``, whichever machine it lands on. The
config (with its hull) travels to the actors by pickle. Here the policy is the PID baseline;
a learner would put its own in ``Rollouts.run``.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from hull import Hull
from hull.envs import BoatConfig, BoatVectorEnv, HeadingSpeedPID


@dataclass
class Summary:
    """What one actor's rollout returns: the episodes it finished, their returns and how many
    reached every waypoint, and the reward of every step (finished episodes or not)."""

    seed: int
    episodes: int
    successes: int
    returns: list[float]
    total_reward: float
    env_steps: int


def rollout(config: BoatConfig, num_envs: int, seed: int, steps: int, threads: Optional[int] = 1) -> Summary:
    """``steps`` vector steps of ``num_envs`` boats under the PID baseline, seeded ``seed``."""
    env = BoatVectorEnv(num_envs, config, threads=threads)
    pid = HeadingSpeedPID(config.control_period, max_rudder_angle=config.max_rudder_angle)
    obs, _ = env.reset(seed=seed)
    returns = np.zeros(num_envs)
    total = 0.0
    finished: list[float] = []
    successes = 0
    ended = np.zeros(num_envs, dtype=bool)
    for _ in range(steps):
        # An env that ended last step is reset by this one: its integrators start again.
        pid.reset(ended)
        obs, reward, terminated, truncated, info = env.step(pid(obs))
        returns += reward
        total += float(reward.sum())
        ended = terminated | truncated
        for i in np.flatnonzero(ended):
            finished.append(float(returns[i]))
            successes += int(info["waypoint"][i] >= config.waypoints)
            returns[i] = 0.0
    return Summary(seed, len(finished), successes, finished, total, steps * num_envs)


def rollouts(
    config: BoatConfig, *, actors: int = 2, envs_per_actor: int = 8, steps: int = 300, seed: int = 0
) -> list[Summary]:
    """Rollouts from ``actors`` Ray actors, one CPU each (Ray must be initialised)."""
    import ray

    @ray.remote(num_cpus=1)
    class Rollouts:
        def __init__(self, config: BoatConfig, num_envs: int) -> None:
            self.config, self.num_envs = config, num_envs

        def run(self, seed: int, steps: int) -> Summary:
            return rollout(self.config, self.num_envs, seed, steps)

    pool = [Rollouts.remote(config, envs_per_actor) for _ in range(actors)]  # type: ignore[attr-defined]
    return list(ray.get([a.run.remote(seed + k * envs_per_actor, steps) for k, a in enumerate(pool)]))


def sweep(designs: Sequence[BoatConfig], *, num_envs: int = 8, steps: int = 300, seed: int = 0) -> list[Summary]:
    """The same seeded episodes for each hull design, one Ray task per design."""
    import ray

    run = ray.remote(num_cpus=1)(rollout)
    return list(ray.get([run.remote(c, num_envs, seed, steps) for c in designs]))


def wigley(length: float) -> BoatConfig:
    """A design of the sweep: the default boat scaled to ``length`` m (same proportions, mass
    at its design waterline, the thruster and rudder at its stern)."""
    s = length / 5.0
    return BoatConfig(
        hull=Hull.wigley(5.0 * s, 1.4 * s, 0.4 * s, 0.5 * s, nx=20, ny=8),
        center_of_mass=(0.0, -0.12 * s, 0.0),
        thruster_position=(-2.3 * s, -0.25 * s, 0.0),
        rudder_position=(-2.55 * s, -0.2 * s, 0.0),
        max_thrust=600.0 * s**3,
        rudder_area=0.25 * s**2,
    )


def main(argv: Optional[Sequence[str]] = None) -> Any:
    import ray

    parser = argparse.ArgumentParser()
    parser.add_argument("--address", default=None, help="a Ray cluster: 'auto', or 'ray://host:10001'; none: a local Ray")
    parser.add_argument("--actors", type=int, default=2)
    parser.add_argument("--envs-per-actor", type=int, default=8)
    parser.add_argument("--steps", type=int, default=300)
    args = parser.parse_args(argv)
    ray.init(address=args.address)
    for s in rollouts(BoatConfig(), actors=args.actors, envs_per_actor=args.envs_per_actor, steps=args.steps):
        print(f"actor seeded {s.seed}: {s.episodes} episodes, {s.successes} reached every waypoint, {s.env_steps} env-steps")
    for length, s in zip((4.0, 5.0, 6.0), sweep([wigley(x) for x in (4.0, 5.0, 6.0)], steps=args.steps)):
        print(f"{length:.0f} m hull: {s.episodes} episodes, {s.successes} successes, reward {s.total_reward:.1f}")
    ray.shutdown()


if __name__ == "__main__":
    main()
