"""A LeRobot v3 dataset of the project exported as Isaac-GR00T's "GR00T LeRobot" flavour of
LeRobot v2.1, the layout GR00T N1.x fine-tuning reads:

- ``data/chunk-000/episode_000000.parquet`` (one file per episode: observation.state, action,
  timestamp, frame_index, episode_index, index, task_index, annotation.human.task_description);
- ``videos/chunk-000/observation.images.<camera>/episode_000000.mp4`` (one H.264 file per
  episode and camera, re-encoded from the v3 dataset's concatenated videos);
- ``meta/info.json`` (``codebase_version: v2.1``), ``episodes.jsonl``, ``tasks.jsonl``,
  ``stats.json`` (the source dataset's statistics) and ``modality.json``: the 70-D state and the
  23-D action split into named parts (legs, waist, arms, hands, base command, ...), derived from
  the feature names the dataset records, so a state layout change changes the parts with it.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.lerobot_io import ACTION_KEY, IMAGE_PREFIX, STATE_KEY, read_lerobot_info

CODEBASE_VERSION = "v2.1"
CHUNKS_SIZE = 1000
DATA_PATH = "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet"
VIDEO_PATH = "videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4"
# GR00T's loader reads language from annotation.<source>.<type> columns (indices into tasks.jsonl).
TASK_ANNOTATION = "human.task_description"

# Joint name -> body part (the G1 MJCF's joint names).
_JOINT_PARTS = [
    (r"(left|right)_(hip|knee|ankle)_.*", r"\1_leg"),
    (r"waist_.*", "waist"),
    (r"(left|right)_(shoulder|elbow|wrist)_.*", r"\1_arm"),
]
# Other feature names (pipeline/robot/observation.py, pipeline/robot/action.py) -> part.
_OTHER_PARTS = [
    (r"gravity_[xyz]", "base_gravity"),
    (r"base_ang_vel_[xyz]", "base_angular_velocity"),
    (r"base_lin_vel_[xyz]", "base_linear_velocity"),
    (r"pelvis_height|cmd_pelvis_height", "base_height"),
    (r"cmd_(vx|vy|yaw_rate)", "base_velocity"),
    (r"(adhesion|grasp)_(left|right)", r"\2_hand"),
]


def part_of(name: str) -> str:
    """The named part of one state or action component: joint positions and targets by body
    part (``left_arm``), joint velocities with a ``_vel`` suffix, the rest by meaning."""
    m = re.fullmatch(r"(.+_joint)_(pos|vel|target)", name)
    if m:
        joint, kind = m.groups()
        for pattern, part in _JOINT_PARTS:
            if re.fullmatch(pattern, joint):
                return re.sub(pattern, part, joint) + ("_vel" if kind == "vel" else "")
    else:
        for pattern, part in _OTHER_PARTS:
            if re.fullmatch(pattern, name):
                return re.sub(pattern, part, name)
    raise ValueError(f"no GR00T modality part for the component '{name}'")


def modality_parts(names: Sequence[str]) -> dict[str, dict[str, int]]:
    """``{part: {"start", "end"}}`` over ``names`` (Python slice bounds, in order); every part
    must be one contiguous run."""
    parts: dict[str, dict[str, int]] = {}
    for i, name in enumerate(names):
        part = part_of(name)
        if part in parts and parts[part]["end"] != i:
            raise ValueError(f"the components of part '{part}' are not contiguous (at '{name}')")
        parts.setdefault(part, {"start": i, "end": i})["end"] = i + 1
    return parts


def video_key(camera: str) -> str:
    """GR00T's name of a camera's video (its examples: ``ego_view``)."""
    return camera if camera.endswith("_view") else f"{camera}_view"


def modality_json(info: dict) -> dict:
    """``meta/modality.json`` of a dataset with ``info``'s features."""
    feats = info["features"]
    cams = [k for k, f in feats.items() if f["dtype"] == "video"]
    return {
        "state": modality_parts(feats[STATE_KEY]["names"]),
        "action": modality_parts(feats[ACTION_KEY]["names"]),
        "video": {video_key(k.removeprefix(IMAGE_PREFIX)): {"original_key": k} for k in cams},
        "annotation": {TASK_ANNOTATION: {"original_key": "task_index"}},
    }


def export_groot(src: Path, dst: Path, vcodec: str = "libx264") -> dict:
    """Writes the LeRobot v3 dataset ``src`` as a GR00T LeRobot v2.1 dataset at ``dst``
    (atomically: all or nothing). Returns ``{episodes, frames, cameras}``.

    Raises:
        ArtifactError: ``src`` is not a LeRobot v3 dataset with state, action and video.
    """
    info = read_lerobot_info(src)
    feats = info["features"]
    cams = [k for k, f in feats.items() if f["dtype"] == "video"]
    if STATE_KEY not in feats or ACTION_KEY not in feats:
        raise ArtifactError(src, f"GR00T export needs '{STATE_KEY}' and '{ACTION_KEY}' features")
    if not cams:
        raise ArtifactError(src, "GR00T export needs video features (render the dataset with cameras)")
    try:
        modality = modality_json(info)
    except ValueError as e:
        raise ArtifactError(src / "meta" / "info.json", str(e)) from e
    episodes = _read_parquets(src / "meta" / "episodes").to_pylist()
    data = _read_parquets(src / "data")
    tasks = pq.read_table(src / "meta" / "tasks.parquet").to_pandas()
    task_index = {str(t): int(i) for t, i in zip(tasks.index, tasks["task_index"], strict=True)}
    fps = int(info["fps"])
    with atomic_path(dst) as tmp:
        (tmp / "meta").mkdir(parents=True)
        for ep in tqdm(episodes, desc="export_groot", unit="ep"):
            e = int(ep["episode_index"])
            rows = data.filter(pc.equal(data["episode_index"], e)).sort_by("frame_index")
            if rows.num_rows != ep["length"]:
                raise ArtifactError(src, f"episode {e}: {rows.num_rows} data rows, meta says {ep['length']}")
            rows = rows.append_column(f"annotation.{TASK_ANNOTATION}", rows["task_index"])
            _write(tmp / _episode_path(DATA_PATH, e), lambda p, rows=rows: pq.write_table(rows, p))
            for key in cams:
                chunk, file = ep[f"videos/{key}/chunk_index"], ep[f"videos/{key}/file_index"]
                video = src / info["video_path"].format(video_key=key, chunk_index=chunk, file_index=file)
                frames = _decode(video, ep[f"videos/{key}/from_timestamp"], ep["length"], fps)
                _write(tmp / _episode_path(VIDEO_PATH, e, key), lambda p, f=frames: _encode(p, f, fps, vcodec))
        _write_jsonl(tmp / "meta" / "episodes.jsonl",
                     [{"episode_index": int(ep["episode_index"]), "tasks": list(ep["tasks"]),
                       "length": int(ep["length"])} for ep in episodes])  # fmt: skip
        by_index = sorted(task_index.items(), key=lambda x: x[1])
        _write_jsonl(tmp / "meta" / "tasks.jsonl", [{"task_index": i, "task": t} for t, i in by_index])
        (tmp / "meta" / "modality.json").write_text(json.dumps(modality, indent=4))
        stats = src / "meta" / "stats.json"
        if stats.is_file():
            (tmp / "meta" / "stats.json").write_text(stats.read_text())
        (tmp / "meta" / "info.json").write_text(json.dumps(_info(info, episodes, cams, vcodec), indent=4))
    return {"episodes": len(episodes), "frames": int(data.num_rows), "cameras": cams}


def _read_parquets(folder: Path) -> pa.Table:
    files = sorted(folder.glob("chunk-*/file-*.parquet"))
    if not files:
        raise ArtifactError(folder, "incomplete LeRobot dataset (no parquet files)")
    tables = [pq.read_table(f) for f in files]
    return pa.concat_tables(tables, promote_options="default") if len(tables) > 1 else tables[0]


def _episode_path(template: str, episode: int, key: str = "") -> str:
    return template.format(episode_chunk=episode // CHUNKS_SIZE, episode_index=episode, video_key=key)


def _write(path: Path, fn) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fn(path)


def _write_jsonl(path: Path, rows: list[dict]) -> None:
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))


def _decode(video: Path, from_s: float, n: int, fps: int) -> np.ndarray:
    """The ``n`` frames of ``video`` from ``from_s`` on (RGB, [n, H, W, 3])."""
    import av

    first = round(from_s * fps)
    out = []
    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        container.seek(int(from_s / stream.time_base), stream=stream, backward=True, any_frame=False)
        for frame in container.decode(stream):
            if round(frame.time * fps) < first:
                continue
            out.append(frame.to_ndarray(format="rgb24"))
            if len(out) == n:
                break
    if len(out) != n:
        raise ArtifactError(video, f"{len(out)} frames from {from_s:.2f} s, the episode has {n}")
    return np.stack(out)


def _encode(path: Path, frames: np.ndarray, fps: int, vcodec: str) -> None:
    import av

    with av.open(str(path), "w") as container:
        stream = container.add_stream(vcodec, rate=fps)
        stream.height, stream.width = frames.shape[1:3]
        stream.pix_fmt = "yuv420p"
        for rgb in frames:
            container.mux(stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")))
        container.mux(stream.encode())


def _info(info: dict, episodes: list[dict], cams: list[str], vcodec: str) -> dict:
    """``meta/info.json`` in LeRobot v2.1's schema."""
    feats = {k: dict(f) for k, f in info["features"].items()}
    for key in cams:
        h, w = feats[key]["shape"][:2]
        feats[key]["info"] = {"video.height": h, "video.width": w, "video.codec": vcodec.removeprefix("lib"),
                              "video.pix_fmt": "yuv420p", "video.is_depth_map": False,
                              "video.fps": info["fps"], "video.channels": 3, "has_audio": False}  # fmt: skip
    feats[f"annotation.{TASK_ANNOTATION}"] = {"dtype": "int64", "shape": [1], "names": None}
    n = len(episodes)
    return {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": info.get("robot_type"),
        "total_episodes": n,
        "total_frames": int(sum(ep["length"] for ep in episodes)),
        "total_tasks": int(info["total_tasks"]),
        "total_videos": n * len(cams),
        "total_chunks": (n + CHUNKS_SIZE - 1) // CHUNKS_SIZE,
        "chunks_size": CHUNKS_SIZE,
        "fps": info["fps"],
        "splits": {"train": f"0:{n}"},
        "data_path": DATA_PATH,
        "video_path": VIDEO_PATH,
        "features": feats,
    }
