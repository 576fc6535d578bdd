"""Messages and settings of the nodes: round trips, refusals, clear errors (no processes)."""

from __future__ import annotations

import msgspec
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.dialogue.ports import SeenObject
from teachbot.nodes.config import NodesSettings, load_nodes_settings
from teachbot.nodes.messages import (
    Answer,
    Call,
    Frame,
    decode,
    encode,
    from_wire,
    to_wire,
)
from teachbot.types import ActionResult, BaseMotion

names = st.one_of(st.none(), st.text(max_size=12))
unit = st.floats(0, 1, allow_nan=False)
seen = st.builds(SeenObject, id=st.text(min_size=1, max_size=8), colour=names, shape=names,
                 position=st.tuples(unit, unit), area=unit, size=names,
                 features=st.tuples(st.integers(0, 99)), kind=names)


@settings(max_examples=60, deadline=None)
@given(obj=seen, result=st.builds(ActionResult, name=st.text(max_size=8), ok=st.booleans(),
                                  cause=names, target=names, imagined=st.booleans()))
def test_port_values_survive_the_wire(obj, result):
    call = decode(encode(Call(method="put", args=to_wire(["table", obj, result]))), Call)
    place, back, result_back = from_wire(call.args)
    assert place == "table" and back == obj and result_back == result
    assert isinstance(back.position, tuple) and isinstance(back.features, tuple)


@settings(max_examples=40, deadline=None)
@given(h=st.integers(1, 6), w=st.integers(1, 6), seed=st.integers(0, 2**16))
def test_views_and_frames_survive_the_wire_bit_for_bit(h, w, seed):
    import numpy as np

    from teachbot.nodes.sim import frame_message, robot_frame
    from teachbot.robot.base import CameraIntrinsics
    from teachbot.robot.base import Frame as RobotFrame
    from teachbot.types import RoiPic

    rng = np.random.default_rng(seed)
    roi = RoiPic(rng.integers(0, 256, (h, w, 3), dtype=np.uint8), rng.random((h, w)) > 0.5)
    wire = msgspec.msgpack.decode(msgspec.msgpack.encode(to_wire([roi])))
    (back,) = from_wire(wire)
    assert back.image.dtype == np.uint8 and np.array_equal(back.image, roi.image)
    assert back.mask.dtype == bool and np.array_equal(back.mask, roi.mask)
    depth = rng.random((h, w)).astype(np.float32)
    depth[0, 0] = np.inf  # nothing hit there
    frame = RobotFrame("scene", roi.image, depth, CameraIntrinsics(1.5, 1.5, w / 2, h / 2, w, h),
                       rng.random((4, 4)), 2.25)
    message = decode(encode(frame_message(frame, seq=7)), Frame)
    again = robot_frame(message)
    assert np.array_equal(again.rgb, frame.rgb) and np.array_equal(again.depth, frame.depth)
    assert np.array_equal(again.pose, frame.pose) and again.intrinsics == frame.intrinsics
    assert again.time == 2.25 and again.camera == "scene"


@settings(max_examples=60, deadline=None)
@given(spec=st.one_of(
    st.lists(st.one_of(st.text(max_size=8), st.integers(-3, 9), st.binary(max_size=16),
                       st.lists(st.integers(-2, 5), max_size=3)), max_size=4),
    st.integers(), st.text(max_size=8)))
def test_garbage_arrays_give_a_clear_error(spec):
    try:
        from_wire({"__nd__": spec})
    except ValueError as exc:
        assert "array" in str(exc)


def test_arrays_of_other_types_may_not_travel():
    import numpy as np

    with pytest.raises(ValueError, match="may not travel"):
        to_wire(np.array(["a"], dtype=object))
    with pytest.raises(ValueError, match="may not travel"):
        from_wire({"__nd__": ["object", [1], b"x"]})
    with pytest.raises(ValueError, match="message 'Call' may not travel"):
        from_wire({"__msg__": "Call", "method": "x"})


def test_store_snapshots_survive_the_wire():
    from teachbot.knowledge.store.records import ObjectInfo, PlaceAnswer

    info = ObjectInfo(3, "ball", "red", "circle", None, "signature:red/circle", "boathouse",
                      "told", None)
    answer = PlaceAnswer(info, ("boathouse", "house"), "told", None)
    assert from_wire(msgspec.msgpack.decode(msgspec.msgpack.encode(to_wire(answer)))) == answer
    motion = BaseMotion("left", 90.0)
    assert from_wire(to_wire([motion])) == [motion]


@settings(max_examples=60, deadline=None)
@given(junk=st.binary(max_size=64))
def test_garbage_bytes_give_a_clear_error(junk):
    for kind in (Call, Answer, Frame):
        try:
            decode(junk, kind)
        except ValueError as exc:
            assert kind.__name__ in str(exc) or "version" in str(exc)


def test_unknown_types_and_versions_are_refused():
    with pytest.raises(ValueError, match="may not travel"):
        from_wire({"__dc__": "Popen", "args": ["rm"]})
    with pytest.raises(ValueError, match="schema version 99"):
        decode(encode(Call(method="x", v=99)), Call)


def test_settings_from_toml_env_and_checks(tmp_path):
    path = tmp_path / "nodes.toml"
    path.write_text('[nodes]\nrobot = "r2"\nbase_port = 9000\nconnect = ["tcp/10.0.0.2:7447"]\n')
    s = load_nodes_settings(path, environ={"TEACHBOT_NODES_TIMEOUT_S": "0.5"})
    assert (s.robot, s.base_port, s.connect, s.timeout_s) == ("r2", 9000, ("tcp/10.0.0.2:7447",),
                                                               0.5)
    assert s.endpoint_of("knowledge") == "tcp/127.0.0.1:9000"
    assert NodesSettings().host == "127.0.0.1" and not NodesSettings().multicast_scouting
    path.write_text("[nodes]\nport = 1\n")
    with pytest.raises(ValueError, match="unknown setting"):
        load_nodes_settings(path)
    with pytest.raises(ValueError, match="tcp/HOST:PORT"):
        NodesSettings(connect=("10.0.0.2",))
    with pytest.raises(ValueError, match="go together"):
        NodesSettings(user="robot")
    with pytest.raises(ValueError, match="unknown node"):
        NodesSettings().port_of("brain")
    from teachbot.nodes.base import NodeOptions

    with pytest.raises(ValueError, match="camera is not split"):
        NodeOptions(scene="camera:0")
    assert NodeOptions(scene="sim", seed=3).seed == 3  # the simulator is split now


def test_the_project_settings_file_may_hold_the_nodes_section(tmp_path):
    import argparse

    from teachbot.config import load_settings
    from teachbot.nodes.options import nodes_config_file

    path = tmp_path / "teachbot.toml"
    path.write_text('[vision]\nmin_area_fraction = 0.001\n\n[nodes]\nrobot = "kitchen"\n'
                    'timeout_s = 2.5\n')
    assert load_settings(path).vision.min_area_fraction == 0.001  # [nodes] is not refused
    args = argparse.Namespace(config=str(path), nodes_config=None)
    nodes = load_nodes_settings(nodes_config_file(args))
    assert (nodes.robot, nodes.timeout_s) == ("kitchen", 2.5)
    other = tmp_path / "nodes.toml"
    other.write_text('[nodes]\nrobot = "garage"\n')
    args.nodes_config = str(other)  # --nodes-config wins
    assert load_nodes_settings(nodes_config_file(args)).robot == "garage"
    path.write_text('[nodes]\nrobot_name = "kitchen"\n')
    with pytest.raises(ValueError, match="robot_name"):
        load_nodes_settings(nodes_config_file(argparse.Namespace(config=str(path))))


def test_zenoh_config_sets_access_and_loopback():
    from teachbot.nodes.bus import zenoh_config

    config = zenoh_config(NodesSettings(user="robot", password="s3cret"),
                          listen=["tcp/127.0.0.1:7447"], connect=[])
    text = str(config)
    assert "s3cret" in text and '"peer"' in text
    with pytest.raises(ValueError, match="TLS needs an existing file"):
        zenoh_config(NodesSettings(tls_root_ca="missing.pem"), listen=[], connect=[])


def test_not_answering_names_the_part():
    from teachbot.nodes.dialogue import not_answering

    assert "my camera is not answering" in not_answering(["camera"], "en")
    assert "الكاميرا" in not_answering(["camera"], "ar")


def test_memory_transactions_commit_whole_or_not_at_all(tmp_path):
    from teachbot.nodes.bus import TransactionLost
    from teachbot.nodes.knowledge import SharedMemory

    memory = SharedMemory(f"sqlite:///{tmp_path / 'm.db'}")
    add = memory.method("add_place")
    memory.begin(7)
    add("boathouse", _txn=7)
    memory.rollback(7)
    assert not any(p[0] == "boathouse" for p in memory.store.places())
    memory.begin(8)
    add("greenhouse", _txn=8)
    with pytest.raises(TransactionLost):  # a call from a turn this process never began
        add("attic", _txn=5)
    memory.commit(8)
    with pytest.raises(TransactionLost):
        memory.commit(8)
    memory.close()
    reopened = SharedMemory(f"sqlite:///{tmp_path / 'm.db'}")
    assert [p[0] for p in reopened.store.places()].count("greenhouse") == 1
    reopened.close()


def test_an_in_memory_store_answers_calls_from_another_thread():
    """``--db sqlite://``: the store lives on its own thread, the node serves on another."""
    import threading

    from teachbot.nodes.knowledge import SharedMemory

    memory = SharedMemory("sqlite://")
    seen: list = []

    def serve() -> None:  # as the node's serving thread does
        memory.begin(1)
        memory.method("add_place")("boathouse", _txn=1)
        memory.commit(1)
        seen.append([p[0] for p in memory.method("places")()])

    worker = threading.Thread(target=serve)
    worker.start()
    worker.join(timeout=30)
    assert seen and "boathouse" in seen[0]
    assert "boathouse" in memory.export()
    memory.close()
