"""The live view: a real WebSocket client (``websockets``) speaks Foxglove's protocol to a
served ``World``, subscribes, and receives the run's transforms, meshes, wetted triangles and
statistics as they happen, decoded with the schemas the server advertises."""

from __future__ import annotations

import asyncio
import base64
import json
import struct
import threading
from typing import Any

import numpy as np
import pytest
import trimesh
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory

import hull

websockets = pytest.importorskip("websockets")

TOPICS = ("/tf", "/hull/mesh", "/hull/wetted", "/stats/body_0")


def boat_world() -> hull.World:
    world = hull.World(water=hull.AiryWaves([0.3], [14.0]))
    box = hull.Hull.from_trimesh(trimesh.creation.box(extents=(4.0, 1.0, 2.0)))
    world.add_body(box, 3000.0, position=(0.0, 0.2, 0.0))
    return world


class Client(threading.Thread):
    """Connects, subscribes to ``TOPICS`` as they are advertised, and keeps what arrives:
    per topic, (log time, decoded message); the server's time broadcasts; the server info."""

    def __init__(self, url: str, wanted: int) -> None:
        super().__init__(daemon=True)
        self.url, self.wanted = url, wanted
        self.received: dict[str, list[tuple[int, Any]]] = {t: [] for t in TOPICS}
        self.times: list[int] = []
        self.info: dict[str, Any] = {}
        self.connected = threading.Event()
        self.error: BaseException | None = None

    def done(self) -> bool:
        """The mesh once (it goes out once per body), the wetted triangles (every 6th step by
        default) a sixth of `wanted`, every other topic `wanted` times."""
        need = {"/hull/mesh": 1, "/hull/wetted": self.wanted // 6}
        return all(len(v) >= need.get(t, self.wanted) for t, v in self.received.items())

    def run(self) -> None:
        try:
            asyncio.run(self.session())
        except BaseException as e:  # reported by the test
            self.error = e

    async def session(self) -> None:
        decoders: dict[int, tuple[str, Any]] = {}
        factory = DecoderFactory()
        async with websockets.connect(self.url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            self.connected.set()
            next_id = 1
            deadline = asyncio.get_running_loop().time() + 60.0
            while not self.done():
                timeout = deadline - asyncio.get_running_loop().time()
                frame = await asyncio.wait_for(ws.recv(), timeout=max(timeout, 0.01))
                if isinstance(frame, str):
                    op = json.loads(frame)
                    if op["op"] == "serverInfo":
                        self.info = op
                    elif op["op"] == "advertise":
                        subscriptions = []
                        for channel in op["channels"]:
                            if channel["topic"] in TOPICS:
                                assert channel["encoding"] == "protobuf" and channel["schemaEncoding"] == "protobuf"
                                data = base64.b64decode(channel["schema"])
                                schema = Schema(id=channel["id"], name=channel["schemaName"], encoding="protobuf", data=data)
                                decode = factory.decoder_for("protobuf", schema)
                                decoders[next_id] = (channel["topic"], decode)
                                subscriptions.append({"id": next_id, "channelId": channel["id"]})
                                next_id += 1
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
                    continue
                opcode = frame[0]
                if opcode == 0x01:  # message data: subscription id, log time, payload
                    subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                    topic, decode = decoders[subscription]
                    self.received[topic].append((log_time, decode(frame[13:])))
                elif opcode == 0x02:  # time
                    self.times.append(struct.unpack_from("<Q", frame, 1)[0])


def test_a_served_world_streams_its_run_to_a_websocket_client(capfd: pytest.CaptureFixture[str]) -> None:
    world = boat_world()
    url = world.serve(0)
    assert url.startswith("ws://127.0.0.1:") and world.live_url == url
    assert "live view on " + url in capfd.readouterr().err
    client = Client(url, wanted=20)
    client.start()
    assert client.connected.wait(10), client.error
    # Real time (the default when live): 2 s of simulation in about 2 s of wall time.
    result = world.run(2.0)
    client.join(30)
    assert client.error is None and not client.is_alive(), client.error
    assert client.info["name"] == "hull" and "time" in client.info["capabilities"]
    dt = world.dt
    for topic in TOPICS[::2]:
        times = [t for t, _ in client.received[topic]]
        assert all(a < b for a, b in zip(times, times[1:])), topic
    # The transforms are the simulation's, to the bit of their f32.
    steps = {round(t * 1e9): k for k, t in enumerate(result.time)}
    for log_time, m in client.received["/tf"]:
        root, boat = m.transforms
        assert (root.parent_frame_id, root.child_frame_id, boat.child_frame_id) == ("map", "world", "body_0")
        k = steps[log_time]
        got = np.array([boat.translation.x, boat.translation.y, boat.translation.z], dtype=np.float32)
        np.testing.assert_array_equal(got, result.position[k, 0].astype(np.float32))
    # The mesh, logged at the first step, reaches the client that subscribed later.
    (_, mesh), *_ = client.received["/hull/mesh"]
    assert len(mesh.entities) == 1 and len(mesh.entities[0].triangles[0].indices) == 3 * 12
    _, wetted = client.received["/hull/wetted"][-1]
    triangles = wetted.entities[0].triangles[0]
    assert triangles.points and len(triangles.indices) % 3 == 0
    assert max(triangles.indices) < len(triangles.points)
    _, stats = client.received["/stats/body_0"][-1]
    assert stats.body == "body_0" and stats.draft > 0.1
    # The server's clock is the simulation's.
    assert client.times and all(0 < t <= round(result.time[-1] * 1e9) for t in client.times)
    assert len(result.time) == round(2.0 / dt)
    world.stop_serving()
    assert world.live_url is None


def test_live_arguments_are_checked_and_a_taken_port_is_named() -> None:
    world = boat_world()
    with pytest.raises(hull.ArgumentError, match="port"):
        world.run(0.1, live=70000)
    with pytest.raises(hull.ArgumentError, match="live must be"):
        world.run(0.1, live="yes")  # type: ignore[arg-type]
    url = world.serve(0)
    port = int(url.rsplit(":", 1)[1])
    other = boat_world()
    with pytest.raises(hull.RecordError, match=f"cannot serve on 127.0.0.1:{port}"):
        other.serve(port)
    # Serving, a run without live= streams too, and fast when asked.
    other.run(0.1, realtime=False)
    world.run(0.1, realtime=False)
    world.stop_serving()
