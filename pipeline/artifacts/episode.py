"""The in-memory episode model: plain dataclasses over numpy arrays.

One episode is one rollout (recorded, generated or evaluated). ``mcap_episode`` stores it as
MCAP; nothing here knows about files. Conventions used everywhere in the project:

- times are simulation seconds (float64), strictly increasing within a stream;
- quaternions are **wxyz** (MuJoCo's order); only the Foxglove boundary converts to xyzw;
- positions are metres in the world frame unless a stream's names say otherwise.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

SCHEMA_VERSION = "1.0"
"""Version of the episode format (MCAP layout + metadata keys). Bump the major on a break."""


def _times(t: Any, what: str) -> np.ndarray:
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1:
        raise ValueError(f"{what}: t must be 1-D, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{what}: t contains NaN or infinity")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        i = int(np.argmax(np.diff(t) <= 0))
        raise ValueError(f"{what}: t must be strictly increasing (t[{i}]={t[i]!r}, t[{i + 1}]={t[i + 1]!r})")
    return t


def _names(names: Any, count: int, what: str) -> list[str]:
    names = [str(n) for n in names]
    if len(names) != count:
        raise ValueError(f"{what}: {len(names)} names for {count} columns")
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"{what}: duplicate names {dup}")
    return names


@dataclass
class EpisodeMeta:
    """What an episode is and how it was produced.

    Attributes:
        task: Task name (``tasks/<task>.yaml``).
        seed: Seed of the rollout.
        config: The composed (resolved) config as plain containers.
        model_hash: Hash of the MuJoCo model the episode ran on.
        kinematic: True when the motion was not simulated (set, not stepped, e.g. a replayed
            or retargeted source motion).
        rates: Rates in Hz, e.g. ``{"physics_hz": 500, "state_hz": 50, "dataset_hz": 25}``.
        schema_version: Format version the episode was read from; writers always write the
            current :data:`SCHEMA_VERSION`.
        extra: Free-form JSON-serialisable annotations (success, stats, source, ...).
    """

    task: str
    seed: int
    config: dict[str, Any] = field(default_factory=dict)
    model_hash: str = ""
    kinematic: bool = False
    rates: dict[str, float] = field(default_factory=dict)
    schema_version: str = SCHEMA_VERSION
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict (no copying of nested containers)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}


@dataclass
class Stream:
    """A numeric time series, e.g. ``/state/qpos``.

    Attributes:
        t: float64 [N] simulation seconds, strictly increasing.
        data: float64 [N, D] samples.
        names: D column names (joint or component names).
    """

    t: np.ndarray
    data: np.ndarray
    names: list[str]

    def __post_init__(self) -> None:
        self.t = _times(self.t, "Stream")
        self.data = np.asarray(self.data, dtype=np.float64)
        if self.data.ndim != 2 or self.data.shape[0] != self.t.shape[0]:
            raise ValueError(f"Stream: data must be [N={self.t.shape[0]}, D], got shape {self.data.shape}")
        self.names = _names(self.names, self.data.shape[1], "Stream")

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def column(self, name: str) -> np.ndarray:
        """The [N] samples of the column called ``name``."""
        try:
            return self.data[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"no column {name!r}; columns are {self.names}") from None


@dataclass
class TransformStream:
    """World poses of bodies over time (published on ``/tf``).

    Attributes:
        t: float64 [N] simulation seconds, strictly increasing.
        names: B body (frame) names.
        pos: float64 [N, B, 3] positions in ``parent``, metres.
        quat_wxyz: float64 [N, B, 4] orientations in ``parent``, **wxyz**.
        parent: The parent frame of every pose.
    """

    t: np.ndarray
    names: list[str]
    pos: np.ndarray
    quat_wxyz: np.ndarray
    parent: str = "world"

    def __post_init__(self) -> None:
        self.t = _times(self.t, "TransformStream")
        n = self.t.shape[0]
        self.pos = np.asarray(self.pos, dtype=np.float64)
        self.quat_wxyz = np.asarray(self.quat_wxyz, dtype=np.float64)
        if self.pos.ndim != 3 or self.pos.shape[0] != n or self.pos.shape[2] != 3:
            raise ValueError(f"TransformStream: pos must be [N={n}, B, 3], got {self.pos.shape}")
        b = self.pos.shape[1]
        if self.quat_wxyz.shape != (n, b, 4):
            raise ValueError(f"TransformStream: quat_wxyz must be [{n}, {b}, 4], got {self.quat_wxyz.shape}")
        self.names = _names(self.names, b, "TransformStream")

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class ImageStream:
    """Camera frames of one camera.

    Attributes:
        t: float64 [F] simulation seconds, strictly increasing.
        frames: uint8 [F, H, W, 3] RGB.
        frame_id: The camera name (also the Foxglove frame id).
        fovy_deg: Vertical field of view of the (pinhole, square-pixel) camera, degrees, or
            None when unknown; with it the episode publishes the camera's calibration.
    """

    t: np.ndarray
    frames: np.ndarray
    frame_id: str
    fovy_deg: float | None = None

    def __post_init__(self) -> None:
        self.t = _times(self.t, "ImageStream")
        self.frames = np.asarray(self.frames)
        if self.frames.dtype != np.uint8:
            raise ValueError(f"ImageStream: frames must be uint8, got {self.frames.dtype}")
        if self.frames.ndim != 4 or self.frames.shape[0] != self.t.shape[0] or self.frames.shape[3] != 3:
            raise ValueError(
                f"ImageStream: frames must be [F={self.t.shape[0]}, H, W, 3] RGB, got {self.frames.shape}"
            )

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class Event:
    """A timestamped JSON record, e.g. a contact or a skill annotation.

    Attributes:
        topic: Topic such as ``/contacts`` or ``/skills``.
        t: Simulation seconds.
        payload: JSON-serialisable dict.
    """

    topic: str
    t: float
    payload: dict[str, Any]

    def __post_init__(self) -> None:
        self.t = float(self.t)
        if not np.isfinite(self.t):
            raise ValueError(f"Event {self.topic}: t must be finite, got {self.t}")
        if not isinstance(self.payload, dict):
            raise ValueError(f"Event {self.topic}: payload must be a dict")


RESERVED_TOPICS = ("/tf", "/joint_states")
"""Topics the episode format uses itself (camera topics are ``/camera/<name>``)."""


def camera_topic(name: str) -> str:
    """The MCAP topic of camera ``name``."""
    return f"/camera/{name}"


def check_topic(topic: str) -> str:
    """Validates a stream or event topic name; returns it."""
    if not topic.startswith("/") or topic.endswith("/") or " " in topic:
        raise ValueError(f"topic {topic!r} must look like '/state/qpos' (leading '/', no spaces)")
    if topic in RESERVED_TOPICS or topic.startswith("/camera/"):
        raise ValueError(f"topic {topic!r} is reserved for transforms or camera images")
    return topic


@dataclass
class Episode:
    """One rollout: metadata, scene, numeric streams, body poses, images and events.

    Attributes:
        meta: What the episode is.
        mjcf: The scene MJCF (XML text) the episode ran in, so it can be replayed.
        mjcf_files: Files the MJCF references by a relative name (``assets/...``), as read
            from an episode; the writer adds the files a scene names by path itself
            (``pipeline.artifacts.scene_files``).
        streams: Numeric streams by topic (``/state/qpos``, ``/state/qvel``, ``/state/ctrl``,
            ``/action``, ``/command``, ...).
        transforms: Body poses, or None.
        images: Camera frames by camera name (topic ``/camera/<name>``).
        events: JSON events, in time order (stable for equal times).
    """

    meta: EpisodeMeta
    mjcf: str = ""
    streams: dict[str, Stream] = field(default_factory=dict)
    transforms: TransformStream | None = None
    images: dict[str, ImageStream] = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)
    mjcf_files: dict[str, bytes] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for topic in self.streams:
            check_topic(topic)
        for ev in self.events:
            check_topic(ev.topic)
            if ev.topic in self.streams:
                raise ValueError(f"topic {ev.topic!r} is used by both a stream and events")
        for name in self.images:
            if not name or "/" in name:
                raise ValueError(f"camera name {name!r} must be non-empty without '/'")
        # Readers return events in time order; keeping them so makes round trips equal.
        self.events = sorted(self.events, key=lambda e: e.t)

    def events_on(self, topic: str) -> list[Event]:
        """The events published on ``topic``."""
        return [e for e in self.events if e.topic == topic]
