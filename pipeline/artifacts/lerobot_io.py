"""LeRobot v3 datasets: build one atomically, open one offline.

Wraps LeRobot 0.4.4's own writer (``LeRobotDataset.create`` / ``add_frame`` /
``save_episode`` / ``finalize``) so the on-disk layout is exactly what ``lerobot-train``
reads. The dataset is built in a hidden sibling of ``root`` and renamed to ``root`` only
when every episode was written, so a failed stage never leaves a dataset that looks whole.

``lerobot`` is imported lazily: it pulls in torch and takes seconds to import.
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pipeline.artifacts.atomic import atomic_path, remove_path
from pipeline.artifacts.errors import ArtifactError, require_dir

if TYPE_CHECKING:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

STATE_KEY = "observation.state"
ACTION_KEY = "action"
IMAGE_PREFIX = "observation.images."
CODEBASE_VERSION = "v3.0"  # the LeRobot dataset format LeRobot 0.4.4 writes and reads
# Filled in by LeRobot itself for every frame; never passed in.
_AUTO_KEYS = ("timestamp", "frame_index", "episode_index", "index", "task_index")


def features_for(
    state_names: Sequence[str],
    action_names: Sequence[str],
    image_shapes: Mapping[str, tuple[int, int]] | None = None,
    *,
    video: bool = True,
) -> dict[str, dict[str, Any]]:
    """Builds the LeRobot ``features`` dict for a state/action/camera dataset.

    Args:
        state_names: Names of the ``observation.state`` components (float32).
        action_names: Names of the ``action`` components (float32).
        image_shapes: ``{camera: (H, W)}``; each becomes ``observation.images.<camera>``.
        video: Store cameras as MP4 video (``"video"``) or as per-frame PNG (``"image"``).

    Returns:
        The features dict for :class:`LeRobotWriter` / ``LeRobotDataset.create``.
    """
    features: dict[str, dict[str, Any]] = {
        STATE_KEY: {"dtype": "float32", "shape": (len(state_names),), "names": list(state_names)},
        ACTION_KEY: {
            "dtype": "float32",
            "shape": (len(action_names),),
            "names": list(action_names),
        },
    }
    for cam, (h, w) in (image_shapes or {}).items():
        features[IMAGE_PREFIX + cam] = {
            "dtype": "video" if video else "image",
            "shape": (int(h), int(w), 3),
            "names": ["height", "width", "channels"],
        }
    return features


MIN_VIDEO_SIZE = 32


class LeRobotWriter:
    """Writes a LeRobot v3 dataset to ``root``, which appears only on successful close.

    Example:
        >>> feats = features_for(state_names, action_names, {"head": (224, 224)})
        >>> with LeRobotWriter("artifacts/t/demos/lerobot", "local/t_demos", 25, feats) as w:
        ...     w.add_episode({"observation.state": s, "action": a,
        ...                    "observation.images.head": rgb}, task="lift the box")

    Args:
        root: Final dataset folder (replaced if it exists).
        repo_id: Dataset id recorded by LeRobot (``local/NAME``; never pushed anywhere).
        fps: Frame rate of every episode.
        features: Features dict (see :func:`features_for`).
        robot_type: Robot type recorded in ``meta/info.json``.
        use_videos: False stores camera features as PNG images instead of video.
        vcodec: Video codec (LeRobot's default ``libsvtav1``; ``h264`` also works).
    """

    def __init__(
        self,
        root: str | os.PathLike[str],
        repo_id: str,
        fps: int,
        features: Mapping[str, Mapping[str, Any]],
        robot_type: str = "unitree_g1",
        use_videos: bool = True,
        vcodec: str = "libsvtav1",
    ):
        self.root = Path(root)
        self.repo_id = repo_id
        self.fps = int(fps)
        self.robot_type = robot_type
        self.use_videos = use_videos
        self.vcodec = vcodec
        self.features = {k: dict(v) for k, v in features.items() if k not in _AUTO_KEYS}
        if not use_videos:
            # LeRobot refuses "video" features without videos; store the frames as images.
            for ft in self.features.values():
                if ft["dtype"] == "video":
                    ft["dtype"] = "image"
        for key, ft in self.features.items():
            # The AV1 encoder (SVT-AV1) kills the process on frames below 32 px (measured).
            if ft["dtype"] == "video" and min(ft["shape"][:2]) < MIN_VIDEO_SIZE:
                raise ArtifactError(
                    self.root,
                    f"{key}: video frames must be at least {MIN_VIDEO_SIZE} px a side "
                    f"(got {tuple(ft['shape'][:2])}); use larger images or use_videos=False",
                )
        self.num_episodes = 0
        self._dataset: LeRobotDataset | None = None
        self._stack: contextlib.ExitStack | None = None

    def __enter__(self) -> LeRobotWriter:
        from lerobot.datasets.lerobot_dataset import LeRobotDataset

        stack = contextlib.ExitStack()
        try:
            tmp = stack.enter_context(atomic_path(self.root))
            self._dataset = LeRobotDataset.create(
                repo_id=self.repo_id,
                fps=self.fps,
                features=self.features,
                root=tmp,
                robot_type=self.robot_type,
                use_videos=self.use_videos,
                vcodec=self.vcodec,
            )
        except BaseException:
            stack.__exit__(*sys.exc_info())  # discards the temporary folder
            raise
        self._stack = stack
        return self

    def add_episode(self, frames: Mapping[str, np.ndarray], task: str) -> None:
        """Adds one episode.

        Args:
            frames: ``{feature: array [T, *shape]}`` for every feature. Numeric arrays are cast
                to the feature's dtype (float64 state becomes float32); images must be uint8
                RGB [T, H, W, 3].
            task: The episode's language instruction.
        """
        ds = self._dataset
        if ds is None:
            raise RuntimeError("LeRobotWriter is not open; use it as a context manager")
        missing = sorted(set(self.features) - set(frames))
        extra = sorted(set(frames) - set(self.features))
        if missing or extra:
            raise ValueError(f"episode features: missing {missing}, unexpected {extra}")
        arrays: dict[str, np.ndarray] = {}
        for key, ft in self.features.items():
            shape = tuple(ft["shape"])
            if ft["dtype"] in ("video", "image"):
                a = np.asarray(frames[key])
                if a.dtype != np.uint8:
                    raise ValueError(f"{key}: images must be uint8, got {a.dtype}")
            else:
                a = np.asarray(frames[key], dtype=ft["dtype"])
            if a.shape[1:] != shape:
                raise ValueError(f"{key}: expected [T, {', '.join(map(str, shape))}], got {a.shape}")
            arrays[key] = a
        lengths = {key: a.shape[0] for key, a in arrays.items()}
        if len(set(lengths.values())) != 1 or 0 in lengths.values():
            raise ValueError(f"episode features need one common non-zero length, got {lengths}")
        for i in range(next(iter(lengths.values()))):
            ds.add_frame({**{k: a[i] for k, a in arrays.items()}, "task": task})
        ds.save_episode()
        self.num_episodes += 1

    def __exit__(self, exc_type, exc, tb) -> bool:
        stack, ds = self._stack, self._dataset
        self._stack, self._dataset = None, None
        if stack is None or ds is None:
            return False
        if exc_type is not None:
            with contextlib.suppress(Exception):
                ds.finalize()  # release parquet writers before the folder is deleted
            return bool(stack.__exit__(exc_type, exc, tb))
        with stack:  # errors here reach atomic_path, which then discards the folder
            if self.num_episodes == 0:
                raise ArtifactError(self.root, "no episodes were added to the LeRobot dataset")
            ds.finalize()
            images = Path(ds.root) / "images"
            if images.is_dir() and not any(p.is_file() for p in images.rglob("*")):
                remove_path(images)  # temporary frame folders LeRobot leaves empty
        return False


def read_lerobot_info(root: str | os.PathLike[str]) -> dict[str, Any]:
    """Reads ``meta/info.json`` of the dataset at ``root`` (cheap; no lerobot import).

    Raises:
        MissingArtifactError: ``root`` does not exist.
        ArtifactError: ``root`` is not a LeRobot v3 dataset.
    """
    p = Path(root)
    if not p.exists():
        require_dir(p, "LeRobot dataset")
    info_path = p / "meta" / "info.json"
    if not p.is_dir() or not info_path.is_file():
        raise ArtifactError(p, "not a LeRobot dataset (no meta/info.json)")
    try:
        info = json.loads(info_path.read_text())
    except (OSError, ValueError) as e:
        raise ArtifactError(p, f"unreadable meta/info.json ({e})") from e
    version = info.get("codebase_version") if isinstance(info, dict) else None
    if version != CODEBASE_VERSION:
        raise ArtifactError(p, f"LeRobot dataset format {version!r}, expected {CODEBASE_VERSION!r}")
    return info


def _check_complete(root: Path, repo_id: str) -> None:
    """Fails unless every file LeRobot will look for exists.

    LeRobot falls back to downloading from the Hugging Face Hub whenever a local file is
    missing (and creates ``root`` on the way); checking first keeps opening strictly offline.
    """
    from lerobot.datasets.lerobot_dataset import LeRobotDatasetMetadata

    if not (root / "meta" / "tasks.parquet").is_file():
        raise ArtifactError(root, "incomplete LeRobot dataset (no meta/tasks.parquet)")
    if not any((root / "meta" / "episodes").glob("*/*.parquet")):
        raise ArtifactError(root, "incomplete LeRobot dataset (no meta/episodes/*/*.parquet)")
    meta = LeRobotDatasetMetadata(repo_id, root=root)
    for ep in range(meta.total_episodes):
        needed = [meta.get_data_file_path(ep)]
        needed += [meta.get_video_file_path(ep, key) for key in meta.video_keys]
        for rel in needed:
            if not (root / rel).is_file():
                raise ArtifactError(root, f"incomplete LeRobot dataset (episode {ep}: no {rel})")


def open_lerobot_dataset(
    root: str | os.PathLike[str], repo_id: str | None = None, **kwargs: Any
) -> LeRobotDataset:
    """Opens the local LeRobot v3 dataset at ``root`` without any network access.

    Args:
        root: Dataset folder.
        repo_id: Dataset id; defaults to ``local/<folder name>``.
        **kwargs: Passed to ``LeRobotDataset`` (``episodes``, ``delta_timestamps``, ...).

    Raises:
        MissingArtifactError: ``root`` does not exist.
        ArtifactError: ``root`` is not a complete LeRobot v3 dataset.
    """
    p = Path(root)
    read_lerobot_info(p)
    repo_id = repo_id or f"local/{p.resolve().name}"
    try:
        from lerobot.datasets.lerobot_dataset import LeRobotDataset

        _check_complete(p, repo_id)
        return LeRobotDataset(repo_id, root=p, **kwargs)
    except ArtifactError:
        raise
    except Exception as e:  # pyarrow, pandas, datasets, json: a damaged dataset
        raise ArtifactError(p, f"unreadable LeRobot dataset ({type(e).__name__}: {e})") from e
