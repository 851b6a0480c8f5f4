"""Open-loop check of a trained policy: its chunks, predicted from a dataset episode's own
observations, against the actions that episode recorded. Cheap (no physics) and run on the
held-out episodes, it tells a policy that has not learnt the data from one that fails only in
closed loop (where its own actions move it off the demonstrations).

The hybrid action's parts are scored in their own units (pipeline/robot/action.py): upper-body
joint targets (rad), walk command (m/s, rad/s), pelvis height (m), grasp signals (the recorded
ones are 0 or 1: the fraction the predicted signal puts on the wrong side of 0.5). The walk
command is also scored where the demonstration stands (command exactly zero): its largest
component there, and how often it exceeds a threshold (the controller's deadband: the robot
would step where the demos stand).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from pipeline.artifacts.lerobot_io import IMAGE_PREFIX, STATE_KEY

UPPER, COMMAND, HEIGHT, GRASP = slice(0, 17), slice(17, 20), 20, slice(21, 23)


@dataclass
class OpenLoopResult:
    episodes: list[int]
    chunks: int  # predictions scored
    steps: int  # executed actions scored per prediction
    upper_body_mae: float  # rad
    command_mae: list[float]  # vx, vy, yaw_rate
    pelvis_height_mae: float  # m
    grasp_error: float  # fraction of grasp signals on the wrong side of 0.5
    stand_frames: int  # scored actions whose recorded walk command is zero
    stand_command: float  # there, the mean of the predicted command's largest |component|
    stand_walk_fraction: float | None  # and the fraction with a component above walk_threshold

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def open_loop(policy, data, episodes: list[int], camera: str, steps: int,
              walk_threshold: list[float] | None = None, seed: int = 0) -> OpenLoopResult:  # fmt: skip
    """Score ``policy`` (a ``LoadedPolicy``) on ``data``'s ``episodes`` (a ``PolicyData``):
    a chunk predicted at every ``steps``-th frame from that frame's observation, its first
    ``steps`` actions compared with the recorded ones (fewer at an episode's end), as receding
    horizon execution would use them. ``walk_threshold``: [vx, vy, yaw_rate] (the controller's
    deadband), or None for no ``stand_walk_fraction``."""
    torch.manual_seed(seed)
    key = IMAGE_PREFIX + camera
    preds, recs = [], []
    for e in episodes:
        lo, hi = int(data.starts[e]), int(data.ends[e])
        for k in range(lo, hi, steps):
            img = torch.from_numpy(np.array(data.images[key][k])).permute(2, 0, 1)[None].float() / 255.0
            batch = {STATE_KEY: torch.from_numpy(data.state[k])[None], key: img, "task": [data.task[e]]}
            n = min(steps, hi - k)
            preds.append(policy.predict_chunk(batch)[0, :n].numpy().astype(np.float64))
            recs.append(data.action[k : k + n].astype(np.float64))
    if not preds:
        raise ValueError("open-loop check: no frames in the given episodes")
    p, r = np.concatenate(preds), np.concatenate(recs)
    stand = np.all(r[:, COMMAND] == 0.0, axis=1)
    walk = np.abs(p[stand, COMMAND])
    fraction = None
    if walk_threshold is not None and stand.any():
        fraction = float(np.any(walk > np.asarray(walk_threshold, dtype=np.float64), axis=1).mean())
    return OpenLoopResult(
        episodes=list(episodes), chunks=len(preds), steps=steps,
        upper_body_mae=float(np.abs(p[:, UPPER] - r[:, UPPER]).mean()),
        command_mae=np.abs(p[:, COMMAND] - r[:, COMMAND]).mean(axis=0).tolist(),
        pelvis_height_mae=float(np.abs(p[:, HEIGHT] - r[:, HEIGHT]).mean()),
        grasp_error=float(((p[:, GRASP] >= 0.5) != (r[:, GRASP] >= 0.5)).mean()),
        stand_frames=int(stand.sum()), stand_command=float(walk.max(axis=1).mean()) if stand.any() else 0.0,
        stand_walk_fraction=fraction,
    )  # fmt: skip
