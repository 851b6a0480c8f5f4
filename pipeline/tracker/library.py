"""The tracker's inputs: the scene, the reference kinematics, the BPS code and the clip sets
(training and held-out generated demos, optional extra sets such as DiT samples)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pipeline.hoi.bps import basis_points, bps_encode
from pipeline.hoi.geometry import object_body_of, object_shape
from pipeline.sim.scene import Scene, build_scene
from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.references import Clip, ReferenceKinematics, episode_paths, load_clip, split_held_out


@dataclass
class Library:
    scene: Scene
    kin: ReferenceKinematics
    bps: np.ndarray
    dt: float
    sets: dict[str, list[Clip]] = field(default_factory=dict)  # train, held_out, extra sets


def min_frames(cfg: TrainTrackerConfig) -> int:
    """The observation horizon: the farthest future frame plus the current one."""
    return max(cfg.obs.future_steps, default=0) + 2


def build_library(root_cfg, episodes: Path, extra: dict[str, Path] | None = None) -> Library:
    tc = root_cfg.train_tracker
    scene = build_scene(root_cfg.robot, root_cfg.task, root_cfg.sim)
    body = object_body_of(root_cfg.task)
    shape = object_shape(root_cfg.task, body)
    kin = ReferenceKinematics(scene, tc.references, shape, body)
    bps = bps_encode(shape, basis_points(tc.obs.bps_points, tc.obs.bps_radius, tc.obs.bps_seed)) \
        if tc.obs.bps_points else np.zeros(0, np.float32)  # fmt: skip
    dt = 1.0 / tc.policy_hz
    lib = Library(scene, kin, bps, dt)
    paths = episode_paths(episodes)
    if tc.references.max_clips:
        paths = paths[: tc.references.max_clips]
    train, held = split_held_out(paths, tc.references.holdout_every)
    groups = {"train": train, "held_out": held}
    for name, folder in (extra or {}).items():
        groups[name] = episode_paths(folder)
    n = min_frames(tc)
    for name, files in groups.items():
        lib.sets[name] = [load_clip(p, kin, dt, n, tc.contact_guidance)
                          for p in tqdm(files, desc=f"train_tracker: {name} clips", leave=False)]  # fmt: skip
    return lib


def extra_set_folders(tc: TrainTrackerConfig, artifacts_root: Path) -> dict[str, Path]:
    """The configured extra evaluation sets that exist (a DiT that has not run yet has none).
    Folders are relative to ``artifacts_root``, so the recorded config names no machine path."""
    out = {}
    for name, folder in tc.references.extra_sets.items():
        p = artifacts_root / folder
        if p.is_dir() and any(p.glob("*.mcap")):
            out[name] = p
    return out
