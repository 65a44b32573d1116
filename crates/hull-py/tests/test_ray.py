"""The Ray example (examples/ray_rollouts.py) on a local Ray of 2 CPUs: rollouts in actors and
a sweep of hull designs give the same numbers as the same code run here, without Ray."""

from __future__ import annotations

import importlib.util
import pathlib
import sys
from collections.abc import Iterator
from types import ModuleType

import pytest
import ray

from hull.envs import BoatConfig

EXAMPLE = pathlib.Path(__file__).parents[1] / "examples" / "ray_rollouts.py"

# Short episodes (one waypoint, 30 s) that end within the rollouts, so that the actors'
# autoresets and their seeds matter.
CONFIG = BoatConfig(max_episode_steps=300, waypoints=1)


@pytest.fixture(scope="module")
def example() -> ModuleType:
    spec = importlib.util.spec_from_file_location("ray_rollouts", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    # Registered, so that the actors' workers unpickle its classes by reference to the module.
    sys.modules["ray_rollouts"] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def local_ray(example: ModuleType) -> Iterator[None]:
    # The workers import the example by name: its folder on their path.
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": str(EXAMPLE.parent)}},
    )
    yield
    ray.shutdown()


def test_rollouts_in_actors_are_the_seeded_rollouts(example: ModuleType, local_ray: None) -> None:
    summaries = example.rollouts(CONFIG, actors=2, envs_per_actor=4, steps=400, seed=7)
    assert [s.seed for s in summaries] == [7, 11]
    for s in summaries:
        here = example.rollout(CONFIG, 4, s.seed, 400)
        assert (s.returns, s.successes, s.total_reward) == (here.returns, here.successes, here.total_reward)
        assert s.episodes >= 4 and s.env_steps == 1600
    # Each actor ran its own episodes, not copies of the other's.
    assert summaries[0].returns != summaries[1].returns
    # The baseline reaches every waypoint in most of them.
    finished = sum(s.episodes for s in summaries)
    assert sum(s.successes for s in summaries) >= finished // 2


def test_sweep_of_hull_designs(example: ModuleType, local_ray: None) -> None:
    designs = [example.wigley(length) for length in (4.0, 6.0)]
    # Fewer steps: each design is a radiation solve of its own in its worker.
    results = example.sweep(designs, num_envs=2, steps=150, seed=3)
    for design, s in zip(designs, results):
        assert s.total_reward == example.rollout(design, 2, 3, 150).total_reward
    # The same episodes, sailed differently by the two hulls.
    assert results[0].total_reward != results[1].total_reward
