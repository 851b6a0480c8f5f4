"""MCAP episode format: exact round trip, viewer compatibility, errors, atomicity."""

import json
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from foxglove_schemas_protobuf.CameraCalibration_pb2 import CameraCalibration
from foxglove_schemas_protobuf.CompressedImage_pb2 import CompressedImage
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.JointStates_pb2 import JointStates
from google.protobuf.descriptor_pb2 import FileDescriptorSet
from mcap.reader import make_reader
from mcap.writer import Writer

from pipeline.artifacts import mcap_episode
from pipeline.artifacts.episode import (
    Episode,
    EpisodeMeta,
    Event,
    ImageStream,
    Stream,
    TransformStream,
)
from pipeline.artifacts.errors import ArtifactError, MissingArtifactError
from pipeline.artifacts.mcap_episode import (
    EpisodeWriter,
    read_episode,
    read_episode_meta,
    to_ns,
    write_episode,
)

FOXGLOVE = {
    "foxglove.FrameTransforms": FrameTransforms,
    "foxglove.CompressedImage": CompressedImage,
    "foxglove.CameraCalibration": CameraCalibration,
    "foxglove.JointStates": JointStates,
}
MJCF = '<mujoco model="scene"><!-- ü --><worldbody/></mujoco>'


def make_episode(seed: int = 0) -> Episode:
    rng = np.random.default_rng(seed)
    n, b = 40, 3
    # Irregular times and awkward float64 values: anything lossy (float32, %g) would show.
    t = np.cumsum(rng.uniform(0.001, 0.03, n))
    qpos = rng.standard_normal((n, 5)) * 10.0 ** rng.integers(-8, 8, (n, 5))
    qpos[0] = [1 / 3, -0.0, 5e-324, 1.7976931348623157e308, -1e-300]
    quat = rng.standard_normal((n, b, 4))
    quat /= np.linalg.norm(quat, axis=-1, keepdims=True)
    y, x = np.mgrid[0:12, 0:16]
    frames = np.stack([np.stack([x * 16 + k, y * 20, np.full_like(x, 40 * k)], -1) for k in range(5)]).astype(
        np.uint8
    )
    return Episode(
        meta=EpisodeMeta(
            task="box_lift",
            seed=seed,
            config={"task": {"name": "box_lift", "mass": 2.0}, "profile": "smoke", "n": [1, 2]},
            model_hash="sha256:abc",
            kinematic=True,
            rates={"physics_hz": 500, "state_hz": 50, "dataset_hz": 25},
            extra={"success": True, "notes": None},
        ),
        mjcf=MJCF,
        streams={
            # 1-DoF joints by name, a free joint's columns with a suffix (not in /joint_states)
            "/state/qpos": Stream(t, qpos, ["base:x", "base:qw", "knee", "hip", "elbow"]),
            "/action": Stream(t[::2], rng.standard_normal((n // 2, 2)), ["vx", "yaw_rate"]),
        },
        transforms=TransformStream(t, ["pelvis", "left_palm", "box"], rng.standard_normal((n, b, 3)), quat),
        images={"head": ImageStream(t[::8], frames, "head", fovy_deg=90.0)},
        events=[
            Event("/contacts", float(t[3]), {"a": "left_palm", "b": "box", "force": 12.5}),
            Event("/skills", float(t[0]), {"name": "reach", "ids": [1, 2], "nested": {"k": 1}}),
            Event("/contacts", float(t[3]), {"a": "right_palm", "b": "box", "force": 0.0}),
        ],
    )


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    ep = make_episode()
    path = tmp_path_factory.mktemp("mcap") / "episode.mcap"
    write_episode(path, ep)
    return ep, path


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def test_round_trip_exact(written):
    ep, path = written
    got = read_episode(path)
    assert got.meta == ep.meta
    assert got.mjcf == MJCF
    assert set(got.streams) == set(ep.streams)
    for topic, s in ep.streams.items():
        r = got.streams[topic]
        assert r.names == s.names
        assert r.data.dtype == np.float64
        assert np.array_equal(bits(r.t), bits(s.t)), topic  # bit-exact, -0.0 included
        assert np.array_equal(bits(r.data), bits(s.data)), topic
    tf, rtf = ep.transforms, got.transforms
    assert rtf.names == tf.names and rtf.parent == "world"
    assert np.array_equal(rtf.pos, tf.pos)
    assert np.array_equal(rtf.quat_wxyz, tf.quat_wxyz)  # wxyz -> xyzw -> wxyz loses nothing
    assert np.array_equal(rtf.t, tf.t)  # shares the state's times, so exact
    im, rim = ep.images["head"], got.images["head"]
    assert rim.frame_id == "head" and rim.fovy_deg == 90.0
    assert rim.frames.dtype == np.uint8 and np.array_equal(rim.frames, im.frames)  # PNG lossless
    assert np.array_equal(rim.t, im.t)
    assert got.events == ep.events


def test_plain_mcap_reader_and_published_schemas(written):
    ep, path = written
    counts: Counter[str] = Counter()
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        assert reader.get_header().profile == "hoiforge"
        last_log_time = -1
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            counts[channel.topic] += 1
            assert message.log_time == message.publish_time
            assert message.log_time >= last_log_time  # written interleaved in time order
            last_log_time = message.log_time
            if schema.encoding == "protobuf":
                assert channel.message_encoding == "protobuf"
                fds = FileDescriptorSet.FromString(schema.data)
                assert any(m.name == schema.name.split(".")[-1] for f_ in fds.file for m in f_.message_type)
                msg = FOXGLOVE[schema.name].FromString(message.data)
                _check_foxglove(ep, channel.topic, msg, message.log_time)
            else:
                assert (schema.encoding, channel.message_encoding) == ("jsonschema", "json")
                obj = json.loads(message.data)
                validate(obj, json.loads(schema.data))
                foxglove_parsable(json.loads(schema.data))
                assert message.log_time == to_ns(obj["t"])
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        attachments = {a.name: a for a in reader.iter_attachments()}
    assert json.loads(metadata["hoiforge.episode"]["schema_version"]) == "1.0"
    assert json.loads(metadata["hoiforge.episode"]["task"]) == "box_lift"
    assert attachments["scene.xml"].media_type == "application/xml"
    assert attachments["scene.xml"].data.decode() == MJCF
    assert counts == {
        "/state/qpos": 40,
        "/action": 20,
        "/tf": 40,
        "/camera/head": 5,
        "/camera/head/calibration": 5,
        "/joint_states": 40,
        "/contacts": 2,
        "/skills": 1,
    }


def _check_foxglove(ep: Episode, topic: str, msg, log_time: int) -> None:
    if topic == "/tf":
        i = int(np.searchsorted([to_ns(t) for t in ep.transforms.t], log_time))
        assert [ft.child_frame_id for ft in msg.transforms] == ep.transforms.names
        for j, ft in enumerate(msg.transforms):
            assert ft.parent_frame_id == "world"
            assert ft.timestamp.seconds * 10**9 + ft.timestamp.nanos == log_time
            w, x, y, z = ep.transforms.quat_wxyz[i, j]
            assert (ft.rotation.x, ft.rotation.y, ft.rotation.z, ft.rotation.w) == (x, y, z, w)
            assert (ft.translation.x, ft.translation.y, ft.translation.z) == tuple(ep.transforms.pos[i, j])
    elif topic == "/joint_states":
        qpos = ep.streams["/state/qpos"]
        i = int(np.searchsorted([to_ns(t) for t in qpos.t], log_time))
        assert msg.timestamp.seconds * 10**9 + msg.timestamp.nanos == log_time
        assert [(j.name, j.position) for j in msg.joints] == [
            (n, qpos.data[i, qpos.names.index(n)]) for n in ("knee", "hip", "elbow")
        ]
    elif topic == "/camera/head/calibration":
        # 90 degrees vertical on 12 rows: f = 6 px; the principal point is the image centre
        assert (msg.frame_id, msg.width, msg.height) == ("head", 16, 12)
        assert np.allclose(msg.K, [6, 0, 7.5, 0, 6, 5.5, 0, 0, 1])
        assert np.allclose(msg.P, [6, 0, 7.5, 0, 0, 6, 5.5, 0, 0, 0, 1, 0])
        assert msg.distortion_model == "plumb_bob" and list(msg.R) == [1, 0, 0, 0, 1, 0, 0, 0, 1]
        assert msg.timestamp.seconds * 10**9 + msg.timestamp.nanos == log_time
    else:
        assert topic == "/camera/head"
        assert msg.format == "png" and msg.frame_id == "head"
        assert msg.data[:8] == b"\x89PNG\r\n\x1a\n"


def validate(obj, schema, where="$"):
    """A tiny JSON-schema validator covering the keywords the episode schemas use."""
    kinds = {
        "object": dict,
        "array": list,
        "string": str,
        "boolean": bool,
        "null": type(None),
        "number": (int, float),
        "integer": int,
    }
    if schema is False:
        raise AssertionError(f"{where}: no value allowed")
    if "type" in schema:
        ok = isinstance(obj, kinds[schema["type"]])
        if schema["type"] in ("number", "integer") and isinstance(obj, bool):
            ok = False
        assert ok, f"{where}: {obj!r} is not {schema['type']}"
    if isinstance(obj, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", []):
            assert key in obj, f"{where}: missing {key}"
        for key, value in obj.items():
            if key in props:
                validate(value, props[key], f"{where}.{key}")
            else:
                assert schema.get("additionalProperties", True) is not False, f"{where}.{key}"
    if isinstance(obj, list):
        assert len(obj) >= schema.get("minItems", 0), where
        assert len(obj) <= schema.get("maxItems", len(obj)), where
        prefix = schema.get("prefixItems", [])
        for i, value in enumerate(obj):
            sub = prefix[i] if i < len(prefix) else schema.get("items", {})
            validate(value, sub, f"{where}[{i}]")


def foxglove_parsable(schema, where="$"):
    """Mirrors the rules of Foxglove's JSON-schema parser (mcap-support parseJsonSchema)."""
    assert schema["type"] == "object" and isinstance(schema.get("properties"), dict), where
    for name, field in schema["properties"].items():
        if field["type"] == "object":
            foxglove_parsable(field, f"{where}.{name}")
        elif field["type"] == "array":
            items = field.get("items")
            assert isinstance(items, dict), f"{where}.{name}: items must be a schema"
            assert items.get("type") in {"boolean", "string", "number", "integer", "object"}
        else:
            assert field["type"] in {"boolean", "string", "number", "integer"}, f"{where}.{name}"


def test_validator_rejects(written):
    schema = mcap_episode.stream_json_schema("/x", ["a", "b"])
    validate({"t": 0.0, "data": [1.0, 2]}, schema)
    for bad in (
        {"t": 0.0, "data": [1.0]},
        {"t": 0.0, "data": [1.0, "2"]},
        {"data": [1, 2]},
        {"t": 0.0, "data": [1, 2], "x": 1},
        {"t": True, "data": [1, 2]},
    ):
        with pytest.raises(AssertionError):
            validate(bad, schema)


def test_meta_only(written):
    ep, path = written
    assert read_episode_meta(path) == ep.meta


def test_without_images(written):
    ep, path = written
    got = read_episode(path, images=False)
    assert ep.images and got.images == {}
    assert np.array_equal(got.streams["/state/qpos"].data, ep.streams["/state/qpos"].data)
    assert got.meta == ep.meta


def test_jpeg_and_lz4(tmp_path):
    ep = make_episode(1)
    path = write_episode(tmp_path / "e.mcap", ep, image_format="jpeg", jpeg_quality=95, compression="lz4")
    got = read_episode(path)
    a, b = got.images["head"].frames.astype(int), ep.images["head"].frames.astype(int)
    assert a.shape == b.shape
    assert np.abs(a - b).mean() < 4.0  # lossy but close on smooth images
    assert np.array_equal(got.streams["/state/qpos"].data, ep.streams["/state/qpos"].data)
    with open(path, "rb") as f:
        for _, _channel, message in make_reader(f).iter_messages(topics=["/camera/head"]):
            assert CompressedImage.FromString(message.data).format == "jpeg"


def test_times_not_shared_with_a_stream_have_ns_resolution(tmp_path):
    t = np.array([0.1, 1 / 3, 2.0000000001234])
    quat = np.tile([1.0, 0, 0, 0], (3, 1, 1))
    ep = Episode(EpisodeMeta("t", 0), transforms=TransformStream(t, ["b"], np.zeros((3, 1, 3)), quat))
    got = read_episode(write_episode(tmp_path / "e.mcap", ep))
    assert np.max(np.abs(got.transforms.t - t)) <= 0.5e-9
    assert got.streams == {} and got.images == {} and got.events == [] and got.mjcf == ""


def test_streaming_writer(tmp_path):
    path = tmp_path / "stream.mcap"
    names = ["a", "b"]
    quat = np.array([[1.0, 0.0, 0.0, 0.0]])
    with EpisodeWriter(path, EpisodeMeta("t", 3)) as w:
        with pytest.raises(ValueError, match="column names"):
            w.add_stream_sample("/state/qpos", 0.0, [1.0, 2.0])
        for i in range(10):
            w.add_stream_sample("/state/qpos", i * 0.02, np.float32([i, -i]), names if i == 0 else None)
            w.add_event("/skills", i * 0.02, {"i": i})
            w.add_transforms_sample(i * 0.02, ["box"], [[0.0, 0.0, i]], quat)
            w.add_image("head", i * 0.02, np.full((4, 6, 3), i, dtype=np.uint8))
        with pytest.raises(ValueError, match="not increasing"):
            w.add_stream_sample("/state/qpos", 0.1, [0.0, 0.0])
        with pytest.raises(ValueError, match="NaN"):
            w.add_stream_sample("/state/qpos", 1.0, [np.nan, 0.0])
        with pytest.raises(ValueError, match="shape"):
            w.add_stream_sample("/state/qpos", 2.0, [0.0])
        with pytest.raises(ValueError, match="already carries stream messages"):
            w.add_event("/state/qpos", 3.0, {})
        with pytest.raises(ValueError, match="same at every time step"):
            w.add_transforms_sample(3.0, ["pelvis"], [[0.0, 0.0, 0.0]], quat)
        with pytest.raises(ValueError, match="frame shape"):
            w.add_image("head", 3.0, np.zeros((5, 6, 3), dtype=np.uint8))
        w.add_stream_sample("/state/qpos", 1.0, [10.0, -10.0])  # rejected samples changed nothing
        w.meta.extra["success"] = False  # metadata is written on close
        assert not path.exists()
    got = read_episode(path)
    assert got.meta.extra == {"success": False} and got.meta.seed == 3
    np.testing.assert_array_equal(got.streams["/state/qpos"].data[:, 1], -np.arange(11.0))
    assert [e.payload["i"] for e in got.events] == list(range(10))
    np.testing.assert_array_equal(got.transforms.pos[:, 0, 2], np.arange(10.0))
    assert np.array_equal(got.transforms.t, got.streams["/state/qpos"].t[:10])
    assert got.images["head"].frames.shape == (10, 4, 6, 3)


def test_exception_mid_write_leaves_nothing(tmp_path):
    path = tmp_path / "sub" / "episode.mcap"
    with (
        pytest.raises(RuntimeError, match="sim crashed"),
        EpisodeWriter(path, EpisodeMeta("t", 0)) as w,
    ):
        w.add_stream_sample("/state/qpos", 0.0, [1.0], ["a"])
        raise RuntimeError("sim crashed")
    assert list(path.parent.iterdir()) == []
    # An existing episode survives a failed rewrite.
    write_episode(path, make_episode())
    before = path.read_bytes()
    with pytest.raises(RuntimeError), EpisodeWriter(path, EpisodeMeta("t", 0)):
        raise RuntimeError("again")
    assert path.read_bytes() == before
    assert [p.name for p in path.parent.iterdir()] == ["episode.mcap"]


# -- errors ----------------------------------------------------------------------------------


def assert_one_line(err: ArtifactError, path: Path, *words: str) -> None:
    msg = str(err)
    assert "\n" not in msg
    assert msg.startswith(f"{path}: "), msg
    for word in words:
        assert word in msg, msg


@pytest.mark.parametrize("reader", [read_episode, read_episode_meta])
def test_missing_file(tmp_path, reader):
    path = tmp_path / "nope.mcap"
    with pytest.raises(MissingArtifactError) as info:
        reader(path)
    assert_one_line(info.value, path, "missing input artifact")


@pytest.mark.parametrize("reader", [read_episode, read_episode_meta])
@pytest.mark.parametrize(
    ("content", "words"),
    [(b"", ["empty file"]), (b"<mujoco/>\n" * 20, ["not an MCAP", "bad magic"])],
)
def test_foreign_file(tmp_path, reader, content, words):
    path = tmp_path / "episode.mcap"
    path.write_bytes(content)
    with pytest.raises(ArtifactError) as info:
        reader(path)
    assert_one_line(info.value, path, *words)


@pytest.mark.parametrize("reader", [read_episode, read_episode_meta])
def test_truncated(written, tmp_path, reader):
    _, src = written
    data = src.read_bytes()
    path = tmp_path / "episode.mcap"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ArtifactError) as info:
        reader(path)
    assert_one_line(info.value, path, "truncated MCAP (no footer)")


def test_corrupted_bytes_mid_file(written, tmp_path):
    _, src = written
    data = bytearray(src.read_bytes())
    mid = len(data) // 3
    data[mid : mid + 64] = bytes(64)
    path = tmp_path / "episode.mcap"
    path.write_bytes(bytes(data))
    with pytest.raises(ArtifactError) as info:
        read_episode(path)
    assert_one_line(info.value, path, "corrupt MCAP")


@pytest.mark.parametrize("reader", [read_episode, read_episode_meta])
def test_foreign_mcap(tmp_path, reader):
    path = tmp_path / "ros.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2")
        sid = w.register_schema("std_msgs/String", "jsonschema", b"{}")
        cid = w.register_channel("/chatter", "json", sid)
        w.add_message(cid, log_time=1, data=b'{"data": "hi"}', publish_time=1)
        w.finish()
    with pytest.raises(ArtifactError) as info:
        reader(path)
    assert_one_line(info.value, path, "not a hoiforge episode", "hoiforge.episode")


def test_unsupported_schema_version(tmp_path, monkeypatch):
    path = tmp_path / "future.mcap"
    with monkeypatch.context() as m:
        m.setattr(mcap_episode, "SCHEMA_VERSION", "2.0")
        write_episode(path, Episode(EpisodeMeta("t", 0)))
    for reader in (read_episode, read_episode_meta):
        with pytest.raises(ArtifactError) as info:
            reader(path)
        assert_one_line(info.value, path, "unsupported schema_version '2.0'")
