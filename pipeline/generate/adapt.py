"""Object-centric skill adaptation: source end-effector poses, expressed in the reference
object's frame at the skill's start, mapped into the object's pose in a new trial."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.spatial import mat_yaw, mj_id


@dataclass
class SkillPlan:
    name: str
    object: str
    end_effectors: list[str]
    stance: np.ndarray  # pelvis (x, y, yaw) in the object's planar frame
    poses: dict[str, np.ndarray]  # ee -> [F, 7] (pos + quat wxyz) in the start frame
    frames: tuple[int, int]  # source state frames [approach_start, end]
    # ee -> [F, 7]: where the source's palms really were (``poses`` may be the commanded ones,
    # which include the source's tracking error and the depth of a press)
    measured: dict[str, np.ndarray] | None = None


def plans_from_skills(doc: dict) -> dict[str, SkillPlan]:
    return {
        s["name"]: SkillPlan(
            name=s["name"],
            object=s["object"],
            end_effectors=list(s["end_effectors"]),
            stance=np.asarray(s["stance_in_object"], float),
            # Commanded palm poses where the source has them (a press keeps its force).
            poses={
                e: np.asarray(p, float)
                for e, p in s.get("ee_targets_in_start_frame", s["ee_poses_in_start_frame"]).items()
            },
            frames=(int(s["frame_range"][0]), int(s["frame_range"][1])),
            measured={e: np.asarray(p, float) for e, p in s["ee_poses_in_start_frame"].items()},
        )
        for s in doc["skills"]
    }


def object_pose(model, data, name: str) -> tuple[np.ndarray, np.ndarray]:
    body = mj_id(model, "body", name)
    return data.xpos[body].copy(), data.xmat[body].reshape(3, 3).copy()


def world_targets(
    plan: SkillPlan, pos: np.ndarray, rot: np.ndarray, k: int, measured: bool = False
) -> dict[str, tuple]:
    """World (position, rotation) of each end-effector at segment frame ``k`` (of the source's
    measured palms with ``measured``)."""
    out = {}
    for ee, poses in (plan.measured if measured and plan.measured else plan.poses).items():
        p = poses[min(k, len(poses) - 1)]
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, p[3:7])
        out[ee] = (pos + rot @ p[:3], rot @ r.reshape(3, 3))
    return out


def world_stance(plan: SkillPlan, pos: np.ndarray, rot: np.ndarray) -> tuple[float, float, float]:
    yaw = mat_yaw(rot)
    c, s = math.cos(yaw), math.sin(yaw)
    x, y, dyaw = plan.stance
    return float(pos[0] + c * x - s * y), float(pos[1] + s * x + c * y), yaw + float(dyaw)
