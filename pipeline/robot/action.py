"""The hybrid action (HumanoidMimicGen): the ``action`` of every dataset the project writes.

23 numbers, absolute targets, in this order:

=====  ===========================================================================
0-16   upper-body joint position targets (rad): waist yaw/roll/pitch, then left and right
       shoulder pitch/roll/yaw, elbow, wrist roll/pitch/yaw (the MJCF's joint order)
17-20  locomotion command in the heading frame: vx (m/s), vy (m/s), yaw_rate (rad/s),
       pelvis_height (m)
21-22  grasp signal per hand in [0, 1] (left, right), driving the palm adhesion actuators
=====  ===========================================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

UPPER_BODY_JOINTS = [
    "waist_yaw_joint",
    "waist_roll_joint",
    "waist_pitch_joint",
    *(
        f"{side}_{j}_joint"
        for side in ("left", "right")
        for j in (
            "shoulder_pitch",
            "shoulder_roll",
            "shoulder_yaw",
            "elbow",
            "wrist_roll",
            "wrist_pitch",
            "wrist_yaw",
        )
    ),
]
COMMAND_NAMES = ["cmd_vx", "cmd_vy", "cmd_yaw_rate", "cmd_pelvis_height"]
GRASP_NAMES = ["grasp_left", "grasp_right"]
ACTION_NAMES = [*(f"{j}_target" for j in UPPER_BODY_JOINTS), *COMMAND_NAMES, *GRASP_NAMES]
ACTION_DIM = len(ACTION_NAMES)  # 23


@dataclass
class HybridAction:
    upper_body: np.ndarray  # [17] rad
    command: np.ndarray  # [4] vx, vy, yaw_rate, pelvis_height
    grasp: np.ndarray  # [2] left, right in [0, 1]

    def to_vector(self) -> np.ndarray:
        return np.concatenate([self.upper_body, self.command, self.grasp]).astype(np.float64)

    @classmethod
    def from_vector(cls, v) -> HybridAction:
        v = np.asarray(v, dtype=np.float64)
        if v.shape != (ACTION_DIM,):
            raise ValueError(f"hybrid action needs {ACTION_DIM} values, got shape {v.shape}")
        return cls(v[:17].copy(), v[17:21].copy(), np.clip(v[21:23], 0.0, 1.0))
