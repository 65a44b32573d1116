"""Env-steps per second of hull.envs: BoatVectorEnv against a Python loop over BoatEnvs.

    python crates/hull-py/bench/bench_envs.py [--seconds S] [--sizes 1,4,16,64,256]

For each N, both step N boats through the same seeded episodes (the defaults: a 998-triangle
hull, 3 physics steps per env step, a quarter of the episodes in flat water and the rest in
16-component seas) with random actions, and report env-steps per second and their ratio,
measured in the same run. Also the flat-water and sea-only figures at N = 64, since the seas
cost about four times flat water per physics step.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Callable

import numpy as np

from hull.envs import BoatConfig, BoatEnv, BoatVectorEnv


def rate(step: Callable[[], None], n: int, seconds: float) -> float:
    """Env-steps per second of `step` (n env-steps a call), over about `seconds`."""
    step()
    calls, start = 0, time.perf_counter()
    while True:
        step()
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds and calls >= 3:
            return calls * n / elapsed


def measure(n: int, config: BoatConfig, seconds: float) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    vector = BoatVectorEnv(n, config)
    vector.reset(seed=0)

    def vector_step() -> None:
        vector.step(rng.uniform(vector.action_space.low, vector.action_space.high).astype(np.float32))

    singles = [BoatEnv(config) for _ in range(n)]
    for i, env in enumerate(singles):
        env.reset(seed=i)
    low, high = singles[0].action_space.low, singles[0].action_space.high

    def loop_step() -> None:
        for env in singles:
            _, _, terminated, truncated, _ = env.step(rng.uniform(low, high).astype(np.float32))
            if terminated or truncated:
                env.reset()

    return rate(vector_step, n, seconds), rate(loop_step, n, seconds)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--sizes", default="1,4,16,64,256")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}; env-steps/s (each {BoatConfig().control_period:.1f} s simulated)")
    print(f"{'N':>5} {'water':>10} {'vector':>10} {'loop':>10} {'ratio':>7}")
    rows = [(int(n), "mixed", BoatConfig()) for n in args.sizes.split(",")]
    rows += [(64, "flat", BoatConfig(flat_fraction=1.0)), (64, "sea", BoatConfig(flat_fraction=0.0))]
    for n, water, config in rows:
        vector, loop = measure(n, config, args.seconds)
        print(f"{n:>5} {water:>10} {vector:>10.0f} {loop:>10.0f} {vector / loop:>6.2f}x")


if __name__ == "__main__":
    main()
