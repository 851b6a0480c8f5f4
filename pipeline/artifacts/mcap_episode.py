"""The MCAP episode format: write and read :class:`~pipeline.artifacts.episode.Episode`.

Layout (``docs/artifacts.md`` is the reference):

- ``/tf``: ``foxglove.FrameTransforms`` (protobuf), one message per time step, one transform
  per body from ``world``; quaternions converted wxyz -> xyzw here and only here.
- ``/camera/<name>``: ``foxglove.CompressedImage`` (protobuf), PNG or JPEG; with the camera's
  field of view, ``/camera/<name>/calibration``: ``foxglove.CameraCalibration`` per frame.
- ``/joint_states``: ``foxglove.JointStates`` (protobuf), derived from ``/state/qpos``: one
  message per sample, the 1-DoF joints' positions by name (readers rebuild nothing from it).
- numeric streams (``/state/qpos``, ``/action``, ...): JSON messages ``{"t", "data"}`` with a
  JSON schema per topic; column names in the channel metadata ``names``.
- events (``/contacts``, ``/skills``, ...): JSON messages ``{"t", "payload"}``.
- metadata record ``hoiforge.episode`` (one JSON value per key), attachment ``scene.xml``
  and, beside it, the files it references as ``assets/<name>`` (``scene_files``), so the
  scene compiles from the episode alone and no path of this machine is in the file.

Log time = publish time = simulation time in integer nanoseconds. JSON messages also carry
``t`` as a float, which the reader uses, so stream times round-trip exactly; protobuf
messages carry only their nanosecond timestamp.
"""

from __future__ import annotations

import contextlib
import heapq
import json
import math
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

import cv2
import numpy as np
import orjson
from foxglove_schemas_protobuf.CameraCalibration_pb2 import CameraCalibration
from foxglove_schemas_protobuf.CompressedImage_pb2 import CompressedImage
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.JointStates_pb2 import JointStates
from google.protobuf.timestamp_pb2 import Timestamp
from mcap.reader import McapReader, make_reader
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer
from mcap_protobuf.schema import build_file_descriptor_set

from pipeline.artifacts import episode as ep
from pipeline.artifacts.atomic import atomic_path, json_default
from pipeline.artifacts.errors import ArtifactError, require_file
from pipeline.artifacts.scene_files import ASSET_DIR, pack_scene, write_scene

# Writers stamp this; read from the module at write time (tests patch it to fake a version).
SCHEMA_VERSION = ep.SCHEMA_VERSION
PROFILE = "hoiforge"
META_NAME = "hoiforge.episode"
SCENE_ATTACHMENT = "scene.xml"
TF_TOPIC = "/tf"
QPOS_TOPIC = "/state/qpos"
JOINTS_TOPIC = "/joint_states"  # foxglove.JointStates, derived from QPOS_TOPIC by the writer
CALIBRATION = "calibration"  # /camera/<name>/calibration
# channel metadata: "stream" | "event" | "transforms" | "image" | "calibration" | "joints"
KIND_KEY = "hoiforge.kind"
STREAM_SCHEMA = "hoiforge.Stream"
EVENT_SCHEMA = "hoiforge.Event"
JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_MAGIC = b"\x89MCAP0\r\n"
_COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}
_PNG_LEVEL = 1  # PNG is lossless at any level; 1 is several times faster to encode than 9
_MEDIA_TYPES = {".stl": "model/stl", ".obj": "model/obj", ".png": "image/png"}


def to_ns(t: float) -> int:
    """Simulation seconds to the integer nanoseconds used for MCAP log/publish times."""
    return round(float(t) * 1e9)


# Foxglove's JSON-schema parser (mcap-support parseJsonSchema) needs "properties" on every
# object and an "items" object with a "type" on every array; it ignores "prefixItems".


def stream_json_schema(topic: str, names: list[str]) -> dict[str, Any]:
    """The JSON schema of the messages of numeric stream ``topic`` with columns ``names``."""
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": f"{STREAM_SCHEMA} {topic}",
        "type": "object",
        "properties": {
            "t": {"type": "number", "description": "simulation time, s"},
            "data": {
                "type": "array",
                "description": "one sample; columns in order: " + ", ".join(names),
                "prefixItems": [{"type": "number", "title": n} for n in names],
                "items": {"type": "number"},
                "minItems": len(names),
                "maxItems": len(names),
            },
        },
        "required": ["t", "data"],
        "additionalProperties": False,
    }


def event_json_schema(topic: str) -> dict[str, Any]:
    """The JSON schema of the messages of event ``topic``."""
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": f"{EVENT_SCHEMA} {topic}",
        "type": "object",
        "properties": {
            "t": {"type": "number", "description": "simulation time, s"},
            "payload": {
                "type": "object",
                "description": "free-form event record",
                "properties": {},
                "additionalProperties": True,
            },
        },
        "required": ["t", "payload"],
        "additionalProperties": False,
    }


def _dumps(obj: Any) -> bytes:
    # Python's float repr round-trips float64 exactly; compact separators keep messages small.
    return json.dumps(obj, separators=(",", ":"), allow_nan=False, default=json_default).encode()


def _timestamp(ns: int) -> Timestamp:
    return Timestamp(seconds=ns // 1_000_000_000, nanos=ns % 1_000_000_000)


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        byte, n = n & 0x7F, n >> 7
        out.append(byte | (0x80 if n else 0))
        if not n:
            return bytes(out)


class _JointStatesEncoder:
    """``foxglove.JointStates`` of a qpos row's 1-DoF joint columns, in protobuf's wire format
    with the names' bytes built once: a third of the cost of building the message (a protobuf
    sub-message per joint per sample tripled the cost of recording qpos). The schema test
    decodes every message with Foxglove's published classes."""

    def __init__(self, cols: list[str]):
        self.columns = np.array([i for i, n in enumerate(cols) if ":" not in n], dtype=np.intp)
        parts, offsets, size = [], [], 0
        for i in self.columns:
            name = cols[i].encode()
            # JointState: name = 1 (length-delimited), position = 2 (64-bit)
            inner = b"\x0a" + _varint(len(name)) + name + b"\x11"
            head = b"\x12" + _varint(len(inner) + 8) + inner  # JointStates.joints = 2
            offsets.append(size + len(head))
            parts.append(head + bytes(8))
            size += len(head) + 8
        self._template = np.frombuffer(b"".join(parts), dtype=np.uint8)
        self._at = (np.array(offsets, dtype=np.intp)[:, None] + np.arange(8)).ravel()

    def encode(self, ns: int, row: np.ndarray) -> bytes:
        stamp = _timestamp(ns).SerializeToString()
        buf = self._template.copy()
        buf[self._at] = np.ascontiguousarray(row[self.columns], dtype="<f8").view(np.uint8)
        return b"\x0a" + _varint(len(stamp)) + stamp + buf.tobytes()  # JointStates.timestamp = 1


class EpisodeWriter:
    """Streams an episode to an MCAP file, sample by sample; the file appears on success only.

    Use as a context manager. Samples of one topic must come in strictly increasing time
    (events: non-decreasing); topics may interleave freely. ``meta`` and ``mjcf`` are written
    on close, so they may be updated while recording (e.g. ``w.meta.extra["success"] = True``).

    Example:
        >>> with EpisodeWriter(path, meta, mjcf=xml) as w:
        ...     w.add_stream_sample("/state/qpos", t, qpos, names=joint_names)
        ...     w.add_transforms_sample(t, body_names, pos, quat_wxyz)
        ...     w.add_image("head", t, rgb)
        ...     w.add_event("/contacts", t, {"a": "left_palm", "b": "box"})
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        meta: ep.EpisodeMeta,
        mjcf: str = "",
        mjcf_files: dict[str, bytes] | None = None,
        *,
        image_format: Literal["png", "jpeg"] = "png",
        jpeg_quality: int = 90,
        compression: Literal["zstd", "lz4", "none"] = "zstd",
        chunk_size: int = 1 << 20,
        joint_states: bool = True,
    ):
        if image_format not in ("png", "jpeg"):
            raise ValueError(f"image_format must be 'png' or 'jpeg', got {image_format!r}")
        if compression not in _COMPRESSION:
            raise ValueError(f"compression must be one of {sorted(_COMPRESSION)}")
        self.path = Path(path)
        self.meta = meta
        self.mjcf = mjcf
        self.mjcf_files = dict(mjcf_files or {})
        self.image_format = image_format
        self.jpeg_quality = int(jpeg_quality)
        self._compression = compression
        self._chunk_size = chunk_size
        self._stack: contextlib.ExitStack | None = None
        self._writer: Writer | None = None
        self._schemas: dict[tuple[str, str, bytes], int] = {}
        self._channels: dict[str, tuple[str, int]] = {}  # topic -> (kind, channel id)
        self._names: dict[str, list[str]] = {}  # stream topic (or /tf) -> column / body names
        self._shapes: dict[str, tuple[int, ...]] = {}  # camera topic -> frame shape
        self._last_t: dict[str, float] = {}
        self._joints: _JointStatesEncoder | None = None
        self._joint_states = joint_states  # off: no /joint_states (an intermediate file)

    # -- lifecycle ---------------------------------------------------------------------------

    def __enter__(self) -> EpisodeWriter:
        stack = contextlib.ExitStack()
        try:
            tmp = stack.enter_context(atomic_path(self.path))
            f = stack.enter_context(open(tmp, "wb"))
            self._writer = Writer(f, chunk_size=self._chunk_size, compression=_COMPRESSION[self._compression])
            self._writer.start(profile=PROFILE, library=f"hoiforge {LIBRARY_IDENTIFIER}")
        except BaseException:
            # Hand the exception to atomic_path so it discards, rather than commits, the file.
            if not stack.__exit__(*sys.exc_info()):
                raise
        self._stack = stack
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        stack = self._stack
        if stack is None:
            return False
        try:
            if exc_type is not None:
                # Passing the exception into atomic_path removes the temporary file.
                return bool(stack.__exit__(exc_type, exc, tb))
            with stack:  # an error while finishing also reaches atomic_path: file discarded
                self._finish()
            return False
        finally:
            self._stack = None
            self._writer = None

    def _finish(self) -> None:
        w = self._require_open()
        fields = self.meta.to_dict()
        fields["schema_version"] = SCHEMA_VERSION
        w.add_metadata(
            META_NAME,
            {
                k: json.dumps(v, sort_keys=True, allow_nan=False, default=json_default)
                for k, v in fields.items()
            },
        )
        if self.mjcf:
            xml, files = pack_scene(self.mjcf, self.mjcf_files)
            # log/create time 0: the bytes depend on the episode only, not on when it was written
            w.add_attachment(0, 0, SCENE_ATTACHMENT, "application/xml", xml.encode())
            for name, data in files.items():
                media = _MEDIA_TYPES.get(Path(name).suffix.lower(), "application/octet-stream")
                w.add_attachment(0, 0, name, media, data)
        w.finish()

    def _require_open(self) -> Writer:
        if self._writer is None or self._stack is None:
            raise RuntimeError("EpisodeWriter is not open; use it as a context manager")
        return self._writer

    # -- registration ------------------------------------------------------------------------

    def _schema(self, name: str, encoding: str, data: bytes) -> int:
        key = (encoding, name, data)
        if key not in self._schemas:
            self._schemas[key] = self._require_open().register_schema(name, encoding, data)
        return self._schemas[key]

    def _protobuf_schema(self, cls: Any) -> int:
        fds = build_file_descriptor_set(cls).SerializeToString()
        return self._schema(cls.DESCRIPTOR.full_name, "protobuf", fds)

    def _channel(self, topic: str, kind: str, make: Any) -> int:
        if topic in self._channels:
            known, channel = self._channels[topic]
            if known != kind:
                raise ValueError(f"topic {topic!r} already carries {known} messages, not {kind}")
            return channel
        schema_id, encoding, metadata = make()
        metadata = {KIND_KEY: kind, **metadata}
        channel = self._require_open().register_channel(topic, encoding, schema_id, metadata)
        self._channels[topic] = (kind, channel)
        return channel

    def _check_time(self, topic: str, t: float, strict: bool = True) -> int:
        t = float(t)
        if not math.isfinite(t) or t < 0:
            raise ValueError(f"{topic}: time must be finite and >= 0, got {t!r}")
        last = self._last_t.get(topic)
        if last is not None and (t <= last if strict else t < last):
            raise ValueError(f"{topic}: time {t!r} after {last!r} is not increasing")
        return to_ns(t)

    def _put(self, topic: str, channel: int, t: float, ns: int, data: bytes) -> None:
        # State is committed only here, so a rejected sample leaves the writer as it was.
        self._require_open().add_message(channel, log_time=ns, data=data, publish_time=ns)
        self._last_t[topic] = float(t)

    # -- samples -----------------------------------------------------------------------------

    def add_stream_sample(self, topic: str, t: float, row: Any, names: list[str] | None = None) -> None:
        """Adds one sample of a numeric stream.

        Args:
            topic: Stream topic, e.g. ``/state/qpos``.
            t: Simulation seconds.
            row: [D] values (stored as float64, exactly).
            names: D column names; required with the topic's first sample, checked after.
        """
        self._require_open()
        row = np.asarray(row, dtype=np.float64)
        cols = self._names.get(topic)
        if cols is None:
            ep.check_topic(topic)
            if names is None:
                raise ValueError(f"{topic}: the first sample needs the column names")
            cols = [str(n) for n in names]
            if len(set(cols)) != len(cols):
                raise ValueError(f"{topic}: duplicate column names")
        elif names is not None and list(names) != cols:
            raise ValueError(f"{topic}: column names changed mid-episode")
        if row.shape != (len(cols),):
            raise ValueError(f"{topic}: sample shape {row.shape}, expected ({len(cols)},)")
        ns = self._check_time(topic, t)
        # orjson: a tenth of json's time per sample (recording every state of every generation
        # trial), the same shortest round-tripping float text. It writes NaN/inf as null, which
        # a message of numbers holds only then.
        data = orjson.dumps({"t": float(t), "data": np.ascontiguousarray(row)}, option=orjson.OPT_SERIALIZE_NUMPY)
        if b"null" in data:
            raise ValueError(f"{topic}: sample at t={t!r} has NaN/inf, which JSON cannot store")

        def make() -> tuple[int, str, dict[str, str]]:
            schema = json.dumps(stream_json_schema(topic, cols)).encode()
            schema_id = self._schema(STREAM_SCHEMA, "jsonschema", schema)
            return schema_id, "json", {"names": json.dumps(cols)}

        channel = self._channel(topic, "stream", make)
        self._names[topic] = cols
        self._put(topic, channel, t, ns, data)
        if topic == QPOS_TOPIC and self._joint_states:
            self._add_joint_states(t, ns, cols, row)

    def _add_joint_states(self, t: float, ns: int, cols: list[str], row: np.ndarray) -> None:
        """``/joint_states`` for a qpos sample: the columns of 1-DoF joints (hinge, slide),
        named like the joint; free and ball joints' columns (``name:x``, ``name:qw``, ...) are
        in ``/tf`` as their bodies' poses instead."""
        if self._joints is None:
            self._joints = _JointStatesEncoder(cols)
        if not self._joints.columns.size:
            return

        def make() -> tuple[int, str, dict[str, str]]:
            return self._protobuf_schema(JointStates), "protobuf", {}

        channel = self._channel(JOINTS_TOPIC, "joints", make)
        self._put(JOINTS_TOPIC, channel, t, ns, self._joints.encode(ns, row))

    def add_stream(self, topic: str, stream: ep.Stream) -> None:
        """Adds every sample of ``stream`` on ``topic``."""
        for i in range(len(stream)):
            self.add_stream_sample(topic, stream.t[i], stream.data[i], stream.names)

    def add_transforms_sample(
        self,
        t: float,
        names: list[str],
        pos: Any,
        quat_wxyz: Any,
        parent: str = "world",
    ) -> None:
        """Adds the poses of B bodies at time ``t`` as one ``foxglove.FrameTransforms``.

        Args:
            t: Simulation seconds.
            names: B body (child frame) names.
            pos: [B, 3] positions in ``parent``, metres.
            quat_wxyz: [B, 4] orientations, wxyz (converted to Foxglove's xyzw here).
            parent: Parent frame id.
        """
        self._require_open()
        pos = np.asarray(pos, dtype=np.float64)
        quat = np.asarray(quat_wxyz, dtype=np.float64)
        names = [str(n) for n in names]
        known = self._names.get(TF_TOPIC)
        if known is None and len(set(names)) != len(names):
            raise ValueError(f"{TF_TOPIC}: duplicate body names")
        if known is not None and names != known:
            raise ValueError(f"{TF_TOPIC}: the body set must be the same at every time step")
        if pos.shape != (len(names), 3) or quat.shape != (len(names), 4):
            raise ValueError(f"{TF_TOPIC}: pos {pos.shape} / quat {quat.shape} for {len(names)} bodies")
        ns = self._check_time(TF_TOPIC, t)
        stamp = _timestamp(ns)
        msg = FrameTransforms()
        for name, p, q in zip(names, pos.tolist(), quat.tolist(), strict=True):
            ft = msg.transforms.add()
            ft.timestamp.CopyFrom(stamp)
            ft.parent_frame_id = parent
            ft.child_frame_id = name
            ft.translation.x, ft.translation.y, ft.translation.z = p
            ft.rotation.w, ft.rotation.x, ft.rotation.y, ft.rotation.z = q

        def make() -> tuple[int, str, dict[str, str]]:
            return self._protobuf_schema(FrameTransforms), "protobuf", {}

        channel = self._channel(TF_TOPIC, "transforms", make)
        self._names[TF_TOPIC] = names
        self._put(TF_TOPIC, channel, t, ns, msg.SerializeToString())

    def add_transforms(self, transforms: ep.TransformStream) -> None:
        """Adds every time step of ``transforms``."""
        for i in range(len(transforms)):
            self.add_transforms_sample(
                transforms.t[i],
                transforms.names,
                transforms.pos[i],
                transforms.quat_wxyz[i],
                transforms.parent,
            )

    def add_image(self, camera: str, t: float, frame: np.ndarray, fovy_deg: float | None = None) -> None:
        """Adds one RGB uint8 [H, W, 3] frame of ``camera``, encoded as PNG or JPEG; with the
        camera's vertical field of view ``fovy_deg``, also its ``foxglove.CameraCalibration``
        (so Foxglove's 3D panel places the image in the camera's ``/tf`` frame)."""
        self._require_open()
        frame = np.asarray(frame)
        if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] != 3:
            raise ValueError(
                f"camera {camera}: frame must be uint8 [H, W, 3], got {frame.dtype} {frame.shape}"
            )
        if not camera or "/" in camera:
            raise ValueError(f"camera name {camera!r} must be non-empty without '/'")
        if fovy_deg is not None and not 0.0 < float(fovy_deg) < 180.0:
            raise ValueError(f"camera {camera}: fovy_deg must be in (0, 180), got {fovy_deg!r}")
        topic = ep.camera_topic(camera)
        if self._shapes.get(topic, frame.shape) != frame.shape:
            raise ValueError(f"camera {camera}: frame shape {frame.shape} != {self._shapes[topic]}")
        ns = self._check_time(topic, t)
        bgr = cv2.cvtColor(frame, cv2.COLOR_RGB2BGR)  # OpenCV codecs expect BGR
        if self.image_format == "png":
            ok, buf = cv2.imencode(".png", bgr, [cv2.IMWRITE_PNG_COMPRESSION, _PNG_LEVEL])
        else:
            ok, buf = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality])
        if not ok:
            raise ValueError(f"camera {camera}: {self.image_format} encoding failed")
        msg = CompressedImage(
            timestamp=_timestamp(ns), frame_id=camera, data=buf.tobytes(), format=self.image_format
        )

        def make() -> tuple[int, str, dict[str, str]]:
            return self._protobuf_schema(CompressedImage), "protobuf", {}

        channel = self._channel(topic, "image", make)
        self._shapes[topic] = frame.shape
        self._put(topic, channel, t, ns, msg.SerializeToString())
        if fovy_deg is not None:
            self._add_calibration(camera, t, ns, frame.shape[1], frame.shape[0], float(fovy_deg))

    def _add_calibration(self, camera: str, t: float, ns: int, width: int, height: int, fovy: float) -> None:
        # A pinhole with square pixels, as MuJoCo renders: fovy is vertical; the principal
        # point is the image centre in OpenCV's convention (pixel centres at integers).
        f = 0.5 * height / math.tan(math.radians(fovy) / 2.0)
        cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
        msg = CameraCalibration(
            timestamp=_timestamp(ns), frame_id=camera, width=width, height=height,
            distortion_model="plumb_bob", D=[0.0] * 5, K=[f, 0, cx, 0, f, cy, 0, 0, 1],
            R=[1, 0, 0, 0, 1, 0, 0, 0, 1], P=[f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0],
        )  # fmt: skip
        topic = f"{ep.camera_topic(camera)}/{CALIBRATION}"

        def make() -> tuple[int, str, dict[str, str]]:
            return self._protobuf_schema(CameraCalibration), "protobuf", {"fovy_deg": repr(fovy)}

        channel = self._channel(topic, CALIBRATION, make)
        self._put(topic, channel, t, ns, msg.SerializeToString())

    def add_images(self, camera: str, images: ep.ImageStream) -> None:
        """Adds every frame of ``images`` as camera ``camera``."""
        for i in range(len(images)):
            self.add_image(camera, images.t[i], images.frames[i], images.fovy_deg)

    def add_event(self, topic: str, t: float, payload: dict[str, Any]) -> None:
        """Adds a JSON event (times on one topic must not decrease)."""
        self._require_open()
        ep.check_topic(topic)
        if not isinstance(payload, dict):
            raise ValueError(f"{topic}: event payload must be a dict")
        ns = self._check_time(topic, t, strict=False)
        try:
            data = _dumps({"t": float(t), "payload": payload})
        except (TypeError, ValueError) as e:
            raise ValueError(f"{topic}: event payload at t={t!r} is not JSON: {e}") from e

        def make() -> tuple[int, str, dict[str, str]]:
            schema = json.dumps(event_json_schema(topic)).encode()
            return self._schema(EVENT_SCHEMA, "jsonschema", schema), "json", {}

        self._put(topic, self._channel(topic, "event", make), t, ns, data)


def _timeline(k: int, times: np.ndarray) -> Iterator[tuple[float, int, int]]:
    return ((float(t), k, i) for i, t in enumerate(times.tolist()))


def write_episode(
    path: str | os.PathLike[str],
    episode: ep.Episode,
    image_format: Literal["png", "jpeg"] = "png",
    jpeg_quality: int = 90,
    compression: Literal["zstd", "lz4", "none"] = "zstd",
) -> Path:
    """Writes ``episode`` to ``path`` atomically, messages interleaved in time order.

    Returns:
        ``path`` as a ``Path``.
    """
    # (kind, key, times) per source; heapq.merge interleaves their samples by time so viewers
    # and time-ordered readers stream the file front to back.
    sources: list[tuple[str, str, np.ndarray]] = [
        ("stream", topic, s.t) for topic, s in episode.streams.items()
    ]
    if episode.transforms is not None:
        sources.append(("tf", TF_TOPIC, episode.transforms.t))
    sources += [("image", cam, im.t) for cam, im in episode.images.items()]
    sources.append(("event", "", np.array([e.t for e in episode.events], dtype=np.float64)))
    order = heapq.merge(*(_timeline(k, src[2]) for k, src in enumerate(sources)))
    tf = episode.transforms
    with EpisodeWriter(
        path,
        episode.meta,
        episode.mjcf,
        episode.mjcf_files,
        image_format=image_format,
        jpeg_quality=jpeg_quality,
        compression=compression,
    ) as w:
        for _, k, i in order:
            kind, key, _ = sources[k]
            if kind == "stream":
                s = episode.streams[key]
                w.add_stream_sample(key, s.t[i], s.data[i], s.names)
            elif kind == "tf" and tf is not None:
                w.add_transforms_sample(tf.t[i], tf.names, tf.pos[i], tf.quat_wxyz[i], tf.parent)
            elif kind == "image":
                im = episode.images[key]
                w.add_image(key, im.t[i], im.frames[i], im.fovy_deg)
            else:
                e = episode.events[i]
                w.add_event(e.topic, e.t, e.payload)
    return Path(path)


# -- reading ---------------------------------------------------------------------------------


@contextlib.contextmanager
def _open_mcap(path: str | os.PathLike[str]) -> Iterator[McapReader]:
    """Opens an MCAP for reading after cheap structural checks; maps failures to ArtifactError."""
    p = require_file(path, "MCAP episode")
    with open(p, "rb") as f:
        head = f.read(len(_MAGIC))
        if head != _MAGIC:
            raise ArtifactError(p, "not an MCAP file (bad magic)" if head else "empty file")
        f.seek(0, os.SEEK_END)
        if f.tell() < 2 * len(_MAGIC) + 8:
            raise ArtifactError(p, "truncated MCAP (no footer)")
        f.seek(-len(_MAGIC), os.SEEK_END)
        if f.read(len(_MAGIC)) != _MAGIC:
            raise ArtifactError(p, "truncated MCAP (no footer)")
        f.seek(0)
        try:
            yield make_reader(f, validate_crcs=True)
        except ArtifactError:
            raise
        except Exception as e:  # mcap, zstd, struct and protobuf errors alike: corrupt file
            raise ArtifactError(p, f"corrupt MCAP ({type(e).__name__}: {e})") from e


def _decode_meta(path: Path, record: dict[str, str]) -> ep.EpisodeMeta:
    values: dict[str, Any] = {}
    for key, text in record.items():
        try:
            values[key] = json.loads(text)
        except json.JSONDecodeError:
            msg = f"metadata field {key!r} of {META_NAME!r} is not JSON"
            raise ArtifactError(path, msg) from None
    version = str(values.get("schema_version", ""))
    supported = SCHEMA_VERSION.split(".")[0]
    if version.split(".")[0] != supported:
        raise ArtifactError(path, f"unsupported schema_version {version!r} (this reader reads {supported}.x)")
    for key in ("task", "seed"):
        if key not in values:
            raise ArtifactError(path, f"metadata {META_NAME!r} lacks {key!r}")
    known = {k: values[k] for k in ep.EpisodeMeta.__dataclass_fields__ if k in values}
    return ep.EpisodeMeta(**known)


def _read_meta(path: Path, reader: McapReader) -> ep.EpisodeMeta:
    for record in reader.iter_metadata():
        if record.name == META_NAME:
            return _decode_meta(path, record.metadata)
    raise ArtifactError(path, f"not a hoiforge episode (no {META_NAME!r} metadata)")


def read_episode_meta(path: str | os.PathLike[str]) -> ep.EpisodeMeta:
    """Reads only the episode metadata (through the summary index: cheap for big files).

    Raises:
        ArtifactError: Missing, foreign, truncated or corrupt file, or unsupported version.
    """
    with _open_mcap(path) as reader:
        return _read_meta(Path(path), reader)


def _scene(reader: McapReader) -> tuple[str, dict[str, bytes]]:
    mjcf, files = "", {}
    for att in reader.iter_attachments():
        if att.name == SCENE_ATTACHMENT:
            mjcf = att.data.decode()
        elif att.name.startswith(f"{ASSET_DIR}/"):
            files[att.name] = bytes(att.data)
    return mjcf, files


def read_scene(path: str | os.PathLike[str]) -> tuple[str, dict[str, bytes]]:
    """The episode's scene: ``scene.xml`` text and its files by name (``assets/...``);
    ``("", {})`` when it has none. ``scene_files.compile_scene(*read_scene(path))`` is its
    MuJoCo model.

    Raises:
        ArtifactError: Missing, foreign, truncated or corrupt file.
    """
    with _open_mcap(path) as reader:
        return _scene(reader)


def extract_scene(path: str | os.PathLike[str], folder: str | os.PathLike[str]) -> Path:
    """Writes the episode's ``scene.xml`` and its files under ``folder``; returns the path of
    ``scene.xml``, which ``mujoco.MjModel.from_xml_path`` (or MuJoCo's viewer) opens.

    Raises:
        ArtifactError: Unreadable episode, or one without a scene.
    """
    xml, files = read_scene(path)
    if not xml:
        raise ArtifactError(Path(path), f"episode has no {SCENE_ATTACHMENT!r} attachment")
    return write_scene(folder, xml, files)


def _stamp_ns(ts: Timestamp) -> int:
    return ts.seconds * 1_000_000_000 + ts.nanos


def _decode_image(path: Path, topic: str, msg: CompressedImage) -> np.ndarray:
    buf = np.frombuffer(msg.data, dtype=np.uint8)
    bgr = cv2.imdecode(buf, cv2.IMREAD_COLOR) if buf.size else None
    if bgr is None:
        raise ArtifactError(path, f"{topic}: undecodable {msg.format!r} image")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def read_episode(path: str | os.PathLike[str], images: bool = True) -> ep.Episode:
    """Reads a whole episode into memory (camera frames only with ``images``).

    Channels this format does not define (no ``hoiforge.kind``) are skipped.

    Raises:
        ArtifactError: Missing, foreign, truncated or corrupt file, or unsupported version.
    """
    p = Path(path)
    streams: dict[str, tuple[list[str], list[float], list[list[float]]]] = {}
    tf_t: list[int] = []  # ns; see `exact` below
    tf_names: list[str] | None = None
    tf_parent = "world"
    tf_pos: list[list[list[float]]] = []
    tf_quat: list[list[list[float]]] = []
    frames_of: dict[str, tuple[list[int], list[np.ndarray]]] = {}
    fovy: dict[str, float] = {}
    events: list[ep.Event] = []
    with _open_mcap(p) as reader:
        meta = _read_meta(p, reader)
        mjcf, mjcf_files = _scene(reader)
        for _schema, channel, message in reader.iter_messages(log_time_order=True):
            kind = channel.metadata.get(KIND_KEY)
            topic = channel.topic
            if kind == "stream":
                obj = json.loads(message.data)
                if topic not in streams:
                    streams[topic] = (json.loads(channel.metadata["names"]), [], [])
                streams[topic][1].append(obj["t"])
                streams[topic][2].append(obj["data"])
            elif kind == "event":
                obj = json.loads(message.data)
                events.append(ep.Event(topic, obj["t"], obj["payload"]))
            elif kind == "transforms":
                msg = FrameTransforms.FromString(message.data)
                names = [ft.child_frame_id for ft in msg.transforms]
                if tf_names is None:
                    tf_names = names
                    tf_parent = msg.transforms[0].parent_frame_id if names else "world"
                elif names != tf_names:
                    raise ArtifactError(p, f"{topic}: body set changes between messages")
                tf_t.append(_stamp_ns(msg.transforms[0].timestamp) if names else message.log_time)
                tf_pos.append([[f.translation.x, f.translation.y, f.translation.z] for f in msg.transforms])
                tf_quat.append(
                    [[f.rotation.w, f.rotation.x, f.rotation.y, f.rotation.z] for f in msg.transforms]
                )
            elif kind == CALIBRATION:
                cam = topic.removeprefix("/camera/").removesuffix(f"/{CALIBRATION}")
                fovy[cam] = float(channel.metadata["fovy_deg"])
            elif kind == "image" and images:
                msg = CompressedImage.FromString(message.data)
                cam = topic.removeprefix("/camera/")
                frames_of.setdefault(cam, ([], []))
                frames_of[cam][0].append(_stamp_ns(msg.timestamp))
                frames_of[cam][1].append(_decode_image(p, topic, msg))
        # Protobuf messages carry integer ns only. Where a JSON stream sample has the same ns
        # (poses and frames are usually logged with the state), reuse its exact float time so
        # topics can be joined on t; otherwise ns / 1e9 (error < 1 ns).
        exact = {to_ns(t): t for _, ts, _ in streams.values() for t in ts}

        def seconds(ns_list: list[int]) -> np.ndarray:
            return np.array([exact.get(ns, ns / 1e9) for ns in ns_list], dtype=np.float64)

        try:
            return ep.Episode(
                meta=meta,
                mjcf=mjcf,
                mjcf_files=mjcf_files,
                streams={
                    k: ep.Stream(np.array(t), np.array(d, dtype=np.float64).reshape(len(t), -1), n)
                    for k, (n, t, d) in streams.items()
                },
                transforms=None
                if tf_names is None
                else ep.TransformStream(
                    seconds(tf_t),
                    tf_names,
                    np.array(tf_pos, dtype=np.float64).reshape(len(tf_t), len(tf_names), 3),
                    np.array(tf_quat, dtype=np.float64).reshape(len(tf_t), len(tf_names), 4),
                    tf_parent,
                ),
                images={
                    cam: ep.ImageStream(seconds(t), np.stack(frames), cam, fovy.get(cam))
                    for cam, (t, frames) in frames_of.items()
                },
                events=events,
            )
        except ValueError as e:
            raise ArtifactError(p, f"inconsistent episode data ({e})") from e


def read_streams(path: str | os.PathLike[str], topics: list[str]) -> tuple[ep.EpisodeMeta, dict[str, ep.Stream]]:
    """The metadata and only the numeric streams ``topics`` that the episode has (no /tf,
    images or events: several times faster than :func:`read_episode` for state-only readers).

    Raises:
        ArtifactError: Missing, foreign, truncated or corrupt file, or unsupported version.
    """
    p = Path(path)
    streams: dict[str, tuple[list[str], list[float], list[list[float]]]] = {}
    with _open_mcap(p) as reader:
        meta = _read_meta(p, reader)
        for _schema, channel, message in reader.iter_messages(topics=list(topics), log_time_order=True):
            if channel.metadata.get(KIND_KEY) != "stream":
                continue
            obj = orjson.loads(message.data)
            if channel.topic not in streams:
                streams[channel.topic] = (json.loads(channel.metadata["names"]), [], [])
            streams[channel.topic][1].append(obj["t"])
            streams[channel.topic][2].append(obj["data"])
    try:
        return meta, {k: ep.Stream(np.array(t), np.array(d, dtype=np.float64).reshape(len(t), -1), n)
                      for k, (n, t, d) in streams.items()}  # fmt: skip
    except ValueError as e:
        raise ArtifactError(p, f"inconsistent episode data ({e})") from e
