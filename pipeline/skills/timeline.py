"""Per-frame geometry of an episode that annotation needs: end-effector poses, object poses,
hand-object and object-fixture distances. Computed from the recorded qpos with MuJoCo's own
geometry (``mj_geomDistance``), so simulated and kinematic episodes are treated alike."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.artifacts.episode import Episode
from pipeline.artifacts.errors import ArtifactError
from pipeline.sim.layout import PlanarPose, apply_entity_pose
from pipeline.sim.recorder import QPOS
from pipeline.spatial import mj_id


@dataclass
class Timeline:
    t: np.ndarray  # [N] s
    ee_pos: dict[str, np.ndarray]  # palm site -> [N, 3]
    ee_rot: dict[str, np.ndarray]  # palm site -> [N, 3, 3]
    ee_body: dict[str, np.ndarray]  # palm site -> [N, 3] position in the pelvis frame
    pelvis_pos: np.ndarray  # [N, 3]
    pelvis_rot: np.ndarray  # [N, 3, 3]
    obj_pos: dict[str, np.ndarray]  # body -> [N, 3]
    obj_rot: dict[str, np.ndarray]  # body -> [N, 3, 3]
    hand_dist: dict[tuple[str, str], np.ndarray]  # (palm site, body) -> [N] min signed distance
    fixture_dist: dict[tuple[str, str], np.ndarray]  # (object, fixture) -> [N]; only pairs with geometry
    # Commanded palm poses: the upper-body joint targets of /action applied to the measured
    # state. A press or a squeeze commands the palm deeper than the object lets it go; replaying
    # these (as MimicGen replays actions) reproduces the force, the measured poses do not.
    ee_cmd_pos: dict[str, np.ndarray] | None = None
    ee_cmd_rot: dict[str, np.ndarray] | None = None


def subtree_geoms(model, root: int) -> list[int]:
    def under(b: int) -> bool:
        while b > 0:
            if b == root:
                return True
            b = model.body_parentid[b]
        return False

    return [g for g in range(model.ngeom) if model.geom_contype[g] and under(model.geom_bodyid[g])]


def hand_geoms(model, palm_site: str) -> list[int]:
    """Collision geoms of the hand a palm site belongs to: its body and that body's parent
    (contacts land on the wrist-pitch link as well as the wrist-yaw link)."""
    body = model.site_bodyid[mj_id(model, "site", palm_site)]
    bodies = {body, model.body_parentid[body]}
    return [g for g in range(model.ngeom) if model.geom_contype[g] and model.geom_bodyid[g] in bodies]


def _min_distance(model, data, ga: list[int], gb: list[int], cap: float) -> float:
    best = cap
    for a in ga:
        for b in gb:
            best = min(best, mujoco.mj_geomDistance(model, data, a, b, cap, None))
    return best


def build_timeline(
    episode: Episode,
    scene,
    ees: list[str],
    objects: list[str],
    fixtures: list[str],
    source: str,
    cap: float = 0.3,
) -> Timeline:
    """Replay ``episode``'s qpos on ``scene`` (kinematics only) and measure what annotation
    reads. ``cap`` bounds the distance search (m)."""
    if QPOS not in episode.streams:
        raise ArtifactError(source, f"episode has no {QPOS} stream")
    model = scene.model
    stream = episode.streams[QPOS]
    if stream.data.shape[1] != model.nq:
        raise ArtifactError(source, f"qpos has {stream.data.shape[1]} columns, the scene {model.nq}")
    data = mujoco.MjData(model)
    home = (model.body_pos.copy(), model.body_quat.copy())
    for name, pose in episode.meta.extra.get("layout", {}).items():
        apply_entity_pose(scene, data.qpos, name, PlanarPose(np.asarray(pose["pos"]), float(pose["yaw"])))
    n = len(stream.t)
    base = scene.robot.base_body
    sites = {e: mj_id(model, "site", e) for e in ees}
    bodies = {o: mj_id(model, "body", o) for o in [*objects, *fixtures]}
    hands = {e: hand_geoms(model, e) for e in ees}
    geoms = {o: subtree_geoms(model, bodies[o]) for o in [*objects, *fixtures]}
    tl = Timeline(
        t=stream.t.copy(),
        ee_pos={e: np.zeros((n, 3)) for e in ees}, ee_rot={e: np.zeros((n, 3, 3)) for e in ees},
        ee_body={e: np.zeros((n, 3)) for e in ees},
        pelvis_pos=np.zeros((n, 3)), pelvis_rot=np.zeros((n, 3, 3)),
        obj_pos={o: np.zeros((n, 3)) for o in objects}, obj_rot={o: np.zeros((n, 3, 3)) for o in objects},
        hand_dist={(e, o): np.zeros(n) for e in ees for o in objects},
        # Pairs with a geometry-less side (a target zone) have no distance.
        fixture_dist={(o, f): np.zeros(n) for o in objects for f in fixtures if o != f and geoms[o] and geoms[f]},
    )  # fmt: skip
    action = episode.streams.get("/action")
    if action is not None:
        from pipeline.robot.action import UPPER_BODY_JOINTS

        r = scene.robot
        upper_adr = np.array([r.qpos_adr[r.joint_names.index(j)] for j in UPPER_BODY_JOINTS])
        tl.ee_cmd_pos = {e: np.zeros((n, 3)) for e in ees}
        tl.ee_cmd_rot = {e: np.zeros((n, 3, 3)) for e in ees}
        cmd_data = mujoco.MjData(model)
    try:
        for k in range(n):
            if action is not None:
                i = min(int(np.searchsorted(action.t, stream.t[k] - 1e-9)), len(action.t) - 1)
                cmd_data.qpos[:] = stream.data[k]
                cmd_data.qpos[upper_adr] = action.data[i, :17]
                mujoco.mj_kinematics(model, cmd_data)
                for e, s in sites.items():
                    tl.ee_cmd_pos[e][k] = cmd_data.site_xpos[s]
                    tl.ee_cmd_rot[e][k] = cmd_data.site_xmat[s].reshape(3, 3)
            data.qpos[:] = stream.data[k]
            mujoco.mj_kinematics(model, data)
            pelvis_p, pelvis_r = data.xpos[base], data.xmat[base].reshape(3, 3)
            tl.pelvis_pos[k], tl.pelvis_rot[k] = pelvis_p, pelvis_r
            for e, s in sites.items():
                tl.ee_pos[e][k] = data.site_xpos[s]
                tl.ee_rot[e][k] = data.site_xmat[s].reshape(3, 3)
                tl.ee_body[e][k] = pelvis_r.T @ (data.site_xpos[s] - pelvis_p)
            for o in objects:
                tl.obj_pos[o][k] = data.xpos[bodies[o]]
                tl.obj_rot[o][k] = data.xmat[bodies[o]].reshape(3, 3)
            for (e, o), arr in tl.hand_dist.items():
                arr[k] = _min_distance(model, data, hands[e], geoms[o], cap)
            for (o, f), arr in tl.fixture_dist.items():
                arr[k] = _min_distance(model, data, geoms[o], geoms[f], cap)
    finally:
        model.body_pos[:], model.body_quat[:] = home
    return tl
