"""Training data for the policies: a LeRobot dataset read once into arrays, its camera video
decoded once into a uint8 cache (``.npy``, memory-mapped), and batches in LeRobot's own layout
(``observation_delta_indices`` / ``action_delta_indices`` windows with ``<key>_is_pad`` flags),
so every policy trains on exactly what ``lerobot-train`` would give it, without decoding video
at every step."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.lerobot_io import ACTION_KEY, IMAGE_PREFIX, STATE_KEY, open_lerobot_dataset, read_lerobot_info


@dataclass
class PolicyData:
    """One dataset as arrays. Frames are in dataset order; ``episode`` maps a frame to its
    episode's row in ``starts`` / ``ends`` (global frame bounds, end exclusive)."""

    root: Path
    meta: object  # LeRobotDatasetMetadata
    state: np.ndarray  # [N, S] float32
    action: np.ndarray  # [N, A] float32
    images: dict[str, np.ndarray]  # key -> [N, H, W, 3] uint8 (memory-mapped)
    task: list[str]  # per episode
    episode: np.ndarray  # [N] episode row
    starts: np.ndarray  # [E]
    ends: np.ndarray  # [E]
    digest: str

    @property
    def num_episodes(self) -> int:
        return len(self.starts)

    def frames_of(self, episodes: list[int]) -> np.ndarray:
        return (
            np.concatenate([np.arange(self.starts[e], self.ends[e]) for e in episodes])
            if episodes
            else np.zeros(0, int)
        )


def dataset_digest(root: Path) -> str:
    """What the dataset is: its metadata and the size of every data and video file."""
    h = hashlib.sha256((root / "meta" / "info.json").read_bytes())
    for p in sorted((root / "meta" / "episodes").rglob("*.parquet")):
        h.update(p.read_bytes())
    for sub in ("data", "videos"):
        for p in sorted((root / sub).rglob("*")):
            if p.is_file():
                h.update(f"{p.relative_to(root)}:{p.stat().st_size}".encode())
    return h.hexdigest()[:16]


def load_policy_data(root: Path, cameras: list[str], cache_dir: Path, state_dim: int, action_dim: int) -> PolicyData:
    """Read ``root`` (a LeRobot v3 dataset) and decode ``cameras`` into ``cache_dir``.

    Raises:
        ArtifactError: the dataset is missing, empty, or lacks a feature the policy needs.
    """
    import pandas as pd

    info = read_lerobot_info(root)
    feats = info.get("features", {})
    for key, dim in ((STATE_KEY, state_dim), (ACTION_KEY, action_dim)):
        if key not in feats:
            raise ArtifactError(root, f"dataset has no '{key}' feature")
        if tuple(feats[key]["shape"]) != (dim,):
            raise ArtifactError(root, f"'{key}' has shape {tuple(feats[key]['shape'])}, the policy needs ({dim},)")
    for cam in cameras:
        if IMAGE_PREFIX + cam not in feats:
            have = sorted(k.removeprefix(IMAGE_PREFIX) for k in feats if k.startswith(IMAGE_PREFIX))
            raise ArtifactError(root, f"dataset has no '{cam}' camera ({IMAGE_PREFIX}{cam}; cameras: {have})")
    if int(info.get("total_episodes", 0)) == 0 or int(info.get("total_frames", 0)) == 0:
        raise ArtifactError(root, "dataset has no episodes")
    ds = open_lerobot_dataset(root)
    files = sorted((root / "data").rglob("*.parquet"))
    df = pd.concat([pd.read_parquet(p, columns=[STATE_KEY, ACTION_KEY, "episode_index", "index", "timestamp"])
                    for p in files]).sort_values("index")  # fmt: skip
    if len(df) == 0:
        raise ArtifactError(root, "dataset has no frames")
    state = np.stack(df[STATE_KEY].to_numpy()).astype(np.float32)
    action = np.stack(df[ACTION_KEY].to_numpy()).astype(np.float32)
    ep_index = df["episode_index"].to_numpy()
    ep_ids, starts = np.unique(ep_index, return_index=True)
    order = np.argsort(starts)
    ep_ids, starts = ep_ids[order], starts[order]
    ends = np.append(starts[1:], len(df))
    episode = np.repeat(np.arange(len(starts)), ends - starts)
    tasks = [ds.meta.episodes[int(e)]["tasks"][0] for e in ep_ids]
    digest = dataset_digest(root)
    timestamps = df["timestamp"].to_numpy()
    images = {}
    for cam in cameras:
        key = IMAGE_PREFIX + cam
        images[key] = _frame_cache(ds, key, ep_ids, starts, ends, timestamps, cache_dir / digest / f"{cam}.npy")
    return PolicyData(root, ds.meta, state, action, images, tasks, episode, starts, ends, digest)


def _frame_cache(ds, key, ep_ids, starts, ends, timestamps, path: Path) -> np.ndarray:
    """The camera's frames decoded once into ``path`` (uint8 [N, H, W, 3]); reused afterwards.

    Each episode is a contiguous run of frames in its video file: decoded as one range
    (sequential decoding, no seek per frame), frame ``from_timestamp * fps`` onwards.
    """
    if not path.is_file():
        from torchcodec.decoders import VideoDecoder

        h, w, _ = ds.meta.features[key]["shape"]
        path.parent.mkdir(parents=True, exist_ok=True)
        decoders: dict[Path, VideoDecoder] = {}
        with atomic_path(path) as tmp:
            out = np.lib.format.open_memmap(tmp, mode="w+", dtype=np.uint8, shape=(int(ends[-1]), h, w, 3))
            for e, s, t in tqdm(list(zip(ep_ids, starts, ends, strict=True)), desc=f"decode {key}", unit="ep"):
                video = ds.root / ds.meta.get_video_file_path(int(e), key)
                dec = decoders.setdefault(video, VideoDecoder(str(video), seek_mode="exact"))
                first = round((ds.meta.episodes[int(e)][f"videos/{key}/from_timestamp"] + timestamps[s]) * ds.fps)
                frames = dec.get_frames_in_range(first, first + int(t - s)).data  # uint8 [T, 3, H, W]
                if frames.shape[0] != t - s:
                    raise ArtifactError(video, f"episode {int(e)}: {frames.shape[0]} frames decoded, {t - s} expected")
                out[s:t] = frames.permute(0, 2, 3, 1).numpy()
            out.flush()
            del out
        (path.parent / "source.json").write_text(json.dumps({"dataset": str(ds.root)}))
    return np.load(path, mmap_mode="r")


class BatchSampler:
    """Random batches from ``frames`` (uniform over frames, as LeRobot samples), windows per key
    from the policy config's delta indices, clamped at episode bounds with ``_is_pad`` flags."""

    def __init__(self, data: PolicyData, frames: np.ndarray, obs_deltas: list[int] | None,
                 action_deltas: list[int] | None):  # fmt: skip
        if len(frames) == 0:
            raise ValueError("no training frames")
        self.data, self.frames = data, frames
        self.obs = None if obs_deltas is None else np.asarray(obs_deltas)
        self.act = None if action_deltas is None else np.asarray(action_deltas)

    def _window(self, idx: np.ndarray, deltas: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
        if deltas is None:
            return idx, None
        ep = self.data.episode[idx]
        j = idx[:, None] + deltas[None]
        lo, hi = self.data.starts[ep][:, None], self.data.ends[ep][:, None]
        pad = (j < lo) | (j >= hi)
        return np.clip(j, lo, hi - 1), pad

    def batch_at(self, idx: np.ndarray) -> dict:
        d = self.data
        out: dict = {}
        j, pad = self._window(idx, self.obs)
        out[STATE_KEY] = torch.from_numpy(d.state[j])
        for key, frames in d.images.items():
            out[key] = torch.from_numpy(np.ascontiguousarray(frames[j])).movedim(-1, -3).float() / 255.0
        if pad is not None:
            for key in (STATE_KEY, *d.images):
                out[f"{key}_is_pad"] = torch.from_numpy(pad)
        j, pad = self._window(idx, self.act)
        out[ACTION_KEY] = torch.from_numpy(d.action[j])
        if pad is not None:
            out[f"{ACTION_KEY}_is_pad"] = torch.from_numpy(pad)
        out["task"] = [d.task[e] for e in d.episode[idx]]
        return out

    def sample(self, rng: np.random.Generator, batch_size: int) -> dict:
        return self.batch_at(self.frames[rng.integers(len(self.frames), size=batch_size)])
