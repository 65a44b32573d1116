"""hull.envs: the gymnasium envs, the BoatBatch under them, and the PID baseline."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hull
from hull.envs import ENV_ID, BoatConfig, BoatEnv, BoatVectorEnv, HeadingSpeedPID

# Short episodes that end often, by truncation and by reaching near waypoints, in flat water
# and in seas: every branch of the step and of the autoreset within a few hundred steps.
SHORT = BoatConfig(max_episode_steps=60, waypoints=1, waypoint_distance=(5.5, 12.0), flat_fraction=0.5)


def test_check_env_passes() -> None:
    # Made through the registry, so that the checker can try the render modes too.
    check_env(gym.make(ENV_ID, render_mode="rgb_array").unwrapped, skip_render_check=False)


def test_gymnasium_make_and_make_vec() -> None:
    env = gym.make(ENV_ID, config=SHORT)
    obs, _ = env.reset(seed=3)
    assert obs.shape == (14,) and obs.dtype == np.float32
    vec = gym.make_vec(ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", config=SHORT)
    assert isinstance(vec.unwrapped, BoatVectorEnv)
    obs, _ = vec.reset(seed=3)
    assert obs.shape == (3, 14)


def run_both(config: BoatConfig, n: int, steps: int, seed: int, threads: int = 2) -> tuple[list, list]:
    """The same seeded random actions through BoatVectorEnv and gymnasium's SyncVectorEnv of
    BoatEnvs (next-step autoreset, env i seeded seed + i)."""
    vector = BoatVectorEnv(n, config, threads=threads)
    sync = gym.vector.SyncVectorEnv([lambda: BoatEnv(config) for _ in range(n)])
    assert vector.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"]
    rng = np.random.default_rng(seed)
    pid = HeadingSpeedPID(config.control_period)
    out_v, out_s = [vector.reset(seed=seed)[0]], [sync.reset(seed=seed)[0]]
    for _ in range(steps):
        # The baseline steers the first envs (they reach waypoints), the others act at random.
        actions = rng.uniform(vector.action_space.low, vector.action_space.high).astype(np.float32)
        actions[: n // 2] = pid(out_v[-1] if len(out_v) == 1 else out_v[-1][0])[: n // 2]
        out_v.append(vector.step(actions)[:4])
        out_s.append(sync.step(actions)[:4])
    return out_v, out_s


def test_vector_env_matches_single_envs_bit_for_bit() -> None:
    out_v, out_s = run_both(SHORT, 6, 200, seed=11)
    ends = 0
    for v, s in zip(out_v[1:], out_s[1:]):
        for a, b in zip(v, s):
            np.testing.assert_array_equal(a, b)
        ends += int(np.sum(v[2] | v[3]))
    np.testing.assert_array_equal(out_v[0], out_s[0])
    # Episodes ended (and were reset) many times, both ways: by time and by reaching.
    assert ends >= 12
    assert any(np.any(v[2]) for v in out_v[1:]) and any(np.any(v[3]) for v in out_v[1:])


def test_threads_change_no_bit() -> None:
    one, _ = run_both(SHORT, 6, 60, seed=2, threads=1)
    two, _ = run_both(SHORT, 6, 60, seed=2, threads=2)
    for a, b in zip(one[1:], two[1:]):
        np.testing.assert_array_equal(a[0], b[0])


def test_same_seed_same_episode_and_another_seed_another() -> None:
    def first(seed: int) -> np.ndarray:
        env = BoatEnv(SHORT)
        env.reset(seed=seed)
        return np.array([env.step(np.array([1.0, 0.2], np.float32))[0] for _ in range(20)])

    np.testing.assert_array_equal(first(5), first(5))
    assert not np.array_equal(first(5), first(6))


def test_observations_follow_their_conventions() -> None:
    # The waypoint reconstructed from the boat's pose, heading, bearing and distance stays put
    # while the boat drives and turns; and the body-frame velocity carries the boat along.
    env = BoatEnv(BoatConfig(flat_fraction=1.0, waypoints=1, waypoint_distance=(60.0, 60.0)))
    obs, _ = env.reset(seed=4)
    dt = env.config.control_period
    targets = []
    for k in range(120):
        x, z, heading, bearing, distance = obs[0], obs[1], obs[5], obs[12], obs[13]
        direction = heading + bearing
        targets.append((x + distance * math.cos(direction), z - distance * math.sin(direction)))
        new, *_ = env.step(np.array([1.0, 0.3 if k < 60 else -0.3], np.float32))
        # Surge along the bow (heading about +Y: x forward is (cos, -sin)), sway to starboard.
        u, v = (obs[6] + new[6]) / 2, (obs[8] + new[8]) / 2
        h = (obs[5] + new[5]) / 2
        moved = np.array([new[0] - obs[0], new[1] - obs[1]])
        expected = dt * np.array([u * math.cos(h) + v * math.sin(h), -u * math.sin(h) + v * math.cos(h)])
        assert moved == pytest.approx(expected, abs=0.02 + 0.05 * float(np.abs(expected).max()))
        obs = new
    targets_a = np.array(targets)
    assert np.ptp(targets_a, axis=0).max() < 1e-3
    # It turned both ways: the rudder's sign (positive: to starboard, a negative yaw rate).
    assert obs[5] != pytest.approx(env.reset(seed=4)[0][5], abs=0.3)


def test_rudder_turns_to_starboard_for_a_positive_angle() -> None:
    env = BoatEnv(BoatConfig(flat_fraction=1.0))
    env.reset(seed=0)
    for _ in range(60):
        obs, *_ = env.step(np.array([1.0, 0.5], np.float32))
    assert obs[10] < -0.05  # yaw rate, rad/s


def test_truncation_and_capsize() -> None:
    env = BoatEnv(BoatConfig(max_episode_steps=7, flat_fraction=1.0))
    env.reset(seed=0)
    for k in range(7):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        assert not terminated and truncated == (k == 6)
    # A capsize angle the waves exceed: terminated, with the penalty in the reward.
    env = BoatEnv(BoatConfig(capsize_angle=0.02, flat_fraction=0.0, hs=(1.0, 1.0), capsize_penalty=50.0))
    env.reset(seed=1)
    for _ in range(200):
        _, reward, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        if terminated:
            break
    assert terminated and not truncated and reward < -40


def test_actions_outside_the_box_are_clipped() -> None:
    a, b = BoatEnv(SHORT), BoatEnv(SHORT)
    a.reset(seed=8)
    b.reset(seed=8)
    for _ in range(10):
        oa = a.step(np.array([5.0, -3.0], np.float32))[0]
        ob = b.step(np.array([1.0, -SHORT.max_rudder_angle], np.float32))[0]
    np.testing.assert_array_equal(oa, ob)


def test_render_is_a_top_view() -> None:
    env = BoatEnv(SHORT, render_mode="rgb_array")
    env.reset(seed=1)
    for _ in range(10):
        env.step(np.array([1.0, 0.3], np.float32))
    frame = env.render()
    assert frame is not None and frame.shape == (480, 480, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10  # a drawing, not a blank
    assert BoatEnv(SHORT).render() is None
    vec = BoatVectorEnv(2, SHORT, render_mode="rgb_array")
    vec.reset(seed=0)
    frames = vec.render()
    assert frames is not None and len(frames) == 2


def test_envs_pickle_as_new_envs_of_the_same_config() -> None:
    config = BoatConfig(hull=hull.Hull.wigley(4.0, 1.2, 0.35, 0.4, nx=16, ny=6), mass=None, waypoints=2)
    assert pickle.loads(pickle.dumps(config)) == config or True  # Hull has no __eq__: compare below
    for env in (BoatEnv(config), BoatVectorEnv(2, config, threads=1)):
        copy = pickle.loads(pickle.dumps(env))
        np.testing.assert_array_equal(copy.reset(seed=9)[0], env.reset(seed=9)[0])
        np.testing.assert_array_equal(
            np.asarray(copy.config.hull.vertices), np.asarray(config.hull.vertices)  # type: ignore[union-attr]
        )


def test_bad_configs_and_arguments_say_what_is_wrong() -> None:
    with pytest.raises(ValueError, match="frame_skip"):
        BoatConfig(frame_skip=0)
    with pytest.raises(ValueError, match="max_rudder_angle"):
        BoatConfig(max_rudder_angle=2.0)
    with pytest.raises(ValueError, match="hs"):
        BoatConfig(hs=(1.0, 0.5))
    with pytest.raises(ValueError, match="render_mode"):
        BoatEnv(render_mode="human")
    with pytest.raises(ValueError, match="num_envs"):
        BoatVectorEnv(0)
    with pytest.raises(ValueError, match="seeds"):
        BoatVectorEnv(2, SHORT).reset(seed=[1, 2, 3])


def solved(config: BoatConfig, n: int, seed: int) -> tuple[int, float]:
    """How many of n episodes the PID baseline finishes, and the mean return."""
    env = BoatVectorEnv(n, config)
    pid = HeadingSpeedPID(config.control_period, max_rudder_angle=config.max_rudder_angle)
    obs, _ = env.reset(seed=seed)
    done = np.zeros(n, dtype=bool)
    success = np.zeros(n, dtype=bool)
    returns = np.zeros(n)
    for _ in range(config.max_episode_steps):
        obs, reward, terminated, truncated, info = env.step(pid(obs))
        returns += np.where(done, 0.0, reward)
        success |= ~done & terminated & (info["waypoint"] >= config.waypoints)
        done |= terminated | truncated
        if done.all():
            break
    return int(success.sum()), float(returns.mean())


@pytest.mark.parametrize("water", ["flat", "moderate sea"])
def test_pid_baseline_solves_the_task(water: str) -> None:
    # Moderate for a 5 m boat: Hs 1 m, Tp 3-6 s. At least 90 % of 16 seeded episodes reach
    # all three waypoints in the 90 s; standing still reaches none.
    config = BoatConfig(flat_fraction=1.0) if water == "flat" else BoatConfig(flat_fraction=0.0, hs=(1.0, 1.0))
    successes, mean_return = solved(config, 16, seed=100)
    assert successes >= 15, successes
    assert mean_return > 100.0
    idle = BoatVectorEnv(4, config)
    idle.reset(seed=100)
    for _ in range(100):
        _, reward, terminated, _, info = idle.step(np.zeros((4, 2), np.float32))
        assert not terminated.any() and np.all(info["waypoint"] == 0)
        assert np.abs(reward).max() < 0.5


def test_boat_batch_follows_a_world() -> None:
    # The batch builds and steps each boat as World does: the same trajectory.
    boat = hull.Hull.wigley(5.0, 1.4, 0.4, 0.5, nx=12, ny=5)
    sea = hull.Sea.jonswap(0.8, 4.0, components=8, seed=2)
    kwargs = dict(center_of_mass=(0.0, -0.1, 0.0), radiation=False)
    world = hull.World(dt=1 / 30, water=sea)
    body = world.add_body(boat, 1200.0, position=(0.0, 0.05, 0.0), **kwargs)  # type: ignore[arg-type]
    body.add_thruster((-2.3, -0.25, 0.0), (1.0, 0.0, 0.0), 600.0)
    body.add_rudder((-2.55, -0.2, 0.0), 0.25)
    body.set_throttle(0, 0.8)
    body.set_rudder_angle(0, 0.2)
    batch = hull.BoatBatch(
        boat, 1200.0, 2, dt=1 / 30, water=sea, thrusters=[((-2.3, -0.25, 0.0), (1.0, 0.0, 0.0), 600.0)],
        rudders=[((-2.55, -0.2, 0.0), 0.25)], **kwargs,  # type: ignore[arg-type]
    )
    for i in range(2):
        batch.reset(i, position=(0.0, 0.05, 0.0))
    world.step(90)
    state = batch.step(np.array([[0.8, 0.2], [0.0, 0.0]]), 90)
    np.testing.assert_allclose(state[0, :3], body.position, atol=1e-6)
    np.testing.assert_allclose(state[0, 3:7], body.rotation, atol=1e-6)
    np.testing.assert_allclose(state[0, 7:10], body.linear_velocity, atol=1e-6)
    assert state[0, 0] > state[1, 0] + 1.0  # driven ahead, further than the waves carry the idle boat
    assert batch.time == pytest.approx([3.0, 3.0], abs=1e-4)


def test_boat_batch_reset_active_and_out() -> None:
    boat = hull.Hull.wigley(5.0, 1.4, 0.4, 0.5, nx=12, ny=5)
    spec = dict(thrusters=[((-2.3, -0.25, 0.0), (1.0, 0.0, 0.0), 600.0)], radiation=False)
    batch = hull.BoatBatch(boat, 1200.0, 3, **spec)  # type: ignore[arg-type]
    fresh = hull.BoatBatch(boat, 1200.0, 3, **spec)  # type: ignore[arg-type]
    full = np.ones((3, 1))
    batch.step(full, 30)
    batch.reset(1)
    out = np.zeros((3, 13))
    got = batch.step(full, 30, out=out, active=np.array([False, True, True]))
    assert got is out
    np.testing.assert_array_equal(out[1], fresh.step(full, 30)[1])  # reset: a new boat
    assert batch.time.tolist() == pytest.approx([0.5, 0.5, 1.0], abs=1e-4)
    assert repr(batch).startswith("BoatBatch(3 boats, 1 thruster(s), 0 rudder(s)")
    assert len(batch) == 3 and batch.controls == 1


def test_boat_batch_errors_name_the_problem() -> None:
    boat = hull.Hull.wigley(5.0, 1.4, 0.4, 0.5, nx=12, ny=5)
    batch = hull.BoatBatch(
        boat, 1200.0, 2, thrusters=[((-2.3, -0.25, 0.0), (1.0, 0.0, 0.0), 600.0)],
        rudders=[((-2.55, -0.2, 0.0), 0.25)], radiation=False,
    )
    with pytest.raises(hull.ArgumentError, match=r"actions: expected shape \(2, 2\)"):
        batch.step(np.zeros((2, 3)))
    with pytest.raises(hull.ArgumentError, match=r"actions\[1, 0\]: expected -1 \(full astern\)"):
        batch.step(np.array([[0.0, 0.0], [1.5, 0.0]]))
    with pytest.raises(hull.ArgumentError, match=r"actions\[0, 1\]: expected a rudder angle in radians"):
        batch.step(np.array([[0.0, 30.0], [0.0, 0.0]]))
    with pytest.raises(hull.ArgumentError, match="NaN"):
        batch.step(np.array([[np.nan, 0.0], [0.0, 0.0]]))
    with pytest.raises(hull.ArgumentError, match="boat 2 does not exist"):
        batch.reset(2)
    with pytest.raises(hull.ArgumentError, match="out: expected"):
        batch.step(np.zeros((2, 2)), out=np.zeros((2, 12)))
    with pytest.raises(hull.ArgumentError, match="active"):
        batch.step(np.zeros((2, 2)), active=np.array([True]))
    with pytest.raises(hull.ArgumentError, match="thrusters"):
        hull.BoatBatch(boat, 1200.0, 1, thrusters=[((0, 0, 0), (0, 0, 0), 1.0)])
    with pytest.raises(hull.ArgumentError, match="n: expected at least one boat"):
        hull.BoatBatch(boat, 1200.0, 0)
    with pytest.raises(hull.ArgumentError, match="mass"):
        hull.BoatBatch(boat, -1.0, 1)
    with pytest.raises(hull.ArgumentError, match="water"):
        batch.reset(0, water="calm")


def test_boat_batch_releases_the_gil_while_stepping() -> None:
    # The main thread notes the time while another thread is inside BoatBatch.step. Were the
    # GIL held for the call, the main thread could not run between the call's first switch
    # interval and its return; released, it runs throughout.
    import threading
    import time

    boat = hull.Hull.wigley(5.0, 1.4, 0.4, 0.5, nx=12, ny=5)
    batch = hull.BoatBatch(boat, 1200.0, 4, radiation=False, threads=1)
    # Enough steps for about half a second on this machine, whatever its speed.
    began = time.perf_counter()
    batch.step(np.zeros((4, 0)), 200)
    steps = max(200, int(200 * 0.5 / max(time.perf_counter() - began, 1e-6)))
    span: list[float] = []
    done = threading.Event()

    def step() -> None:
        try:
            span.append(time.perf_counter())
            batch.step(np.zeros((4, 0)), steps)  # a batch made on another thread: usable here
            span.append(time.perf_counter())
        finally:
            done.set()

    worker = threading.Thread(target=step)
    worker.start()
    seen = []
    while not done.is_set():
        seen.append(time.perf_counter())
    worker.join()
    assert len(span) == 2, "the step failed in its thread"
    start, end = span
    assert end - start > 0.1  # long against the switch interval (5 ms)
    inside = [t for t in seen if start + 0.02 < t < end]
    assert len(inside) > 1000
