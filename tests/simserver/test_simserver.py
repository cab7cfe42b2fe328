"""privnav's room behind the Donkey Simulator protocol, over real sockets: what a car sees, and
how the server copes with bad messages, a dropped client and a second client."""

from __future__ import annotations

import json
import socket
import threading
from typing import Any

import numpy as np
import pytest

from privnav.deploy.sim_link import SimCamera, decode_image
from privnav.simserver import MessageReader, check_scene, serve


def test_the_reader_splits_objects_sent_back_to_back_in_pieces_and_skips_bad_ones():
    reader = MessageReader()
    assert reader.feed(b'{"msg_type": "a"}{"msg_type": "b"}\n{"msg_type": "c", "x": "{\\"') == [
        {"msg_type": "a"},
        {"msg_type": "b"},
    ]
    assert reader.errors == []  # the third is not complete yet
    assert reader.feed(b'}"}  junk {"bad": } {"msg_type": "d"}') == [
        {"msg_type": "c", "x": '{"}'},
        {"msg_type": "d"},
    ]
    assert len(reader.errors) == 2
    assert "junk" in reader.errors[0] and "malformed JSON" in reader.errors[1]


def test_a_scene_name_that_is_no_room_is_refused_naming_the_forms():
    assert check_scene("loop-2000003") == "loop-2000003" and check_scene("2000001") == "2000001"
    with pytest.raises(ValueError, match=r"'kitchen'.*'loop', 'plain', 'loop-N'.*'N'"):
        check_scene("kitchen")


class Client:
    """A raw protocol client: sends JSON, reads the server's newline-ended messages."""

    def __init__(self, port: int) -> None:
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=60)
        self.reader = MessageReader()
        self.pending: list[dict[str, Any]] = []

    def send(self, raw: bytes | dict[str, Any]) -> None:
        self.sock.sendall(raw if isinstance(raw, bytes) else json.dumps(raw).encode())

    def next(self) -> dict[str, Any]:
        while not self.pending:
            data = self.sock.recv(1 << 16)
            if not data:
                return {"msg_type": "<closed>"}
            self.pending.extend(self.reader.feed(data))
        return self.pending.pop(0)


def _serving(scenes: list[str], max_clients: int, **kwargs: Any) -> tuple[int, Any]:
    """``serve`` on a free port in a thread: the port and the thread."""
    ports: list[int] = []
    ready = threading.Event()

    def on_ready(port: int) -> None:
        ports.append(port)
        ready.set()

    thread = threading.Thread(
        target=serve,
        kwargs={"scenes": scenes, "port": 0, "max_clients": max_clients, "ready": on_ready,
                **kwargs},
        daemon=True,
    )  # fmt: skip
    thread.start()
    assert ready.wait(30)
    return ports[0], thread


@pytest.fixture
def server() -> Any:
    """``serve`` on a free port in a thread, for at most 3 clients."""
    port, thread = _serving(["loop"], 3)
    yield port
    thread.join(timeout=1)


def test_the_server_survives_bad_messages_a_dropped_car_and_a_second_car(server: int):
    first = Client(server)
    assert first.next()["msg_type"] == "scene_selection_ready"
    first.send(b'not json {"bad": }')
    errors = [first.next(), first.next()]
    assert [e["msg_type"] for e in errors] == ["error", "error"]
    assert "not JSON" in errors[0]["error"] and "malformed" in errors[1]["error"]
    first.send({"msg_type": "teleport"})
    assert "unknown msg_type 'teleport'" in first.next()["error"]
    first.send({"msg_type": "control", "steering": 0, "throttle": 0.5})
    assert "send load_scene first" in first.next()["error"]
    first.send({"msg_type": "get_scene_names"})
    assert first.next() == {"msg_type": "scene_names", "scene_names": ["loop"]}
    first.send({"msg_type": "load_scene", "scene_name": "kitchen"})
    assert "'kitchen' is not served" in first.next()["error"]

    second = Client(server)  # while the first drives: refused, the first unharmed
    assert second.next()["msg_type"] == "busy" and second.next()["msg_type"] == "<closed>"

    first.send({"msg_type": "load_scene", "scene_name": "loop"})
    assert first.next()["msg_type"] == "car_loaded"
    first.send({"msg_type": "reset_car"})
    start = first.next()
    assert start["msg_type"] == "telemetry" and start["time"] == 0.0
    for _ in range(6):  # back to back, as gym-donkeycar sends them
        first.send({"msg_type": "control", "steering": "0.0", "throttle": "0.6", "brake": "0.0"})
    moved = [first.next() for _ in range(6)][-1]
    assert moved["time"] == pytest.approx(6 / 15) and moved["throttle"] == 0.6
    assert np.hypot(moved["pos_x"] - start["pos_x"], moved["pos_z"] - start["pos_z"]) > 0.05
    first.send({"msg_type": "control", "steering": "nan", "throttle": 0.5})
    assert "finite" in first.next()["error"]
    frame = decode_image(moved["image"])
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 5
    first.sock.close()  # dropped mid-episode

    camera = SimCamera(port=server)  # the next car: a fresh episode where the first began
    image, pos, _, hit = camera.run(None, None)
    assert camera.telemetry["time"] == 0.0 and hit == "none"
    assert pos == pytest.approx((start["pos_x"], start["pos_z"]), abs=1e-6)
    assert np.array_equal(image, decode_image(start["image"]))
    image, pos, _, _ = camera.run(0.0, 0.6)
    assert camera.steps == 1 and camera.telemetry["time"] == pytest.approx(1 / 15)
    camera.shutdown()


def test_a_network_scene_starts_the_car_where_asked_and_stays_in_its_room():
    """privnav's own ``reset_car`` fields place the car on a road network (a route's start);
    the telemetry names the edge, the metres and the edges driven; every reset keeps the room
    (the network env draws among its split's rooms when not told)."""
    from privnav.simserver.session import DonkeySession

    session = DonkeySession(scenes=["2000003", "loop"], camera_px=(48, 64))
    assert session.handle({"msg_type": "load_scene", "scene_name": "2000003"})[0] == {
        "msg_type": "car_loaded"
    }
    network = session.env.unwrapped.network
    edge = next(name for name in network.edges if network.edges[name].successors)
    (placed,) = session.handle({"msg_type": "reset_car", "edge": edge, "s_m": 0.5})
    assert placed["edge"] == edge and placed["edge_s"] == pytest.approx(0.5, abs=0.02)
    assert placed["edges_driven"] == [edge]
    for _ in range(3):
        (told,) = session.handle({"msg_type": "reset_car"})
        assert session.env.unwrapped.room_id == 2000003 and told["scene"] == "2000003"
        assert told["edge"] in network.edges
    (partial,) = session.handle({"msg_type": "reset_car", "edge": edge})
    assert "come together" in partial["error"]
    (unknown,) = session.handle({"msg_type": "reset_car", "edge": "nowhere", "s_m": 0.0})
    assert unknown["msg_type"] == "error"
    session.handle({"msg_type": "load_scene", "scene_name": "loop"})
    (loop,) = session.handle({"msg_type": "reset_car", "edge": edge, "s_m": 0.5})
    assert "not one" in loop["error"] and "edge" not in session.telemetry()
    session.close()


def test_the_car_side_camera_starts_each_episode_where_it_is_told_on_a_road_network():
    port, thread = _serving(["2000003"], 1, camera_px=(48, 64))
    camera = SimCamera(port=port, start=("lobe-2", 1.0))
    _, pos, _, _ = camera.run(None, None)
    assert camera.telemetry["edge"] == "lobe-2" and camera.telemetry["edge_s"] == pytest.approx(
        1.0, abs=0.02
    )
    camera.run(0.0, 0.6)
    camera.run(0.0, 0.6)
    assert camera.telemetry["edge_s"] > 1.0 and camera.telemetry["edges_driven"] == ["lobe-2"]
    again = camera.reset()
    assert (again["pos_x"], again["pos_z"]) == pytest.approx(pos, abs=1e-6)
    camera.shutdown()
    thread.join(timeout=5)


def test_a_route_with_the_teacher_on_is_driven_by_the_teachers_steering():
    """``reset_car`` with a ``route`` starts on its first edge and commands it; ``teacher``
    adds the route expert's steering, which drives the car onto the route's next edge within
    the lane; the next plain reset drops it. Bad fields are refused by name."""
    from privnav.simserver.session import DonkeySession

    session = DonkeySession(scenes=["2000003"], camera_px=(48, 64))
    session.handle({"msg_type": "load_scene", "scene_name": "2000003"})
    network = session.env.unwrapped.network
    first = next(name for name in network.edges if network.edges[name].successors)
    route = [first, network.edges[first].successors[-1]]
    (told,) = session.handle({"msg_type": "reset_car", "route": route, "teacher": True})
    assert told["edge"] == first and told["edge_s"] == pytest.approx(0.0, abs=0.02)
    assert told["edge_length_m"] == pytest.approx(network.edges[first].length_m)
    assert -1 <= told["teacher_steering"] <= 1 and told["teacher_throttle"] > 0
    worst = 0.0
    for _ in range(600):
        control = {"steering": told["teacher_steering"], "throttle": told["teacher_throttle"]}
        (told,) = session.handle({"msg_type": "control", **control})
        worst = max(worst, abs(told["cte"]))
        if told["edge"] == route[1] and told["edge_s"] > 0.3:
            break
    assert told["edge"] == route[1] and told["edges_driven"] == route and worst < 0.2
    (plain,) = session.handle({"msg_type": "reset_car"})
    assert "teacher_steering" not in plain
    refused = {
        "route": {"route": []},
        "edge": {"route": route, "edge": first, "s_m": 0.0},
        "teacher": {"teacher": "yes"},
    }
    for word, fields in refused.items():
        (error,) = session.handle({"msg_type": "reset_car", **fields})
        assert error["msg_type"] == "error" and word in error["error"], (word, error)
    session.close()


def test_a_condition_serves_the_same_room_in_other_light_and_only_on_road_networks():
    from privnav.simserver.session import DonkeySession, check_condition

    frames = {}
    for condition in (None, "dim"):
        session = DonkeySession(scenes=["2000003"], camera_px=(48, 64), condition=condition)
        session.handle({"msg_type": "load_scene", "scene_name": "2000003"})
        (told,) = session.handle({"msg_type": "reset_car", "edge": "lobe-2", "s_m": 1.0})
        frames[condition] = decode_image(told["image"]).astype(float)
        session.close()
    assert frames["dim"].mean() < 0.8 * frames[None].mean()
    with pytest.raises(ValueError, match="condition must be one of"):
        check_condition("dusk", ["2000003"])
    with pytest.raises(ValueError, match="for road-network rooms"):
        serve(["loop"], port=0, condition="dim")
