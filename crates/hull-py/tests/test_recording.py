"""MCAP recordings from Python, read back with the PyPI ``mcap`` package and
``mcap-protobuf-support``: every message decodes with the protobuf schema its channel
carries, times rise per channel, the values are the simulated ones, and a run stopped by an
error, or killed, leaves a readable file."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh
from google.protobuf.message import Message
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory

import hull


def boat_world() -> tuple[hull.World, hull.Body]:
    waves = hull.AiryWaves([0.3, 0.1], [14.0, 6.0], [0.2, 1.0], [0.0, 1.0])
    world = hull.World(water=waves)
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 2.0)))
    body = world.add_body(box, 3000.0, position=(0.0, 0.2, 0.0))
    world.add_body(hull.Hull.from_trimesh(trimesh.creation.icosphere(subdivisions=2, radius=0.6)), 300.0, position=(6.0, 0.0, 2.0))
    return world, body


def read(path: Path) -> list[tuple[str, str, int, Message]]:
    """Every message, decoded with its channel's schema: topic, schema name, log time, message."""
    out = []
    with path.open("rb") as f:
        for schema, channel, message, decoded in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages():
            assert schema is not None and schema.encoding == "protobuf"
            assert channel.message_encoding == "protobuf"
            out.append((channel.topic, schema.name, message.log_time, decoded))
    return out


def nanos(stamp: Message) -> int:
    return int(stamp.seconds) * 1_000_000_000 + int(stamp.nanos)  # type: ignore[attr-defined]


def test_every_message_decodes_with_its_schema(tmp_path: Path) -> None:
    world, _ = boat_world()
    path = tmp_path / "run.mcap"
    every_topic = {"/hull/wetted": 1, "/water/surface": 1, "/hull/forces": 1}
    result = world.run(2.0, record=path, record_every=4, record_rates=every_topic)
    messages = read(path)
    steps = -(-len(result.time) // 4)
    topics = {t for t, *_ in messages}
    assert topics == {"/tf", "/hull/mesh", "/hull/wetted", "/hull/forces", "/water/surface", "/stats/body_0", "/stats/body_1"}
    names = {t: s for t, s, *_ in messages}
    assert names["/tf"] == "foxglove.FrameTransforms"
    assert names["/hull/wetted"] == "foxglove.SceneUpdate"
    assert names["/stats/body_0"] == "bodystats.BodyStats"
    for topic in topics - {"/hull/mesh"}:
        assert sum(t == topic for t, *_ in messages) == steps, topic
    # Log times rise per channel, and every message's stamps are its log time.
    per_topic: dict[str, list[int]] = {}
    for topic, _, log_time, m in messages:
        per_topic.setdefault(topic, []).append(log_time)
        if topic.startswith("/stats/"):
            stamps = [m.timestamp]  # type: ignore[attr-defined]
        elif topic == "/tf":
            stamps = [t.timestamp for t in m.transforms]  # type: ignore[attr-defined]
        else:
            stamps = [e.timestamp for e in m.entities]  # type: ignore[attr-defined]
        assert all(nanos(s) == log_time for s in stamps), topic
    for topic, times in per_topic.items():
        assert all(a < b for a, b in zip(times, times[1:])), topic
    # The stats are the simulation's: time, heave, speed, and the water's forces.
    stats = [m for t, _, _, m in messages if t == "/stats/body_0"]
    assert len(stats) == steps
    for k, m in enumerate(stats):
        row = 4 * k  # record_every=4 records the first step, then every 4th
        assert m.time == result.time[row]  # type: ignore[attr-defined]
        assert m.heave == np.float32(result.position[row, 0, 1])  # type: ignore[attr-defined]
        v = np.float32(result.linear_velocity[row, 0])
        assert m.speed == pytest.approx(float(np.linalg.norm(v)), rel=1e-6)  # type: ignore[attr-defined]
        assert m.force.y == np.float32(result.force[row, 0, 1])  # type: ignore[attr-defined]
    last = stats[-1]
    assert last.body == "body_0" and last.status == "ok"  # type: ignore[attr-defined]
    assert last.kinds.hydrostatic.force.y > 0.0  # type: ignore[attr-defined]


def test_recorded_poses_are_the_simulated_ones(tmp_path: Path) -> None:
    world, _ = boat_world()
    path = tmp_path / "run.mcap"
    result = world.run(1.0, record=path, compress=False)
    messages = read(path)
    transforms = [m for t, _, _, m in messages if t == "/tf"]
    assert len(transforms) == len(result.time)
    for k in range(len(result.time)):
        root, *boats = transforms[k].transforms  # type: ignore[attr-defined]
        assert (root.parent_frame_id, root.child_frame_id) == ("map", "world")
        assert len(boats) == 2
        for b, m in enumerate(boats):
            assert (m.parent_frame_id, m.child_frame_id) == ("world", f"body_{b}")
            t, q = m.translation, m.rotation
            np.testing.assert_array_equal(np.array([t.x, t.y, t.z], dtype=np.float32), result.position[k, b].astype(np.float32))
            np.testing.assert_array_equal(np.array([q.x, q.y, q.z, q.w], dtype=np.float32), result.rotation[k, b].astype(np.float32))
    stats = [m for t, _, _, m in messages if t == "/stats/body_0"]
    assert stats[-1].heave == pytest.approx(result.position[-1, 0, 1], abs=1e-6)  # type: ignore[attr-defined]
    assert stats[-1].draft > 0.1  # type: ignore[attr-defined]


def test_bad_recording_arguments_raise_hull_errors(tmp_path: Path) -> None:
    world, _ = boat_world()
    with pytest.raises(hull.ArgumentError, match="record_every"):
        world.run(0.1, record=tmp_path / "a.mcap", record_every=0)
    with pytest.raises(hull.ArgumentError, match="record must be a path"):
        world.run(0.1, record=3)  # type: ignore[arg-type]
    missing = tmp_path / "missing" / "dir"
    with pytest.raises(hull.RecordError, match="folder .*missing.dir does not exist") as e:
        world.run(0.1, record=missing / "a.mcap")
    assert str(missing / "a.mcap") in str(e.value)
    with pytest.raises(hull.RecordError, match="cannot write .*dir.mcap"):
        (tmp_path / "dir.mcap").mkdir()
        world.run(0.1, record=tmp_path / "dir.mcap")
    assert issubclass(hull.RecordError, hull.HullError)
    with pytest.raises(hull.ArgumentError, match="compress must be"):
        world.run(0.1, record=tmp_path / "a.mcap", compress="gzip")  # type: ignore[arg-type]


@pytest.mark.parametrize(("compress", "chunks"), [(None, ""), (True, "lz4"), ("lz4", "lz4"), ("zstd", "zstd"), (False, ""), ("none", "")])
def test_the_chunks_are_compressed_as_asked(tmp_path: Path, compress: object, chunks: str) -> None:
    world, _ = boat_world()
    path = tmp_path / "run.mcap"
    world.run(0.5, record=path, compress=compress)  # type: ignore[arg-type]
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and {c.compression for c in summary.chunk_indexes} == {chunks}
    assert sum(t == "/stats/body_0" for t, *_ in read(path)) == 30


def test_the_first_recorded_step_is_about_the_centre_of_mass(tmp_path: Path) -> None:
    # At t = 1/60 s the torque and the recorded centre of mass are about the body's centre of
    # mass, not its origin (rapier folds a body's mass in at its first step; the adapter must
    # not read it before).
    world = hull.World()
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(2.0, 1.0, 3.0)))
    com = (0.4, -0.2, 0.3)
    hs = hull.Params.hydrostatics_only()
    body = world.add_body(box, 1200.0, center_of_mass=com, params=hs)
    path = tmp_path / "first.mcap"
    world.run(world.dt, record=path, record_water=False)
    reference = hull.compute(box, hull.FlatWater(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), center_of_mass=com, params=hs)
    f = body.forces
    np.testing.assert_allclose(f.center_of_mass, com, atol=1e-6)
    np.testing.assert_allclose(f.torque, reference.torque, rtol=1e-5, atol=1e-2)
    assert abs(reference.torque[0]) > 1e3  # about the origin it would be another torque
    recorded = [m for t, _, _, m in read(path) if t == "/stats/body_0"]
    assert len(recorded) == 1
    c = recorded[0].center_of_mass  # type: ignore[attr-defined]
    np.testing.assert_allclose([c.x, c.y, c.z], com, atol=1e-6)


def test_a_recording_is_readable_after_the_run(tmp_path: Path) -> None:
    # The summary is written: the reader's summary and statistics agree with the messages.
    world, _ = boat_world()
    path = tmp_path / "run.mcap"
    world.run(0.5, record=path)
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count == len(read(path))


def test_the_foxglove_layout_plots_recorded_fields(tmp_path: Path) -> None:
    # Every Plot path of foxglove/hull.layout.json names a field of the recorded stats.
    layout = json.loads((Path(__file__).parents[3] / "foxglove" / "hull.layout.json").read_text())
    world, _ = boat_world()
    path = tmp_path / "run.mcap"
    world.run(0.2, record=path)
    stats = {t: m for t, _, _, m in read(path) if t.startswith("/stats/")}
    paths = [p["value"] for panel, config in layout["configById"].items() if panel.startswith("Plot!") for p in config["paths"]]
    assert paths
    for value in paths:
        topic, _, field = value.partition(".")
        node: object = stats[topic]
        for key in field.split("."):
            assert isinstance(node, Message) and key in node.DESCRIPTOR.fields_by_name, value
            node = getattr(node, key)
        assert isinstance(node, (int, float)), value
    assert layout["configById"]["3D!hull"]["followTf"] == "body_0"
    # One unit per plot, named in its title: a force never shares an axis with m² or m/s.
    units = re.compile(r"\(([^)]+)\)$")
    placed = json.dumps(layout["layout"])
    for panel, config in layout["configById"].items():
        if not panel.startswith("Plot!"):
            continue
        assert panel in placed, f"{panel} is not in the layout"
        title = units.search(config["title"])
        assert title, f"{panel}: no unit in its title {config['title']!r}"
        for p in config["paths"]:
            label = units.search(p["label"])
            assert label and label.group(1) == title.group(1), f"{panel}: {p['label']!r} under {config['title']!r}"


def test_a_recording_killed_mid_run_is_readable_up_to_its_last_chunk(tmp_path: Path) -> None:
    # A run killed without warning (no summary, no footer, a chunk cut short) leaves every
    # chunk written before the kill readable, message by message, in time order.
    path = tmp_path / "killed.mcap"
    script = (
        "import hull, trimesh\n"
        "world = hull.World(water=hull.AiryWaves([0.3], [14.0]))\n"
        "box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 2.0)))\n"
        "world.add_body(box, 3000.0, position=(0.0, 0.2, 0.0))\n"
        "print('ready', flush=True)\n"
        f"world.run(3600.0, record={str(path)!r})\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE)
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == b"ready"
        deadline = time.monotonic() + 120.0
        while (not path.exists() or path.stat().st_size < 3_000_000) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, "the run ended before it could be killed"
    finally:
        proc.kill()
        proc.wait()
    size = path.stat().st_size
    assert size >= 3_000_000
    messages: list[tuple[str, int, bytes]] = []
    decoders = {}
    factory = DecoderFactory()
    with path.open("rb") as f:
        try:
            for schema, channel, message in NonSeekingReader(f).iter_messages(log_time_order=False):
                if channel.topic not in decoders:
                    decoders[channel.topic] = factory.decoder_for(channel.message_encoding, schema)
                messages.append((channel.topic, message.log_time, message.data))
        except McapError:  # the chunk the kill cut short (its length never written): reading stops there
            pass
    assert len(messages) > 100
    per_topic: dict[str, list[int]] = {}
    for topic, t, data in messages:
        per_topic.setdefault(topic, []).append(t)
        decoders[topic](data)  # every message read is whole: it decodes
    assert {"/tf", "/stats/body_0", "/hull/wetted"} <= per_topic.keys()
    for topic, times in per_topic.items():
        assert times == sorted(times), topic
    steps = len(per_topic["/stats/body_0"])
    assert steps > 50, f"{steps} steps read of a {size}-byte file"


def test_record_rates_thin_the_heavy_topics(tmp_path: Path) -> None:
    world, _ = boat_world()
    full, thin = tmp_path / "full.mcap", tmp_path / "thin.mcap"
    world.run(1.0, record=full, record_rates={"/hull/wetted": 1, "/water/surface": 1, "/hull/forces": 1})
    world, _ = boat_world()
    result = world.run(1.0, record=thin, record_rates={"/hull/wetted": 5, "/water/surface": 10, "/hull/forces": 2})
    steps = len(result.time)
    count = lambda path, topic: sum(t == topic for t, *_ in read(path))  # noqa: E731
    assert count(thin, "/stats/body_0") == steps and count(thin, "/tf") == count(full, "/tf")
    assert count(thin, "/hull/wetted") == -(-steps // 5)
    assert count(thin, "/water/surface") == -(-steps // 10)
    assert count(thin, "/hull/forces") == -(-steps // 2)
    assert thin.stat().st_size < 0.5 * full.stat().st_size
    for rates, message in [
        ({"/tf": 2}, "no rate of its own"),
        ({"/hull/wetted": 0}, "positive count"),
        ({"/hull/wetted": -1}, "non-negative integer"),
        ({"/hull/wetted": "5"}, "non-negative integer"),
    ]:
        with pytest.raises(hull.ArgumentError, match=message):
            boat_world()[0].run(0.1, record=tmp_path / "bad.mcap", record_rates=rates)  # type: ignore[arg-type]
